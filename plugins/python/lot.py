"""lot: local optimum triangulation of unorganized 3D point clouds, from Python.

A pure-Python binding over lot's C ABI (``include/lot.h``) with :mod:`ctypes`: no compiled
extension, so the same file works in any Python a host application embeds (Blender, FreeCAD,
a plain interpreter). NumPy is used when the caller passes NumPy arrays, never required.

    >>> import lot
    >>> triangles = lot.triangulate(points)                # (n, 3) uint32 for a NumPy input
    >>> triangles, summary = lot.triangulate_with_summary(points, k=32)
    >>> triangles, summary, status, representative = lot.triangulate_with_status(points,
    ...                                                                          denoise=True)

The shared library is found, in order, at the ``library`` argument, the ``LOT_LIBRARY``
environment variable, next to this file (where the add-ons ship it), then the system's library
paths. Parameters are keyword arguments named as the fields of ``lot_params`` (see
``PARAMETERS``); leaving one out keeps the library's default.
"""

import ctypes
import ctypes.util
import dataclasses
import os
import sys
import threading
from array import array

__all__ = [
    "CancelledError",
    "LotError",
    "PARAMETERS",
    "POINT_DUPLICATE",
    "POINT_OUTLIER",
    "POINT_THINNED",
    "POINT_UNUSED",
    "POINT_USED",
    "Parameter",
    "Summary",
    "defaults",
    "library_path",
    "load_library",
    "triangulate",
    "triangulate_with_status",
    "triangulate_with_summary",
    "version",
]

# The header this file mirrors. The C ABI is versioned by struct sizes (checked when the library
# is loaded), so the version is only reported, not enforced.
HEADER_VERSION = "0.1.0"

# lot_status values (stable numbers, part of the ABI).
STATUS_OK = 0
STATUS_INVALID_PARAMETER = 2
STATUS_CANCELLED = 7

# lot_point_status values: what became of each input point (``triangulate_with_status``).
POINT_USED = 0  # a vertex of at least one triangle
POINT_DUPLICATE = 1  # merged into a (nearly) coincident point, its representative
POINT_UNUSED = 2  # not part of the mesh: isolated, or where no valid triangle reaches
POINT_OUTLIER = 3  # left out by denoising: off the local surface, or isolated
POINT_THINNED = 4  # left out by denoising as redundant: its representative was kept instead


class LotError(RuntimeError):
    """A failed lot call: ``status`` is the lot_status code, ``detail`` lot's own explanation
    (which names the offending point or parameter)."""

    def __init__(self, status, message, detail=""):
        super().__init__(f"lot: {message}: {detail}" if detail else f"lot: {message}")
        self.status = status
        self.message = message
        self.detail = detail


class CancelledError(LotError):
    """The progress callback asked to stop (returned ``False``)."""


# --- The C structs, field for field as in include/lot.h ----------------------------------------


class _Params(ctypes.Structure):
    _fields_ = [
        ("struct_size", ctypes.c_size_t),
        ("k", ctypes.c_uint32),
        ("max_normal_angle_deg", ctypes.c_float),
        ("min_edge_distance_ratio", ctypes.c_float),
        ("max_edge_distance_ratio", ctypes.c_float),
        ("duplicate_tolerance", ctypes.c_float),
        ("max_hole_edges", ctypes.c_uint32),
        ("reseed", ctypes.c_uint32),
        ("threads", ctypes.c_uint32),
        ("max_points", ctypes.c_size_t),
        ("denoise", ctypes.c_uint32),
    ]


class _Summary(ctypes.Structure):
    _fields_ = [
        ("struct_size", ctypes.c_size_t),
        ("points", ctypes.c_size_t),
        ("distinct_points", ctypes.c_size_t),
        ("merged_duplicates", ctypes.c_size_t),
        ("triangles", ctypes.c_size_t),
        ("boundary_loops", ctypes.c_size_t),
        ("components", ctypes.c_size_t),
        ("seeds", ctypes.c_size_t),
        ("holes_closed", ctypes.c_size_t),
        ("unused_points", ctypes.c_size_t),
        ("seconds", ctypes.c_double),
        ("outliers", ctypes.c_size_t),
        ("thinned_points", ctypes.c_size_t),
    ]


class _Mesh(ctypes.Structure):
    """Opaque lot_mesh; only pointers to it are used."""


_ProgressFn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_float, ctypes.c_char_p)


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One field of lot_params as a user interface shows it. ``minimum``/``maximum`` are the
    library's documented range, for widgets; the library itself validates every value."""

    name: str
    kind: type  # int, float or bool
    label: str
    description: str
    minimum: float = None
    maximum: float = None


# The tunable fields, in the header's order (struct_size is the binding's business).
PARAMETERS = (
    Parameter("k", int, "Neighbours", "Neighbours per point (the paper's K)", 4, 128),
    Parameter("max_normal_angle_deg", float, "Max normal angle",
              "Largest angle in degrees between the normals of a new triangle and the "
              "triangle across the expanded edge", 0.0, 180.0),
    Parameter("min_edge_distance_ratio", float, "Min distance ratio",
              "Lower bound of a candidate's distance to the edge, in edge lengths", 0.0, 100.0),
    Parameter("max_edge_distance_ratio", float, "Max distance ratio",
              "Upper bound of a candidate's distance to the edge, in edge lengths", 0.0, 100.0),
    Parameter("duplicate_tolerance", float, "Duplicate tolerance",
              "Points closer than this fraction of their local spacing are merged", 0.0, 0.1),
    Parameter("max_hole_edges", int, "Max hole edges",
              "Boundary loops of at most this many edges are closed", 3, 1000),
    Parameter("reseed", bool, "Re-seed",
              "Seed again from an unused point when a front is exhausted"),
    Parameter("threads", int, "Threads",
              "Worker threads, 0 for all cores (the mesh does not depend on it)", 0, 1024),
    Parameter("max_points", int, "Max points",
              "Refuse clouds with more points than this, 0 for no limit", 0, None),
    Parameter("denoise", bool, "Denoise raw scans",
              "Leave off-surface outliers out and thin overlapping scans to one layer; points "
              "are chosen, never moved"),
)
_PARAMETER_NAMES = frozenset(p.name for p in PARAMETERS)


@dataclasses.dataclass(frozen=True)
class Summary:
    """The counts of a finished triangulation (lot_summary)."""

    points: int
    distinct_points: int
    merged_duplicates: int
    triangles: int
    boundary_loops: int
    components: int
    seeds: int
    holes_closed: int
    unused_points: int
    seconds: float
    outliers: int  # left out by denoising (0 without ``denoise``)
    thinned_points: int  # left out by denoising as redundant (0 without ``denoise``)


# --- Loading the library -----------------------------------------------------------------------

_NAMES_BESIDE = {
    "win32": ("lot.dll",),
    "darwin": ("liblot.dylib",),
}.get(sys.platform, ("liblot.so", "liblot.so.0"))

_loaded = {}  # path -> CDLL, so every triangulation reuses one handle
_load_lock = threading.Lock()


def library_path(library=None):
    """The path (or bare name, for the system's loader) of the library that ``load_library``
    would open. Raises ``LotError`` when none is found."""
    if library:
        return os.fspath(library)
    from_env = os.environ.get("LOT_LIBRARY")
    if from_env:
        return from_env
    here = os.path.dirname(os.path.abspath(__file__))
    for name in _NAMES_BESIDE:
        candidate = os.path.join(here, name)
        if os.path.isfile(candidate):
            return candidate
    found = ctypes.util.find_library("lot")
    if found:
        return found
    raise LotError(None, "liblot not found",
                   f"looked at LOT_LIBRARY, beside {__file__} and in the system library paths")


def load_library(library=None):
    """Opens liblot (see ``library_path``) once, declares the C signatures and checks that the
    library accepts this binding's structs. Returns the ``ctypes.CDLL``."""
    path = library_path(library)
    with _load_lock:
        lib = _loaded.get(path)
        if lib is None:
            try:
                lib = ctypes.CDLL(path)
            except OSError as error:
                raise LotError(None, "cannot load liblot", f"{path}: {error}") from error
            _declare(lib)
            _check_struct_sizes(lib, path)
            _loaded[path] = lib
    return lib


def _declare(lib):
    size_t, u32, status = ctypes.c_size_t, ctypes.c_uint32, ctypes.c_uint32
    mesh_p = ctypes.POINTER(_Mesh)
    params_p = ctypes.POINTER(_Params)
    signatures = {
        "lot_status_message": (ctypes.c_char_p, [u32]),
        "lot_last_error_detail": (size_t, [ctypes.c_char_p, size_t]),
        "lot_version_string": (ctypes.c_char_p, []),
        "lot_params_init_sized": (status, [params_p, size_t]),
        "lot_mesh_free": (None, [mesh_p]),
        "lot_mesh_triangle_count": (size_t, [mesh_p]),
        "lot_mesh_point_count": (size_t, [mesh_p]),
        "lot_mesh_copy_triangles": (status, [mesh_p, ctypes.c_void_p, size_t]),
        "lot_mesh_copy_point_status": (status, [mesh_p, ctypes.c_void_p, ctypes.c_void_p, size_t]),
        "lot_mesh_summary_sized": (status, [mesh_p, ctypes.POINTER(_Summary), size_t]),
        # The points go in as c_void_p: the caller's buffer is float or double, packed.
        "lot_triangulate": (status, [ctypes.c_void_p, size_t, params_p, _ProgressFn,
                                     ctypes.c_void_p, ctypes.POINTER(mesh_p)]),
        "lot_triangulate_f64": (status, [ctypes.c_void_p, size_t, params_p, _ProgressFn,
                                         ctypes.c_void_p, ctypes.POINTER(mesh_p)]),
    }
    for name, (restype, argtypes) in signatures.items():
        function = getattr(lib, name)
        function.restype = restype
        function.argtypes = argtypes


def _check_struct_sizes(lib, path):
    """The library refuses a struct_size that is no version of its struct; a refusal here means
    this file mirrors a newer header than the library was built from (or a wrong one). The
    library also accepts the sizes of older headers, so a binding left behind the header still
    loads, without the new fields: test_lot.py compares these structs with include/lot.h."""
    params = _Params()
    status = lib.lot_params_init_sized(ctypes.byref(params), ctypes.sizeof(_Params))
    if status != STATUS_OK:
        raise _error(lib, status, f"{path} does not accept this binding's lot_params "
                                  f"({ctypes.sizeof(_Params)} bytes, header {HEADER_VERSION})")


def _error(lib, status, context=None):
    message = lib.lot_status_message(status).decode("utf-8", "replace")
    needed = lib.lot_last_error_detail(None, 0)
    buffer = ctypes.create_string_buffer(needed + 1)
    lib.lot_last_error_detail(buffer, len(buffer))
    detail = buffer.value.decode("utf-8", "replace")
    if context:
        detail = f"{context}: {detail}" if detail else context
    kind = CancelledError if status == STATUS_CANCELLED else LotError
    return kind(status, message, detail)


def version(library=None):
    """The version string of the loaded library, e.g. "0.1.0"."""
    return load_library(library).lot_version_string().decode("ascii")


def defaults(library=None):
    """The library's default parameters, as the keyword arguments ``triangulate`` takes."""
    lib = load_library(library)
    params = _Params()
    lib.lot_params_init_sized(ctypes.byref(params), ctypes.sizeof(_Params))
    return {p.name: p.kind(getattr(params, p.name)) for p in PARAMETERS}


def _params(lib, overrides):
    unknown = sorted(set(overrides) - _PARAMETER_NAMES)
    if unknown:
        raise TypeError(f"unknown lot parameter(s): {', '.join(unknown)}; "
                        f"known: {', '.join(p.name for p in PARAMETERS)}")
    params = _Params()
    lib.lot_params_init_sized(ctypes.byref(params), ctypes.sizeof(_Params))
    for name, value in overrides.items():
        # ctypes would silently wrap a negative count into a huge unsigned one: refuse it here,
        # and leave every other range check to the library, which names the field.
        if isinstance(getattr(params, name), int) and int(value) < 0:
            raise LotError(STATUS_INVALID_PARAMETER, "a parameter is out of range",
                           f"invalid parameter `{name}`: must be >= 0, got {value}")
        setattr(params, name, value)
    return params


# --- Points in, triangles out ------------------------------------------------------------------


def _numpy_if_array(points):
    """NumPy, when ``points`` is a NumPy array; None otherwise (NumPy may not be installed)."""
    numpy = sys.modules.get("numpy")
    if numpy is not None and isinstance(points, numpy.ndarray):
        return numpy
    return None


def _point_buffer(points):
    """(keep-alive object, address, count, is_double) for packed x y z coordinates."""
    numpy = _numpy_if_array(points)
    if numpy is not None:
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"points must have shape (n, 3), got {points.shape}")
        # float32 is passed as is (Blender's own precision); everything else as float64, which
        # lot centres in double precision before meshing.
        dtype = numpy.float32 if points.dtype == numpy.float32 else numpy.float64
        packed = numpy.ascontiguousarray(points, dtype=dtype)
        return packed, packed.ctypes.data, len(packed), dtype == numpy.float64
    coordinates = array("d")
    for index, point in enumerate(points):
        xyz = tuple(point)
        if len(xyz) != 3:
            raise ValueError(f"point {index} has {len(xyz)} coordinates, expected 3")
        coordinates.extend(xyz)
    address = coordinates.buffer_info()[0] if coordinates else None
    return coordinates, address, len(coordinates) // 3, True


class _Progress:
    """Adapts a Python callback to lot_progress_fn. An exception raised by the callback cannot
    cross the C frames: it is kept, the run is cancelled, and ``triangulate`` re-raises it."""

    def __init__(self, callback):
        self.callback = callback
        self.exception = None
        self.c_function = _ProgressFn(self._call) if callback else _ProgressFn()

    def _call(self, _userdata, fraction, stage):
        try:
            keep_going = self.callback(fraction, stage.decode("ascii"))
        except BaseException as exception:  # KeyboardInterrupt too: Ctrl+C must stop the run
            self.exception = exception
            return 1
        return 1 if keep_going is False else 0


def _run(points, progress, library, params, with_status):
    """Triangulates; returns (triangles, summary, status, representative), the last two None
    unless ``with_status``."""
    lib = load_library(library)
    c_params = _params(lib, params)
    keep_alive, address, count, is_double = _point_buffer(points)
    reporter = _Progress(progress)
    run = lib.lot_triangulate_f64 if is_double else lib.lot_triangulate
    mesh = ctypes.POINTER(_Mesh)()
    # ctypes releases the GIL for the call, so other Python threads (a UI) keep running.
    status = run(address, count, ctypes.byref(c_params), reporter.c_function, None,
                 ctypes.byref(mesh))
    del keep_alive
    if reporter.exception is not None:
        if mesh:
            lib.lot_mesh_free(mesh)
        raise reporter.exception
    if status != STATUS_OK:
        raise _error(lib, status)
    as_numpy = _numpy_if_array(points)
    point_status = representative = None
    try:
        triangles = _copy_triangles(lib, mesh, as_numpy)
        summary = _Summary()
        status = lib.lot_mesh_summary_sized(mesh, ctypes.byref(summary), ctypes.sizeof(_Summary))
        if status != STATUS_OK:
            raise _error(lib, status, f"this binding's lot_summary is {ctypes.sizeof(_Summary)} "
                                      f"bytes (header {HEADER_VERSION})")
        if with_status:
            point_status, representative = _copy_point_status(lib, mesh, as_numpy)
    finally:
        lib.lot_mesh_free(mesh)
    fields = (f.name for f in dataclasses.fields(Summary))
    summary = Summary(**{name: getattr(summary, name) for name in fields})
    return triangles, summary, point_status, representative


def triangulate_with_summary(points, *, progress=None, library=None, **params):
    """Like ``triangulate``, and also returns the run's ``Summary``: ``(triangles, summary)``."""
    triangles, summary, _, _ = _run(points, progress, library, params, with_status=False)
    return triangles, summary


def triangulate_with_status(points, *, progress=None, library=None, **params):
    """Like ``triangulate``, and also says what became of each point:
    ``(triangles, summary, status, representative)``.

    ``status[i]`` is one of ``POINT_USED``, ``POINT_DUPLICATE``, ``POINT_UNUSED``, and with
    ``denoise=True`` also ``POINT_OUTLIER`` or ``POINT_THINNED``; ``representative[i]`` is the
    point that carries point ``i`` in the mesh: itself, except for a duplicate (the point it
    was merged into) or a thinned point (the point kept instead). Both are ``numpy.uint32``
    arrays for a NumPy input, lists of ints otherwise, one entry per input point.
    """
    return _run(points, progress, library, params, with_status=True)


def triangulate(points, *, progress=None, library=None, **params):
    """Triangulates a point cloud; returns the triangles as indices into ``points``.

    ``points``: an (n, 3) NumPy array (float32 is used as is, any other dtype as float64), or
    any sequence of (x, y, z) triples. The triangles come back as an (m, 3) ``numpy.uint32``
    array for a NumPy input, as a list of (i, j, k) tuples otherwise; consistently oriented.

    ``progress(fraction, stage)`` is called often during the run (``fraction`` in [0, 1] of
    the stage named ``stage``); returning ``False`` cancels it with ``CancelledError``.
    ``library`` is an explicit path to liblot. Other keyword arguments set ``lot_params``
    fields (``PARAMETERS``). Failures raise ``LotError`` carrying lot's detail message.
    """
    triangles, _, _, _ = _run(points, progress, library, params, with_status=False)
    return triangles


def _copy_triangles(lib, mesh, as_numpy):
    count = lib.lot_mesh_triangle_count(mesh)
    if as_numpy is not None:
        triangles = as_numpy.empty((count, 3), dtype=as_numpy.uint32)
        buffer, address = triangles, triangles.ctypes.data
    else:
        buffer = array("I", bytes(4 * 3 * count))
        address = buffer.buffer_info()[0] if count else None
    status = lib.lot_mesh_copy_triangles(mesh, address, 3 * count)
    if status != STATUS_OK:
        raise _error(lib, status)
    if as_numpy is not None:
        return triangles
    return [tuple(buffer[i:i + 3]) for i in range(0, len(buffer), 3)]


def _copy_point_status(lib, mesh, as_numpy):
    count = lib.lot_mesh_point_count(mesh)
    if as_numpy is not None:
        status = as_numpy.empty(count, dtype=as_numpy.uint32)
        representative = as_numpy.empty(count, dtype=as_numpy.uint32)
        addresses = (status.ctypes.data, representative.ctypes.data) if count else (None, None)
    else:
        status = array("I", bytes(4 * count))
        representative = array("I", bytes(4 * count))
        addresses = (status.buffer_info()[0], representative.buffer_info()[0]) if count \
            else (None, None)
    result = lib.lot_mesh_copy_point_status(mesh, *addresses, count)
    if result != STATUS_OK:
        raise _error(lib, result)
    if as_numpy is not None:
        return status, representative
    return status.tolist(), representative.tolist()
