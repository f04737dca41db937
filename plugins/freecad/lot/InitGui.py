# lot for FreeCAD, GUI side: the "lot" workbench with the command "Triangulate points (lot)".
# FreeCAD 0.20 runs this file with exec() and separate globals and locals, without __file__: a
# class body or method here cannot see this file's imports, so the icon is set after the class
# (its path comes from lot_freecad, a module of this folder) and Initialize imports what it uses.

import FreeCADGui
import lot_freecad


class LotWorkbench(FreeCADGui.Workbench):
    MenuText = "lot"
    ToolTip = "Local optimum triangulation: mesh point clouds through their points"

    def Initialize(self):
        import lot_freecad_gui

        commands = [lot_freecad_gui.COMMAND]
        self.appendToolbar("lot", commands)
        self.appendMenu("lot", commands)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


LotWorkbench.Icon = lot_freecad.ICON
FreeCADGui.addWorkbench(LotWorkbench())
