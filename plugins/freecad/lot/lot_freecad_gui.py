"""The GUI command "Triangulate points (lot)" and its task panel of lot's parameters."""

import FreeCAD
import FreeCADGui
from PySide import QtGui

import lot
import lot_freecad

COMMAND = "Lot_Triangulate"


def _selected_points():
    return [o for o in FreeCADGui.Selection.getSelection() if o.isDerivedFrom("Points::Feature")]


class TaskPanel:
    """One widget per lot parameter, preset to the library's defaults; OK meshes every
    selected Points feature, each in its own undo step."""

    def __init__(self, features):
        self.features = features
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Triangulate points (lot)")
        self.form.setWindowIcon(QtGui.QIcon(lot_freecad.ICON))
        layout = QtGui.QFormLayout(self.form)
        names = ", ".join(f.Label for f in features)
        layout.addRow(QtGui.QLabel(f"Points: {names}"))
        defaults = lot.defaults()
        self.widgets = {}
        for parameter in lot.PARAMETERS:
            widget = self._widget(parameter, defaults[parameter.name])
            widget.setToolTip(parameter.description)
            layout.addRow(parameter.label, widget)
            self.widgets[parameter.name] = widget

    @staticmethod
    def _widget(parameter, default):
        if parameter.kind is bool:
            widget = QtGui.QCheckBox()
            widget.setChecked(default)
            return widget
        if parameter.kind is int:
            widget = QtGui.QSpinBox()
            widget.setRange(int(parameter.minimum), int(parameter.maximum or 2**31 - 1))
        else:
            widget = QtGui.QDoubleSpinBox()
            widget.setDecimals(4)
            widget.setRange(parameter.minimum, parameter.maximum)
        widget.setValue(default)
        return widget

    def values(self):
        values = {}
        for name, widget in self.widgets.items():
            values[name] = widget.isChecked() if isinstance(widget, QtGui.QCheckBox) \
                else widget.value()
        return values

    def accept(self):
        params = self.values()
        for feature in self.features:
            document = feature.Document
            document.openTransaction("Triangulate points (lot)")
            try:
                mesh = lot_freecad.triangulate(feature, **params)
            except lot.CancelledError:
                document.abortTransaction()
                FreeCAD.Console.PrintWarning(f"lot: cancelled on {feature.Label}\n")
                break
            except lot.LotError as error:
                document.abortTransaction()
                QtGui.QMessageBox.critical(self.form, "lot", f"{feature.Label}: {error}")
                return False  # the panel stays open, so the parameters can be changed
            document.commitTransaction()
            feature.ViewObject.Visibility = False
            FreeCAD.Console.PrintMessage(f"{mesh.Label}: {mesh.Label2}\n")
            document.recompute()
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        FreeCADGui.Control.closeDialog()
        return True


class TriangulateCommand:
    def GetResources(self):
        return {
            "Pixmap": lot_freecad.ICON,
            "MenuText": "Triangulate points (lot)",
            "ToolTip": "Mesh the selected point clouds through their points (local optimum "
                       "triangulation: no normals, no radius)",
        }

    def IsActive(self):
        return bool(_selected_points()) and not FreeCADGui.Control.activeDialog()

    def Activated(self):
        FreeCADGui.Control.showDialog(TaskPanel(_selected_points()))


FreeCADGui.addCommand(COMMAND, TriangulateCommand())
