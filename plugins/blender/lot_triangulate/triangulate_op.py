"""The operator MESH_OT_lot_triangulate: the active mesh's vertices in, triangles out.

Interactive runs (``invoke``) triangulate on a worker thread while a modal handler keeps
Blender's progress bar moving and listens for Esc; lot's progress callback is what turns Esc
into a cancel. Scripts and the redo panel go through ``execute``, which runs on the calling
thread. Either way the mesh is written on the main thread, once, so one undo step restores it.
"""

import threading

import bpy
import numpy

from . import lot

# lot's stages, in the order a run goes through them: the progress bar counts whole stages.
# "denoise" runs only with the Denoise parameter, and then the first four stages run again on
# the points it kept; the bar does not go back for them.
STAGES = ("validate", "grid", "neighbours", "duplicates", "denoise", "growth", "holes", "finish")


class _Job:
    """One triangulation: its input, its progress and its outcome. The worker thread writes
    ``fraction``/``stage``/the outcome and reads ``cancel``; plain attribute writes are atomic
    under the GIL, so no lock is needed."""

    def __init__(self, object_name, indices, points, params):
        self.object_name = object_name
        self.indices = indices  # the mesh vertex of each point
        self.points = points
        self.params = params
        self.fraction = 0.0
        self.stage = STAGES[0]
        self.cancel = False
        self.triangles = None
        self.summary = None
        self.error = None
        self.progress_value = 0.0
        self.on_progress = None

    def _progress(self, fraction, stage):
        self.fraction, self.stage = fraction, stage
        # Stages done plus the share of the current one, for progress_update(0..len(STAGES)).
        index = STAGES.index(stage) if stage in STAGES else 0
        self.progress_value = max(self.progress_value, index + fraction)
        if self.on_progress is not None:
            self.on_progress(self)
        return not self.cancel

    def run(self):
        try:
            self.triangles, self.summary = lot.triangulate_with_summary(
                self.points, progress=self._progress, **self.params)
        except Exception as error:  # reported on the main thread; nothing may escape a thread
            self.error = error


def _parameter_property(parameter, default):
    """A bpy property for one lot parameter, with the library's default."""
    common = {"name": parameter.label, "description": parameter.description, "default": default}
    if parameter.kind is bool:
        return bpy.props.BoolProperty(**common)
    if parameter.kind is int:
        limits = {"min": int(parameter.minimum)}
        if parameter.maximum is not None:
            limits["max"] = int(parameter.maximum)
        return bpy.props.IntProperty(**common, **limits)
    return bpy.props.FloatProperty(**common, min=parameter.minimum, max=parameter.maximum,
                                   precision=4)


class MESH_OT_lot_triangulate(bpy.types.Operator):
    """Mesh the vertices of the active object (a point cloud) with lot; the triangles use the
    points themselves as vertices"""

    bl_idname = "mesh.lot_triangulate"
    bl_label = "Triangulate Point Cloud (lot)"
    bl_options = {"REGISTER", "UNDO"}

    # The lot parameters are added by register(), from the library's own defaults.
    only_selected: bpy.props.BoolProperty(
        name="Selected Only", default=False,
        description="Triangulate the selected vertices only (the others are left alone)")
    new_object: bpy.props.BoolProperty(
        name="New Object", default=False,
        description="Put the mesh into a new object instead of adding faces to this one")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and context.mode in {"OBJECT", "EDIT_MESH"}

    def draw(self, _context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "only_selected")
        layout.prop(self, "new_object")
        for parameter in lot.PARAMETERS:
            layout.prop(self, parameter.name)

    # --- running ------------------------------------------------------------------------------

    def execute(self, context):
        job = self._prepare(context)
        if job is None:
            return {"CANCELLED"}
        wm = context.window_manager
        job.on_progress = lambda j: wm.progress_update(j.progress_value)
        wm.progress_begin(0, len(STAGES))
        try:
            job.run()
        finally:
            wm.progress_end()
        return self._finish(context, job)

    def invoke(self, context, _event):
        job = self._prepare(context)
        if job is None:
            return {"CANCELLED"}
        self._job = job
        self._thread = threading.Thread(target=job.run, name="lot triangulate", daemon=True)
        wm = context.window_manager
        wm.progress_begin(0, len(STAGES))
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        self._thread.start()
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC" and event.value == "PRESS":
            job.cancel = True
        elif event.type == "TIMER":
            context.window_manager.progress_update(job.progress_value)
            context.workspace.status_text_set(
                f"lot: {job.stage} {100 * job.fraction:.0f}%  (Esc to cancel)")
        if self._thread.is_alive():
            # Other events are swallowed: the mesh must not change under the running job.
            return {"RUNNING_MODAL"}
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        return self._finish(context, job)

    # --- input and output ---------------------------------------------------------------------

    def _prepare(self, context):
        """Reads the points; returns the job, or None after reporting why there is none."""
        obj = context.active_object
        if context.mode == "EDIT_MESH":
            obj.update_from_editmode()  # the edit-mode BMesh is not in obj.data until synced
        mesh = obj.data
        if mesh.polygons and not self.new_object:
            self.report({"ERROR"}, f"'{obj.name}' already has {len(mesh.polygons)} faces: "
                                   "enable New Object to mesh its vertices into a new object")
            return None
        count = len(mesh.vertices)
        coordinates = numpy.empty(3 * count, dtype=numpy.float32)
        mesh.vertices.foreach_get("co", coordinates)
        indices = numpy.arange(count)
        if self.only_selected:
            selected = numpy.empty(count, dtype=bool)
            mesh.vertices.foreach_get("select", selected)
            indices = numpy.flatnonzero(selected)
        if len(indices) < 3:
            self.report({"ERROR"}, f"'{obj.name}' has {len(indices)} "
                                   f"{'selected ' if self.only_selected else ''}vertices: "
                                   "lot needs at least 3 points")
            return None
        params = {p.name: getattr(self, p.name) for p in lot.PARAMETERS}
        return _Job(obj.name, indices, coordinates.reshape(-1, 3)[indices], params)

    def _finish(self, context, job):
        if isinstance(job.error, lot.CancelledError):
            self.report({"WARNING"}, "lot: cancelled")
            return {"CANCELLED"}
        if job.error is not None:
            self.report({"ERROR"}, str(job.error))
            return {"CANCELLED"}
        obj = bpy.data.objects.get(job.object_name)
        if obj is None:
            self.report({"ERROR"}, f"'{job.object_name}' was removed during the triangulation")
            return {"CANCELLED"}
        was_editing = context.mode == "EDIT_MESH"
        if was_editing:
            bpy.ops.object.mode_set(mode="OBJECT")  # mesh data is written in object mode
        if self.new_object:
            target = _new_object(context, obj, job.points, job.triangles)
        else:
            _add_faces(obj.data, job.indices[job.triangles])
            target = obj
        if was_editing and target is obj:
            bpy.ops.object.mode_set(mode="EDIT")
        message = f"lot: {len(job.triangles)} triangles on {len(job.points)} points"
        if job.params.get("denoise"):
            message += (f" ({job.summary.outliers} outliers and {job.summary.thinned_points} "
                        "thinned points left out)")
        self.report({"INFO"}, message)
        return {"FINISHED"}


def _add_faces(mesh, triangles):
    """Gives a mesh without faces the triangles (indices into mesh.vertices), and their edges."""
    assert not mesh.polygons, "_add_faces writes every loop and polygon of the mesh"
    count = len(triangles)
    mesh.loops.add(3 * count)
    mesh.loops.foreach_set("vertex_index", triangles.astype(numpy.int32).ravel())
    mesh.polygons.add(count)
    mesh.polygons.foreach_set("loop_start", numpy.arange(0, 3 * count, 3, dtype=numpy.int32))
    if bpy.app.version < (4, 0, 0):  # since 4.0 the loop count follows from loop_start
        mesh.polygons.foreach_set("loop_total", numpy.full(count, 3, dtype=numpy.int32))
    mesh.update(calc_edges=True)


def _new_object(context, source, points, triangles):
    """A new object next to ``source`` (same transform, same collection) holding the points
    and their triangles; it becomes the active, only selected object."""
    mesh = bpy.data.meshes.new(f"{source.data.name}_lot")
    mesh.vertices.add(len(points))
    mesh.vertices.foreach_set("co", numpy.ascontiguousarray(points, dtype=numpy.float32).ravel())
    _add_faces(mesh, triangles)
    obj = bpy.data.objects.new(f"{source.name}_lot", mesh)
    obj.matrix_world = source.matrix_world.copy()
    collection = source.users_collection[0] if source.users_collection else context.collection
    collection.objects.link(obj)
    for other in context.selected_objects:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    return obj


def register():
    # The parameters' defaults come from the loaded library, so the redo panel shows what lot
    # itself would use; a missing or mismatched liblot stops the add-on here, with lot's message.
    defaults = lot.defaults()
    for parameter in lot.PARAMETERS:
        MESH_OT_lot_triangulate.__annotations__[parameter.name] = _parameter_property(
            parameter, defaults[parameter.name])
    bpy.utils.register_class(MESH_OT_lot_triangulate)


def unregister():
    bpy.utils.unregister_class(MESH_OT_lot_triangulate)
