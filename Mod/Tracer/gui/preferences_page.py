"""Edit -> Preferences -> Tracer: the page (Resources/ui/preferences.ui) over
Tracer.features.preferences. InitGui registers it at start-up::

    FreeCADGui.addPreferencePage(PreferencesPage, "Tracer")

FreeCAD makes one PreferencesPage per opening of the dialog, calls loadSettings() to fill it
and saveSettings() on OK or Apply. A value the page cannot store (a tolerance that is not a
positive number) is reported and left as it was; the rest is stored.
"""

import FreeCAD
import FreeCADGui
from PySide import QtGui

from ..features import preferences
from . import ui_file

SKETCH_MODES = [("auto", "every frame, at most about 101"), ("all", "every frame"), ("every", "every k-th frame"),
                ("none", "no frame")]
TIMELINE_PLACES = [("document", "beside the document"), ("folder", "in the folder below"), ("none", "nowhere (no plot)")]
EVOLUTIONS = [("zeta", "zeta (face A's basis)"), ("eta", "eta (face B's basis)"), ("chi", "chi (front propagation)")]
GROUP = "Tracer"


class ColorButton:
    """A push button that shows a colour and opens a colour dialog; holds a packed 0xRRGGBBAA."""

    def __init__(self, button):
        self.button = button
        self.packed = 0
        button.clicked.connect(self.choose)

    def set(self, packed):
        self.packed = int(packed)
        r, g, b = (int(round(c * 255)) for c in preferences.rgb(self.packed))
        pixmap = QtGui.QPixmap(40, 14)
        pixmap.fill(QtGui.QColor(r, g, b))
        self.button.setIcon(QtGui.QIcon(pixmap))
        self.button.setIconSize(pixmap.size())
        self.button.setText(f"#{r:02x}{g:02x}{b:02x}")

    def choose(self):
        r, g, b = (int(round(c * 255)) for c in preferences.rgb(self.packed))
        color = QtGui.QColorDialog.getColor(QtGui.QColor(r, g, b), self.button, "Curve colour")
        if color.isValid():
            self.set(preferences.packed((color.redF(), color.greenF(), color.blueF())))


def _fill(combo, items):
    combo.clear()
    for value, text in items:
        combo.addItem(text, value)


def _select(combo, value):
    i = combo.findData(value)
    combo.setCurrentIndex(max(i, 0))


class PreferencesPage:
    """The Tracer page of FreeCAD's preferences dialog (its `form` is the widget shown)."""

    current = None  # the page last made, for tests and macros

    def __init__(self, parent=None):
        self.form = FreeCADGui.PySideUic.loadUi(ui_file("preferences"))
        f = self.form
        validator = QtGui.QDoubleValidator(1e-14, 1.0, 20, f.tolerance)
        validator.setNotation(QtGui.QDoubleValidator.ScientificNotation)
        f.tolerance.setValidator(validator)
        f.frames.setRange(1, 1000000)
        f.sketchEvery.setRange(1, 1000000)
        f.lineWidth.setRange(0.5, 20.0)
        f.lineWidth.setSingleStep(0.5)
        f.lineWidth.setDecimals(1)
        _fill(f.evolution, EVOLUTIONS)
        _fill(f.sketchMode, SKETCH_MODES)
        _fill(f.timelinePlace, TIMELINE_PLACES)
        self.curve_color = ColorButton(f.curveColor)
        self.frame_curve_color = ColorButton(f.frameCurveColor)
        f.sketchMode.currentIndexChanged.connect(self._enable)
        f.timelinePlace.currentIndexChanged.connect(self._enable)
        f.browseFolder.clicked.connect(self._browse)
        PreferencesPage.current = self

    def _enable(self, *args):
        f = self.form
        f.sketchEvery.setEnabled(f.sketchMode.itemData(f.sketchMode.currentIndex()) == "every")
        folder = f.timelinePlace.itemData(f.timelinePlace.currentIndex()) == "folder"
        f.timelineFolder.setEnabled(folder)
        f.browseFolder.setEnabled(folder)

    def _browse(self):
        chosen = QtGui.QFileDialog.getExistingDirectory(self.form, "Folder of the timeline images",
                                                        self.form.timelineFolder.text())
        if chosen:
            self.form.timelineFolder.setText(chosen)

    def loadSettings(self):
        f, p = self.form, preferences.get()
        f.tolerance.setText(f"{p['Tolerance']:g}")
        f.frames.setValue(p["Frames"])
        _select(f.evolution, p["Evolution"])
        self.curve_color.set(p["CurveColor"])
        self.frame_curve_color.set(p["FrameCurveColor"])
        f.lineWidth.setValue(p["LineWidth"])
        _select(f.sketchMode, p["SketchMode"])
        f.sketchEvery.setValue(p["SketchEvery"])
        _select(f.timelinePlace, p["TimelinePlace"])
        f.timelineFolder.setText(p["TimelineFolder"])
        self._enable()

    def values(self):
        """The page's values by preference name (the tolerance as typed, checked on save)."""
        f = self.form
        return {
            "Tolerance": f.tolerance.text(),
            "Frames": f.frames.value(),
            "Evolution": f.evolution.itemData(f.evolution.currentIndex()),
            "CurveColor": self.curve_color.packed,
            "FrameCurveColor": self.frame_curve_color.packed,
            "LineWidth": f.lineWidth.value(),
            "SketchMode": f.sketchMode.itemData(f.sketchMode.currentIndex()),
            "SketchEvery": f.sketchEvery.value(),
            "TimelinePlace": f.timelinePlace.itemData(f.timelinePlace.currentIndex()),
            "TimelineFolder": f.timelineFolder.text().strip(),
        }

    def saveSettings(self):
        problems = []
        for name, value in self.values().items():
            try:
                if name == "Tolerance":
                    value = float(value)
                preferences.set_value(name, value)
            except ValueError as e:
                problems.append(f"{name}: {e}")
        for text in problems:
            FreeCAD.Console.PrintError(f"Tracer preferences not stored: {text}\n")


def register():
    """Adds the page to Edit -> Preferences (once) with the workbench's icon for its group."""
    import os

    from . import resources_dir

    icons = os.path.join(resources_dir(), "icons")
    FreeCADGui.addIconPath(icons)  # the dialog looks for 'preferences-tracer' there
    FreeCADGui.addPreferencePage(PreferencesPage, GROUP)
