"""lot for FreeCAD: a Points feature in, a Mesh feature out, for macros, scripts and the GUI.

    import lot_freecad
    mesh_feature = lot_freecad.triangulate(points_feature, k=32)

The triangulation is liblot through the ctypes binding lot.py; both sit beside this file (the
packaging script copies them). This module does not import FreeCADGui, so it works in freecadcmd.
"""

import os

import FreeCAD
import Mesh

import lot

HERE = os.path.dirname(os.path.abspath(__file__))
ICON = os.path.join(HERE, "lot.svg")

# lot's stages in run order; FreeCAD's progress bar counts them in steps of 1%. "denoise" runs
# only with the denoise parameter, and then the first four stages run again on the points it
# kept; the bar does not go back for them.
STAGES = ("validate", "grid", "neighbours", "duplicates", "denoise", "growth", "holes", "finish")


class _FreeCADProgress:
    """lot's progress on FreeCAD's progress indicator: the status bar's bar in the GUI (where
    the user cancels with Esc or its button), percentages on the console in freecadcmd."""

    def __init__(self, label):
        self.indicator = FreeCAD.Base.ProgressIndicator()
        self.indicator.start(label, 100 * len(STAGES))
        self.step = 0

    def __call__(self, fraction, stage):
        index = STAGES.index(stage) if stage in STAGES else 0
        target = int(100 * (index + fraction))
        try:
            while self.step < target:
                self.indicator.next(True)  # True: the user may abort, which raises here
                self.step += 1
        except FreeCAD.Base.FreeCADAbort:
            return False
        return True

    def stop(self):
        self.indicator.stop()


def points_of(points_feature):
    """The feature's points in its own coordinates (Points.Points applies the Placement)."""
    to_local = points_feature.Placement.inverse()
    return [tuple(to_local.multVec(p)) for p in points_feature.Points.Points]


def triangulate(points_feature, *, name=None, progress=None, **params):
    """Meshes a Points::Feature with lot and returns the new Mesh::Feature, placed like the
    points, in the same document. ``params`` are lot's parameters (``lot.PARAMETERS``, e.g.
    ``k=32``, ``denoise=True``); ``progress(fraction, stage)`` replaces FreeCAD's progress bar
    and may return False to cancel. Raises ``lot.LotError`` (with lot's detail) and adds
    nothing on failure."""
    if not points_feature.isDerivedFrom("Points::Feature"):
        raise TypeError(f"{points_feature.Label} is a {points_feature.TypeId}, "
                        "not a Points feature")
    points = points_of(points_feature)
    reporter = progress or _FreeCADProgress(f"lot: triangulating {points_feature.Label}")
    try:
        triangles, summary = lot.triangulate_with_summary(points, progress=reporter, **params)
    finally:
        if reporter is not progress:
            reporter.stop()

    # FreeCAD meshes hold only the vertices their facets use; the cloud's duplicates, unused
    # points and (with denoise) outliers and thinned points stay in the Points feature.
    used = sorted({i for triangle in triangles for i in triangle})
    renumber = {old: new for new, old in enumerate(used)}
    vertices = [FreeCAD.Vector(*points[i]) for i in used]  # Vectors: Mesh.Mesh needs them
    facets = [(renumber[a], renumber[b], renumber[c]) for a, b, c in triangles]

    document = points_feature.Document
    feature = document.addObject("Mesh::Feature", name or f"{points_feature.Name}_lot")
    feature.Label = f"{points_feature.Label} (lot)"
    feature.Label2 = (f"lot {lot.version()}: {summary.triangles} triangles, "
                      f"{summary.boundary_loops} boundary loops, "
                      f"{summary.unused_points} unused points")
    if params.get("denoise"):
        feature.Label2 += (f", {summary.outliers} outliers, "
                           f"{summary.thinned_points} thinned points")
    feature.Mesh = Mesh.Mesh((vertices, facets))
    feature.Placement = points_feature.Placement
    return feature
