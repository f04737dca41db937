"""Headless test of the Blender add-on, run inside Blender:

    BLENDER_USER_SCRIPTS=DIR blender -b --factory-startup --python-exit-code 2 \\
        --python test_blender.py -- --cli LOT [--render OUT.png] CLOUD.ply [CLOUD.ply ...]

DIR/addons/ must hold the installed add-on (run_test.sh unpacks the packaged zip there). For
each cloud: import the PLY with Blender's importer, run bpy.ops.mesh.lot_triangulate, and check
the result with bmesh: as many faces as the lot CLI makes from the same file, all triangles, no
non-manifold edge or vertex, consistent orientation. The first cloud is also meshed into a new
object and with Denoise raw scans (against the CLI's --denoise), the refusal of a mesh that
already has faces and the cancel path are checked, and with --render the mesh is rendered with
Cycles on the CPU. Any failed check raises, so Blender exits with code 2 (without
--python-exit-code an uncaught exception would exit 0).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import bmesh
import bpy
import numpy
from mathutils import Vector

ADDON = "lot_triangulate"


class Checks:
    """Collects pass/fail lines, so one run reports every failed check, not only the first."""

    def __init__(self):
        self.passed = 0
        self.failed = []

    def check(self, condition, what):
        print(f"blender test: {'ok  ' if condition else 'FAIL'} {what}", flush=True)
        if condition:
            self.passed += 1
        else:
            self.failed.append(what)


def cli_summary(cli, cloud, *flags):
    """The lot command line's counts for the same file (with ``flags``): the reference."""
    with tempfile.TemporaryDirectory() as folder:
        run = subprocess.run([cli, cloud, "-o", os.path.join(folder, "mesh.ply"), "--json", "-q",
                              *flags], check=True, capture_output=True, text=True)
    return json.loads(run.stdout)


def import_ply(path):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    if bpy.app.version >= (4, 0, 0):  # the Python importer is gone; the C++ one replaced it
        bpy.ops.wm.ply_import(filepath=path)
    else:
        bpy.ops.import_mesh.ply(filepath=path)
    obj = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = obj
    return obj


def check_mesh(checks, obj, expected_faces, label):
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    try:
        faces = len(bm.faces)
        checks.check(faces == expected_faces,
                     f"{label}: {faces} faces, the lot CLI makes {expected_faces}")
        checks.check(all(len(f.verts) == 3 for f in bm.faces), f"{label}: all faces are triangles")
        over = sum(1 for e in bm.edges if len(e.link_faces) > 2)
        wire = sum(1 for e in bm.edges if not e.link_faces)
        checks.check(over == 0 and wire == 0,
                     f"{label}: no non-manifold edge ({over} with >2 faces, {wire} wire)")
        # bmesh calls a loose vertex non-manifold; the cloud's unused points are loose by design.
        bad_vertices = sum(1 for v in bm.verts if v.link_faces and not v.is_manifold)
        checks.check(bad_vertices == 0, f"{label}: no non-manifold vertex ({bad_vertices})")
        flipped = sum(1 for e in bm.edges if e.is_manifold and not e.is_contiguous)
        checks.check(flipped == 0, f"{label}: consistently oriented ({flipped} flipped edges)")
        boundary = sum(1 for e in bm.edges if e.is_boundary)
        print(f"blender test: {label}: {len(bm.verts)} vertices, {boundary} boundary edges")
    finally:
        bm.free()


def check_denoise(checks, obj, cli, cloud, label):
    """Denoise raw scans is off by default; on, it reaches lot: the CLI's --denoise mesh, with
    the outliers and thinned points left out as loose vertices."""
    prop = bpy.ops.mesh.lot_triangulate.get_rna_type().properties["denoise"]
    checks.check(prop.type == "BOOLEAN" and prop.default is False
                 and prop.name == "Denoise raw scans",
                 f"{label}: Denoise raw scans is a switch, off by default ({prop.default})")
    reference = cli_summary(cli, cloud, "--denoise")
    result = bpy.ops.mesh.lot_triangulate(new_object=True, denoise=True)
    denoised = bpy.context.active_object
    checks.check(result == {"FINISHED"} and denoised is not obj, f"{label}: denoise {result}")
    check_mesh(checks, denoised, reference["triangles"], f"{label} (denoise)")
    mesh = denoised.data
    on_faces = numpy.zeros(len(mesh.vertices), dtype=bool)
    corners = numpy.empty(len(mesh.loops), dtype=numpy.int32)
    mesh.loops.foreach_get("vertex_index", corners)
    on_faces[corners] = True
    left_out = reference["outliers"] + reference["thinned_points"]
    used = reference["distinct_points"] - reference["unused_points"] - left_out
    checks.check(left_out > 0 and int(on_faces.sum()) == used,
                 f"{label} (denoise): {int(on_faces.sum())} vertices on faces, the CLI uses {used} "
                 f"({reference['outliers']} outliers, {reference['thinned_points']} thinned)")
    bpy.data.objects.remove(denoised)


def check_cancel(checks, obj):
    """Esc sets the job's cancel flag; lot must then stop with CancelledError, not a mesh."""
    op = sys.modules[f"{ADDON}.triangulate_op"]
    points = numpy.empty(3 * len(obj.data.vertices), dtype=numpy.float32)
    obj.data.vertices.foreach_get("co", points)
    job = op._Job(obj.name, None, points.reshape(-1, 3), {})
    job.cancel = True
    job.run()
    checks.check(isinstance(job.error, op.lot.CancelledError) and job.triangles is None,
                 f"cancel: the run stops with {type(job.error).__name__}")


def render(obj, path):
    """A Cycles CPU picture of obj: clay with its triangle edges drawn, soft light."""
    scene = bpy.context.scene
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    centre = sum(corners, Vector()) / 8
    radius = max((c - centre).length for c in corners)

    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    direction = Vector((0.9, -1.0, 0.55)).normalized()
    half_fov = camera.data.angle / 2
    camera.location = centre + direction * (radius / math.sin(half_fov)) * 1.05
    camera.rotation_euler = (centre - camera.location).to_track_quat("-Z", "Y").to_euler()

    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(40), math.radians(10), math.radians(30))
    scene.collection.objects.link(sun)
    scene.world = scene.world or bpy.data.worlds.new("world")
    scene.world.use_nodes = True
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (.8, .85, .9, 1)

    material = bpy.data.materials.new("clay")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    clay = nodes["Principled BSDF"]
    clay.inputs["Base Color"].default_value = (0.8, 0.55, 0.4, 1)
    edges = nodes.new("ShaderNodeBsdfDiffuse")
    edges.inputs["Color"].default_value = (0.05, 0.05, 0.05, 1)
    wire = nodes.new("ShaderNodeWireframe")
    wire.use_pixel_size = True
    wire.inputs["Size"].default_value = 1.0
    mix = nodes.new("ShaderNodeMixShader")
    links.new(wire.outputs["Fac"], mix.inputs["Fac"])
    links.new(clay.outputs["BSDF"], mix.inputs[1])
    links.new(edges.outputs["BSDF"], mix.inputs[2])
    links.new(mix.outputs["Shader"], nodes["Material Output"].inputs["Surface"])
    obj.data.materials.clear()
    obj.data.materials.append(material)

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 800, 600
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def check_render(checks, path):
    image = bpy.data.images.load(path)
    pixels = numpy.array(image.pixels[:]).reshape(-1, 4)[:, :3]
    background = pixels[0]  # a corner: the camera frames the mesh with a margin
    covered = float(numpy.mean(numpy.abs(pixels - background).sum(axis=1) > 0.1))
    checks.check(0.05 < covered < 0.95, f"render: {path}, the mesh covers {covered:.0%}")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="test_blender.py")
    parser.add_argument("--cli", required=True, help="the lot command line, for the reference")
    parser.add_argument("--render", help="render the first cloud's mesh to this PNG")
    parser.add_argument("clouds", nargs="+")
    args = parser.parse_args(argv)

    checks = Checks()
    bpy.ops.preferences.addon_enable(module=ADDON)
    checks.check(hasattr(bpy.ops.mesh, "lot_triangulate"), "the add-on registers its operator")

    for number, cloud in enumerate(args.clouds):
        label = os.path.basename(cloud)
        expected = cli_summary(args.cli, cloud)["triangles"]
        obj = import_ply(cloud)
        points = len(obj.data.vertices)
        checks.check(points > 0 and not obj.data.polygons, f"{label}: imported {points} points")
        result = bpy.ops.mesh.lot_triangulate()
        checks.check(result == {"FINISHED"}, f"{label}: the operator returns {result}")
        checks.check(len(obj.data.vertices) == points, f"{label}: the points are the vertices")
        check_mesh(checks, obj, expected, label)
        if number > 0:
            continue

        # A mesh with faces is refused in place (an error report, which bpy.ops raises) ...
        try:
            bpy.ops.mesh.lot_triangulate()
            refused = False
        except RuntimeError as error:
            refused = "already has" in str(error)
        checks.check(refused, f"{label}: a mesh with faces is refused in place")
        # ... and meshed into a new object on request.
        result = bpy.ops.mesh.lot_triangulate(new_object=True)
        new = bpy.context.active_object
        checks.check(result == {"FINISHED"} and new is not obj, f"{label}: New Object {result}")
        check_mesh(checks, new, expected, f"{label} (new object)")
        bpy.context.view_layer.objects.active = obj
        check_denoise(checks, obj, args.cli, cloud, label)
        check_cancel(checks, obj)
        if args.render:
            bpy.data.objects.remove(obj)
            render(new, os.path.abspath(args.render))
            check_render(checks, os.path.abspath(args.render))

    print(f"blender test: {checks.passed} passed, {len(checks.failed)} failed")
    if checks.failed:
        raise RuntimeError("blender test failed: " + "; ".join(checks.failed))


main()
