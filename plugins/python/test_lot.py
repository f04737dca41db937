"""Tests of the ctypes binding against the real library: python3 test_lot.py

Needs LOT_LIBRARY (or liblot beside lot.py, or on the system paths); LOT_TEST_CLOUD may name a
binary PLY cloud to mesh as well. NumPy is optional: without it unittest reports the NumPy tests
as skipped.
"""

import math
import os
import random
import re
import struct
import sys
import threading
import unittest
from dataclasses import replace as dataclasses_replace

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lot  # noqa: E402

try:
    import numpy
except ImportError:
    numpy = None


def grid(n=10):
    """An n x n grid in the plane z = 0, the README's example: 2 (n - 1)^2 triangles."""
    return [(float(i % n), float(i // n), 0.0) for i in range(n * n)]


def sphere(n=2000):
    """A Fibonacci sphere: a closed surface lot meshes with no boundary."""
    golden = math.pi * (3 - math.sqrt(5))
    points = []
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        points.append((r * math.cos(golden * i), r * math.sin(golden * i), z))
    return points


def noisy_double_layer_sphere(per_scan=3000, offset=0.3, sigma=0.1, strays=20, seed=3):
    """Two overlapping "scans" of the unit sphere, the second misregistered outward by
    ``offset`` spacings, both with radial noise ``sigma`` spacings (as tests/quality_denoise.rs
    makes them), and ``strays`` points pushed 3 spacings off the surface. Returns the points and
    the indices of the strays."""
    rng = random.Random(seed)
    spacing = math.sqrt(4 * math.pi / per_scan)
    points = []
    for scan in range(2):
        for _ in range(per_scan):
            z = 2 * rng.random() - 1
            t = 2 * math.pi * rng.random()
            r = math.sqrt(1 - z * z)
            noise = (rng.random() + rng.random() + rng.random() - 1.5) * 2 * sigma
            radius = 1 + spacing * (scan * offset + noise)
            points.append((radius * r * math.cos(t), radius * r * math.sin(t), radius * z))
    stray_indices = list(range(0, len(points), len(points) // strays))
    for i in stray_indices:
        points[i] = tuple(c * (1 + 3 * spacing) for c in points[i])
    return points, stray_indices


HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "include", "lot.h")
C_TYPES = {"size_t": lot.ctypes.c_size_t, "uint32_t": lot.ctypes.c_uint32,
           "float": lot.ctypes.c_float, "double": lot.ctypes.c_double}


def header_fields(struct):
    """(name, ctypes type) of each field of ``typedef struct STRUCT {...}`` in include/lot.h."""
    with open(HEADER, encoding="utf-8") as f:
        text = f.read()
    body = re.search(r"typedef struct %s \{(.*?)\} %s;" % (struct, struct), text, re.S).group(1)
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    return [(name, C_TYPES[kind]) for kind, name in re.findall(r"(\w+)\s+(\w+)\s*;", body)]


def edges_of(triangles):
    counts = {}
    for a, b, c in triangles:
        for u, v in ((a, b), (b, c), (c, a)):
            counts[(u, v)] = counts.get((u, v), 0) + 1
    return counts


class Binding(unittest.TestCase):
    def test_struct_sizes_match_the_library(self):
        # load_library refuses a lot_params the library does not know; this states the sizes
        # the x86-64/aarch64 header gives, so a drift shows up as a readable failure.
        lot.load_library()
        self.assertEqual(lot.ctypes.sizeof(lot._Params), 56)
        self.assertEqual(lot.ctypes.sizeof(lot._Summary), 104)

    @unittest.skipUnless(os.path.isfile(HEADER), "include/lot.h is not beside this checkout")
    def test_structs_mirror_the_header(self):
        # The library accepts the sizes of older headers too, so loading alone cannot tell a
        # binding that missed a new field: compare field for field with the header.
        for struct, mirror in (("lot_params", lot._Params), ("lot_summary", lot._Summary)):
            self.assertEqual(header_fields(struct), list(mirror._fields_), struct)

    def test_the_previous_lot_params_is_still_accepted(self):
        # What a binding of the header before `denoise` sends: the library takes it (defaults).
        lib = lot.load_library()
        params = lot._Params()
        old_size = lot._Params.denoise.offset
        self.assertEqual(lib.lot_params_init_sized(lot.ctypes.byref(params), old_size), 0)
        self.assertEqual(params.struct_size, old_size)
        self.assertEqual(params.k, 24)

    def test_version_and_defaults(self):
        self.assertEqual(lot.version(), lot.HEADER_VERSION)
        d = lot.defaults()
        self.assertEqual(set(d), {p.name for p in lot.PARAMETERS})
        self.assertEqual(d["k"], 24)
        self.assertAlmostEqual(d["max_normal_angle_deg"], 60.0)
        self.assertAlmostEqual(d["min_edge_distance_ratio"], 1 / 3, places=6)
        self.assertIs(d["reseed"], True)
        self.assertIs(d["denoise"], False)

    def test_sequence_of_triples(self):
        triangles = lot.triangulate(grid())
        self.assertEqual(len(triangles), 162)
        self.assertTrue(all(isinstance(t, tuple) and len(t) == 3 for t in triangles))
        self.assertTrue(all(0 <= i < 100 for t in triangles for i in t))

    def test_summary_and_orientation(self):
        triangles, summary = lot.triangulate_with_summary(sphere())
        self.assertEqual(summary.triangles, len(triangles))
        self.assertEqual(summary.points, 2000)
        self.assertEqual(summary.boundary_loops, 0)
        # Closed and consistently oriented: every directed edge once, its twin once.
        edges = edges_of(triangles)
        self.assertTrue(all(n == 1 for n in edges.values()))
        self.assertTrue(all((v, u) in edges for u, v in edges))

    def test_parameters_reach_the_library(self):
        with self.assertRaises(lot.LotError) as caught:
            lot.triangulate(grid(), k=2)
        self.assertEqual(caught.exception.status, lot.STATUS_INVALID_PARAMETER)
        self.assertIn("k", caught.exception.detail)
        with self.assertRaises(lot.LotError):
            lot.triangulate(grid(), threads=-1)
        with self.assertRaises(TypeError):
            lot.triangulate(grid(), neighbours=8)
        self.assertEqual(len(lot.triangulate(grid(), k=8, reseed=False, threads=1)), 162)

    def test_errors_carry_the_detail(self):
        points = grid()
        points[17] = (float("nan"), 0.0, 0.0)
        with self.assertRaises(lot.LotError) as caught:
            lot.triangulate(points)
        self.assertIn("17", str(caught.exception))
        with self.assertRaises(lot.LotError):
            lot.triangulate([(0, 0, 0), (1, 1, 1), (2, 2, 2), (3, 3, 3)])  # collinear
        with self.assertRaises(ValueError):
            lot.triangulate([(0, 0), (1, 1), (2, 2)])

    def test_progress_and_cancel(self):
        stages = []
        lot.triangulate(sphere(), progress=lambda f, s: stages.append((f, s)))
        self.assertTrue(stages)
        self.assertTrue(all(0.0 <= f <= 1.0 for f, _ in stages))
        self.assertIn("growth", {s for _, s in stages})
        with self.assertRaises(lot.CancelledError):
            lot.triangulate(sphere(), progress=lambda f, s: s != "growth")

    def test_exception_in_callback_is_reraised(self):
        def boom(fraction, stage):
            raise KeyError("from the callback")

        with self.assertRaises(KeyError):
            lot.triangulate(sphere(), progress=boom)

    def test_concurrent_calls(self):
        results = []
        threads = [threading.Thread(target=lambda: results.append(len(lot.triangulate(sphere()))))
                   for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(set(results)), 1)

    def test_point_status_without_denoise(self):
        points = grid()
        points.append(points[5])  # an exact duplicate of point 5
        triangles, summary, status, representative = lot.triangulate_with_status(points)
        self.assertEqual(len(triangles), 162)
        self.assertEqual(len(status), 101)
        self.assertEqual(status[100], lot.POINT_DUPLICATE)
        self.assertEqual(representative[100], 5)
        self.assertEqual(status[:100], [lot.POINT_USED] * 100)
        self.assertEqual(representative[:100], list(range(100)))
        self.assertEqual(summary.merged_duplicates, 1)

    def test_denoise_is_off_by_default(self):
        points, _ = noisy_double_layer_sphere()
        _, summary, status, _ = lot.triangulate_with_status(points)
        self.assertEqual((summary.outliers, summary.thinned_points), (0, 0))
        self.assertFalse({lot.POINT_OUTLIER, lot.POINT_THINNED} & set(status))
        explicit, off, _, _ = lot.triangulate_with_status(points, denoise=False)
        self.assertEqual(off, dataclasses_replace(summary, seconds=off.seconds))
        self.assertEqual(len(explicit), summary.triangles)

    def test_denoise_thins_overlapping_scans_and_leaves_outliers_out(self):
        points, strays = noisy_double_layer_sphere()
        triangles, summary, status, representative = lot.triangulate_with_status(
            points, denoise=True)
        self.assertGreater(len(triangles), 0)
        self.assertEqual(summary.triangles, len(triangles))
        self.assertTrue(all(n == 1 for n in edges_of(triangles).values()))
        # One of the two layers goes: many points thinned; the strays are outliers.
        self.assertGreater(summary.thinned_points, len(points) // 4)
        self.assertEqual(summary.thinned_points, status.count(lot.POINT_THINNED))
        self.assertEqual(summary.outliers, status.count(lot.POINT_OUTLIER))
        self.assertEqual([i for i in strays if status[i] != lot.POINT_OUTLIER], [])
        self.assertLess(summary.outliers, 2 * len(strays))
        # Left-out points are no vertex; a thinned point names the point kept instead.
        vertices = {i for t in triangles for i in t}
        for i, (s, r) in enumerate(zip(status, representative)):
            if s in (lot.POINT_OUTLIER, lot.POINT_THINNED):
                self.assertNotIn(i, vertices)
            if s == lot.POINT_THINNED:
                self.assertIn(status[r], (lot.POINT_USED, lot.POINT_UNUSED), f"point {i}")
            elif s != lot.POINT_DUPLICATE:
                self.assertEqual(r, i)
        used = summary.distinct_points - summary.unused_points - summary.outliers \
            - summary.thinned_points
        self.assertEqual(len(vertices), used)

    def test_explicit_library_path(self):
        path = lot.library_path()
        self.assertEqual(len(lot.triangulate(grid(), library=path)), 162)
        with self.assertRaises(lot.LotError):
            lot.load_library("/nonexistent/liblot.so")


@unittest.skipIf(numpy is None, "NumPy is not installed: its path is not tested")
class NumpyInput(unittest.TestCase):
    def test_float32_float64_and_strided_agree(self):
        points = numpy.array(sphere(), dtype=numpy.float64)
        t64 = lot.triangulate(points)
        self.assertEqual(t64.dtype, numpy.uint32)
        self.assertEqual(t64.shape[1], 3)
        t32 = lot.triangulate(points.astype(numpy.float32))
        # A non-contiguous view (every column of a wider array) is packed by the binding.
        wide = numpy.zeros((len(points), 6))
        wide[:, ::2] = points
        tview = lot.triangulate(wide[:, ::2])
        self.assertTrue(numpy.array_equal(t64, tview))
        self.assertEqual(len(t32), len(t64))

    def test_point_status_arrays(self):
        points, _ = noisy_double_layer_sphere(per_scan=1000, strays=5)
        _, summary, status, representative = lot.triangulate_with_status(
            numpy.array(points), denoise=True)
        self.assertEqual(status.dtype, numpy.uint32)
        self.assertEqual(representative.shape, (len(points),))
        self.assertEqual(int((status == lot.POINT_THINNED).sum()), summary.thinned_points)
        _, _, listed, listed_representative = lot.triangulate_with_status(points, denoise=True)
        self.assertEqual(status.tolist(), listed)
        self.assertEqual(representative.tolist(), listed_representative)

    def test_bad_shape(self):
        with self.assertRaises(ValueError):
            lot.triangulate(numpy.zeros((10, 2)))


def read_ply_xyz(path):
    """x y z of a binary little-endian PLY whose vertex properties are all floats."""
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        count = next(int(h.split()[2]) for h in header if h.startswith("element vertex"))
        names = [h.split()[2] for h in header if h.startswith("property float")]
        assert "format binary_little_endian 1.0" in header, "only binary little-endian PLY"
        data = struct.unpack(f"<{count * len(names)}f", f.read(4 * count * len(names)))
    x = names.index("x")
    return [data[i + x:i + x + 3] for i in range(0, len(data), len(names))]


class Cloud(unittest.TestCase):
    @unittest.skipUnless(os.environ.get("LOT_TEST_CLOUD"), "no LOT_TEST_CLOUD given")
    def test_cloud_manifold(self):
        triangles = lot.triangulate(read_ply_xyz(os.environ["LOT_TEST_CLOUD"]))
        self.assertGreater(len(triangles), 0)
        self.assertTrue(all(n == 1 for n in edges_of(triangles).values()))


if __name__ == "__main__":
    unittest.main(verbosity=2)
