"""GUI smoke test of the FreeCAD add-on, run as ``freecad test_freecad_gui.py`` under Xvfb
(run_test.sh --gui). The headless test covers the meshing; this one covers what only the GUI
loads: InitGui.py registers the workbench, activating it registers the command, the command is
active for a selected Points feature, and its task panel's OK meshes the cloud.

Inputs from the environment as in test_freecad.py (LOT_TEST_CLI, LOT_TEST_CLOUDS: the first
cloud is used). Ends FreeCAD with os._exit: the GUI would otherwise keep running.
"""

import os
import sys
import traceback

import FreeCAD
import FreeCADGui
import Points

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import Checks, cli_summary  # noqa: E402


def main():
    checks = Checks()
    cloud = os.environ["LOT_TEST_CLOUDS"].split(":")[0]
    reference = cli_summary(os.environ["LOT_TEST_CLI"], cloud)

    checks.check("LotWorkbench" in FreeCADGui.listWorkbenches(), "InitGui.py adds the workbench")
    FreeCADGui.activateWorkbench("LotWorkbench")
    checks.check("Lot_Triangulate" in FreeCADGui.listCommands(), "the workbench adds the command")

    document = FreeCAD.newDocument("gui")
    Points.insert(cloud, document.Name)
    points = [o for o in document.Objects if o.isDerivedFrom("Points::Feature")][0]
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(points)
    command = FreeCADGui.Command.get("Lot_Triangulate")
    command.run()
    checks.check(FreeCADGui.Control.activeDialog(), "the command opens its task panel")
    # The open panel object is not reachable from Python: drive an identical one.
    import lot
    import lot_freecad_gui

    panel = lot_freecad_gui.TaskPanel([points])
    shown, defaults = panel.values(), lot.defaults()
    # The float widgets round to 4 decimals (1/3 shows as 0.3333).
    checks.check(all(abs(shown[name] - value) < 1e-4 for name, value in defaults.items()),
                 "the task panel shows lot's defaults")
    denoise = panel.widgets["denoise"]
    checks.check(denoise.metaObject().className() == "QCheckBox" and not denoise.isChecked()
                 and denoise.toolTip().startswith("Leave off-surface outliers out"),
                 "the task panel has Denoise raw scans, unchecked, with its tooltip")
    FreeCADGui.Control.closeDialog()
    FreeCADGui.Control.showDialog(panel)
    checks.check(panel.accept(), "OK meshes the cloud")
    meshes = [o for o in document.Objects if o.isDerivedFrom("Mesh::Feature")]
    checks.check(len(meshes) == 1 and meshes[0].Mesh.CountFacets == reference["triangles"],
                 f"one mesh with the CLI's {reference['triangles']} facets")
    checks.check(not points.ViewObject.Visibility, "the cloud is hidden")
    document.undo()
    checks.check(not [o for o in document.Objects if o.isDerivedFrom("Mesh::Feature")],
                 "undo removes the mesh")
    print(f"freecad gui test: {checks.passed} passed, {len(checks.failed)} failed", flush=True)
    return 1 if checks.failed else 0


try:
    status = main()
except Exception:
    traceback.print_exc()
    status = 1
sys.stdout.flush()
os._exit(status)
