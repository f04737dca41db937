"""Headless test of the FreeCAD add-on, run as ``freecadcmd test_freecad.py`` (run_test.sh).

FreeCAD 0.20's freecadcmd takes no options with a script, so the inputs come from the
environment: FREECAD_USER_HOME (whose Mod/lot holds the installed add-on), LOT_TEST_CLI (the
lot command line, for the reference counts), LOT_TEST_CLOUDS (PLY files, ':'-separated) and
LOT_TEST_WORK (a scratch folder for the saved documents).

For each cloud: Points.insert the PLY, mesh it with lot_freecad.triangulate (what the GUI
command runs), and check with FreeCAD's own mesh checks: as many facets and components as the
lot CLI reports, no non-manifolds, no self-intersections, uniform orientation; then save the
document as FCStd, close it, reopen it and find the mesh again. The first cloud also checks that
bad parameters and a cancel raise and add nothing, that denoise=True gives the CLI's --denoise
mesh, and that the mesh follows the points' Placement. freecadcmd exits 0 on an uncaught
exception, so the result is an explicit exit code.
"""

import os
import sys
import traceback

import FreeCAD
import Points

# freecadcmd loads this file as a module, not as __main__: its folder is not on sys.path.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import Checks, cli_summary  # noqa: E402


def load_points(cloud):
    document = FreeCAD.newDocument(os.path.splitext(os.path.basename(cloud))[0])
    Points.insert(cloud, document.Name)
    features = [o for o in document.Objects if o.isDerivedFrom("Points::Feature")]
    return document, features[0]


def check_mesh(checks, feature, reference, label):
    mesh = feature.Mesh
    used = (reference["distinct_points"] - reference["unused_points"] - reference["outliers"]
            - reference["thinned_points"])
    checks.check(feature.TypeId == "Mesh::Feature", f"{label}: a {feature.TypeId}")
    checks.check(mesh.CountFacets == reference["triangles"],
                 f"{label}: {mesh.CountFacets} facets, the lot CLI makes {reference['triangles']}")
    checks.check(mesh.CountPoints == used,
                 f"{label}: {mesh.CountPoints} mesh points, the CLI uses {used}")
    checks.check(mesh.countComponents() == reference["components"],
                 f"{label}: {mesh.countComponents()} components, "
                 f"the CLI finds {reference['components']}")
    checks.check(not mesh.hasNonManifolds(), f"{label}: no non-manifolds")
    checks.check(not mesh.hasSelfIntersections(), f"{label}: no self-intersections")
    checks.check(not mesh.hasNonUniformOrientedFacets(), f"{label}: uniformly oriented")
    checks.check(not mesh.hasInvalidPoints() and not mesh.hasPointsOutOfRange()
                 and not mesh.hasFacetsOutOfRange(), f"{label}: valid points and indices")


def check_save_and_reopen(checks, document, feature, work, label):
    path = os.path.join(work, f"{document.Name}.FCStd")
    name, facets = feature.Name, feature.Mesh.CountFacets
    document.saveAs(path)
    FreeCAD.closeDocument(document.Name)
    reopened = FreeCAD.openDocument(path)
    again = reopened.getObject(name)
    checks.check(again is not None and again.Mesh.CountFacets == facets,
                 f"{label}: {path} reopens with the mesh "
                 f"({again.Mesh.CountFacets if again else 'missing'} facets)")
    FreeCAD.closeDocument(reopened.Name)


def check_failures_add_nothing(checks, lot, lot_freecad, points, label):
    document = points.Document
    before = len(document.Objects)
    try:
        lot_freecad.triangulate(points, k=2)
        message = ""
    except lot.LotError as error:
        message = str(error)
    checks.check("`k`" in message and len(document.Objects) == before,
                 f"{label}: k=2 raises ({message}) and adds nothing")
    try:
        lot_freecad.triangulate(points, progress=lambda fraction, stage: stage != "growth")
        cancelled = False
    except lot.CancelledError:
        cancelled = True
    checks.check(cancelled and len(document.Objects) == before,
                 f"{label}: a cancel raises CancelledError and adds nothing")


def check_denoise(checks, lot, lot_freecad, points, reference, label):
    """denoise is off by default and, on, gives the CLI's --denoise mesh, its counts in Label2."""
    checks.check(lot.defaults()["denoise"] is False, f"{label}: denoise is off by default")
    feature = lot_freecad.triangulate(points, name="denoised", denoise=True)
    check_mesh(checks, feature, reference, f"{label} (denoise)")
    counts = (f"{reference['outliers']} outliers, "
              f"{reference['thinned_points']} thinned points")
    checks.check(reference["thinned_points"] > 0 and feature.Label2.endswith(counts),
                 f"{label} (denoise): {feature.Label2}")
    points.Document.removeObject(feature.Name)


def check_placement(checks, lot_freecad, points, facets, label):
    """The mesh is made in the points' own coordinates and placed like them."""
    points.Placement = FreeCAD.Placement(FreeCAD.Vector(10, -5, 2),
                                         FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), 30))
    points.Document.recompute()
    feature = lot_freecad.triangulate(points, name="moved")
    # Every point of this cloud is a mesh vertex, in order: vertex i must sit on point i.
    cloud, mesh = points.Points.Points, [p.Vector for p in feature.Mesh.Points]
    gap = max((a - b).Length for a, b in zip(cloud, mesh)) if len(cloud) == len(mesh) else None
    checks.check(gap is not None and gap < 1e-5,
                 f"{label}: the mesh vertices sit on the moved points (gap {gap})")
    same_placement = (feature.Placement.Base.isEqual(points.Placement.Base, 1e-9)
                      and feature.Placement.Rotation.isSame(points.Placement.Rotation))
    checks.check(same_placement, f"{label}: the mesh is placed like the moved cloud")
    checks.check(feature.Mesh.CountFacets == facets,
                 f"{label}: the moved cloud gives {feature.Mesh.CountFacets} facets")


def main():
    checks = Checks()
    home = os.environ["FREECAD_USER_HOME"]
    cli = os.environ["LOT_TEST_CLI"]
    clouds = os.environ["LOT_TEST_CLOUDS"].split(":")
    work = os.environ["LOT_TEST_WORK"]

    import lot
    import lot_freecad

    installed = os.path.realpath(os.path.join(home, "Mod", "lot"))
    checks.check(os.path.dirname(os.path.realpath(lot_freecad.__file__)) == installed
                 and os.path.dirname(os.path.realpath(lot.__file__)) == installed,
                 f"the add-on and its binding load from {installed}")
    checks.check(lot.library_path() == os.path.join(installed, "liblot.so"),
                 f"liblot is the packaged one ({lot.library_path()})")

    for number, cloud in enumerate(clouds):
        label = os.path.basename(cloud)
        reference = cli_summary(cli, cloud)
        document, points = load_points(cloud)
        checks.check(points.Points.CountPoints == reference["points"],
                     f"{label}: Points.insert read {points.Points.CountPoints} points")
        feature = lot_freecad.triangulate(points)
        check_mesh(checks, feature, reference, label)
        checks.check("outliers" not in feature.Label2, f"{label}: {feature.Label2}")
        if number == 0:
            check_failures_add_nothing(checks, lot, lot_freecad, points, label)
            check_denoise(checks, lot, lot_freecad, points,
                          cli_summary(cli, cloud, "--denoise"), label)
            check_placement(checks, lot_freecad, points, reference["triangles"], label)
        document.recompute()
        check_save_and_reopen(checks, document, feature, work, label)

    print(f"freecad test: {checks.passed} passed, {len(checks.failed)} failed", flush=True)
    return 1 if checks.failed else 0


try:
    status = main()
except Exception:  # freecadcmd would print it and exit 0
    traceback.print_exc()
    status = 1
sys.stdout.flush()
sys.exit(status)
