"""Task panel that creates a Clash study from selected parts, or edits one; and the study's view
provider (icon, tree children, editing, time slider).

    FreeCADGui.Control.showDialog(TaskClash(parts=[crank, rod, frame]))
    FreeCADGui.Control.showDialog(TaskClash(study=study))     # what setEdit does
    FreeCADGui.Control.showDialog(TaskClash(assembly=asm, joint=revolute))   # FreeCAD 1.0

The form is a table, one row per part: the part, its motion kind and the motion's parameters
('x, y, z' for a translation; 'cx, cy, cz; ax, ay, az; angle' for a rotation, '...; advance'
for a screw; keyframed placements keep the keyframes they have, made by macro), then the time
range, frame count and tolerance. For an Assembly (FreeCAD 1.0) the table lists its parts and
the motions its solver gives them (read only), above the driving joint (its revolute, slider and
cylindrical joints) and the joint's start and end values. accept() makes the study (Tracer.makeClashStudy, one undo
step, a progress bar that Escape cancels) or applies the edits in one transaction.
"""

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from . import icon
from .task_track import TaskTrack
from .view_provider import ViewProviderTrack

KINDS = ["Static", "Translation", "Rotation", "Screw", "Placements"]
HINTS = {
    "Static": "",
    "Translation": "x, y, z (over [T0, T1])",
    "Rotation": "cx, cy, cz; ax, ay, az; angle in degrees",
    "Screw": "cx, cy, cz; ax, ay, az; angle in degrees; advance",
    "Placements": "keyframes (set by macro)",
}


def _numbers(text, count, what):
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise ValueError(f"{what}: expected {count} numbers, got {text!r}") from None
    if len(values) != count:
        raise ValueError(f"{what}: expected {count} numbers, got {len(values)} ({text!r})")
    return values


def parse_motion(kind, text, keep=None, what="motion"):
    """The motion of a table row: its kind and parameter text (`keep`: the motion the row had,
    for keyframed placements)."""
    import Tracer

    if kind == "Static":
        return Tracer.Static()
    groups = [g.strip() for g in text.split(";")]
    if kind == "Translation":
        return Tracer.Translation(FreeCAD.Vector(*_numbers(text, 3, what)))
    if kind in ("Rotation", "Screw"):
        need = 3 if kind == "Rotation" else 4
        if len(groups) != need:
            raise ValueError(f"{what}: a {kind.lower()} takes {need} groups separated by ';' ({HINTS[kind]})")
        centre = FreeCAD.Vector(*_numbers(groups[0], 3, what + " centre"))
        axis = FreeCAD.Vector(*_numbers(groups[1], 3, what + " axis"))
        angle = _numbers(groups[2], 1, what + " angle")[0]
        if kind == "Rotation":
            return Tracer.Rotation(centre, axis, angle)
        return Tracer.Screw(centre, axis, angle, _numbers(groups[3], 1, what + " advance")[0])
    if kind == "Placements":
        if not isinstance(keep, Tracer.Placements):
            raise ValueError(f"{what}: keyframed placements are set by macro (Tracer.makeClashStudy)")
        return keep
    raise ValueError(f"{what}: unknown motion {kind!r}")


def motion_text(field):
    """The parameter text of a motion (parse_motion's inverse)."""
    import Tracer

    if isinstance(field, Tracer.Translation):
        return "{:g}, {:g}, {:g}".format(*field.vector)
    if isinstance(field, (Tracer.Rotation, Tracer.Screw)):
        text = "{:g}, {:g}, {:g}; {:g}, {:g}, {:g}; {:g}".format(*field.center, *field.axis, field.angle)
        return text + (f"; {field.advance:g}" if isinstance(field, Tracer.Screw) else "")
    if isinstance(field, Tracer.Placements):
        return f"{len(field.times)} keyframes"
    return ""


class TaskClash:
    """Creates a Clash study of `parts`, or edits `study`."""

    current = None  # the open panel, for scripts and tests

    def __init__(self, parts=None, study=None, assembly=None, joint=None):
        from ..features import preferences
        from ..features.clash import ClashFeature

        self.study = study
        self.doc = study.Document if study is not None else FreeCAD.ActiveDocument
        if study is not None and getattr(study, "Assembly", None) is not None:
            assembly, joint = study.Assembly, study.Joint
        self.assembly = assembly
        self.form = QtGui.QWidget()
        self.form.setWindowIcon(QtGui.QIcon(icon("Tracer_Clash")))
        self.form.setWindowTitle("Edit Clash study" if study is not None else "Clash study")
        layout = QtGui.QVBoxLayout(self.form)
        self.table = QtGui.QTableWidget(0, 3, self.form)
        self.table.setHorizontalHeaderLabels(["Part", "Motion", "Parameters"])
        self.table.horizontalHeader().setStretchLastSection(True)
        self.table.verticalHeader().setVisible(False)
        layout.addWidget(self.table)
        if assembly is not None:
            self._assembly_form(layout, study, joint)
        grid = QtGui.QFormLayout()
        self.t0, self.t1 = QtGui.QDoubleSpinBox(), QtGui.QDoubleSpinBox()
        for box in (self.t0, self.t1):
            box.setRange(-1e6, 1e6)
            box.setDecimals(6)
        self.frames = QtGui.QSpinBox()
        self.frames.setRange(1, 100000)
        self.tolerance = QtGui.QLineEdit()
        grid.addRow("T0", self.t0)
        grid.addRow("T1", self.t1)
        grid.addRow("Frames", self.frames)
        grid.addRow("Tolerance", self.tolerance)
        layout.addLayout(grid)
        self.parts, self.kept = [], []
        if assembly is not None:
            from ..api.assembly import assembly_parts

            motions = ClashFeature.motions(study) if study is not None else []
            for k, part in enumerate(study.AssemblyParts if study is not None else assembly_parts(assembly)):
                self.add_row(part, motions[k] if k < len(motions) else None)
        if study is not None:
            if assembly is None:
                motions = ClashFeature.motions(study)
                for part, motion in zip(study.Parts, motions):
                    self.add_row(part, motion)
            self.t0.setValue(study.T0)
            self.t1.setValue(study.T1)
            self.frames.setValue(study.FrameCount)
            self.tolerance.setText(f"{study.Tolerance:g}")
        else:
            import Tracer

            for part in (parts or []) if assembly is None else []:
                self.add_row(part, Tracer.Static())
            self.t0.setValue(0.0)
            self.t1.setValue(1.0)
            self.frames.setValue(101)
            self.tolerance.setText(f"{preferences.get()['Tolerance']:g}")
        TaskClash.current = self

    def _assembly_form(self, layout, study, joint):
        """The driving joint and its start and end values (the Assembly form)."""
        from ..api.assembly import drivable_joints

        box = QtGui.QGroupBox(f"Assembly: {self.assembly.Label}", self.form)
        grid = QtGui.QFormLayout(box)
        self.joints = drivable_joints(self.assembly)
        self.joint = QtGui.QComboBox()
        self.joint.addItems([f"{j.Label} ({j.JointType})" for j in self.joints])
        if joint in self.joints:
            self.joint.setCurrentIndex(self.joints.index(joint))
        self.start, self.end = QtGui.QDoubleSpinBox(), QtGui.QDoubleSpinBox()
        for spin in (self.start, self.end):
            spin.setRange(-1e6, 1e6)
            spin.setDecimals(6)
        self.start.setValue(study.JointStart if study is not None else 0.0)
        self.end.setValue(study.JointEnd if study is not None else 90.0)
        grid.addRow("Joint", self.joint)
        grid.addRow("Start (degrees or mm)", self.start)
        grid.addRow("End (degrees or mm)", self.end)
        self.report = QtGui.QLabel("\n".join(study.MotionReport[:1]) if study is not None else
                                   "The parts' motions come from the assembly's solver.")
        self.report.setWordWrap(True)
        grid.addRow(self.report)
        layout.addWidget(box)

    def assembly_values(self):
        if not self.joints:
            raise ValueError(f"{self.assembly.Label} has no revolute, slider or cylindrical joint to drive it")
        return {"joint": self.joints[self.joint.currentIndex()], "start": self.start.value(), "end": self.end.value()}

    def add_row(self, part, motion):
        if self.assembly is not None:  # read only: the motion the assembly's solver gave, if any yet
            from ..features.clash import describe

            r = self.table.rowCount()
            self.table.insertRow(r)
            cells = [part.Label, type(motion).__name__ if motion is not None else "from the assembly",
                     describe(motion) if motion is not None else ""]
            for c, text in enumerate(cells):
                item = QtGui.QTableWidgetItem(text)
                item.setFlags(item.flags() & ~QtCore.Qt.ItemIsEditable)
                self.table.setItem(r, c, item)
            self.parts.append(part)
            self.kept.append(motion)
            return
        r = self.table.rowCount()
        self.table.insertRow(r)
        item = QtGui.QTableWidgetItem(part.Label)
        item.setFlags(item.flags() & ~QtCore.Qt.ItemIsEditable)
        self.table.setItem(r, 0, item)
        combo = QtGui.QComboBox()
        combo.addItems(KINDS)
        kind = type(motion).__name__
        combo.setCurrentIndex(KINDS.index(kind) if kind in KINDS else 0)
        combo.currentIndexChanged.connect(lambda _=0, r=r: self._kind_changed(r))
        self.table.setCellWidget(r, 1, combo)
        edit = QtGui.QLineEdit(motion_text(motion))
        edit.setPlaceholderText(HINTS.get(kind, ""))
        self.table.setCellWidget(r, 2, edit)
        self.parts.append(part)
        self.kept.append(motion)
        self._kind_changed(r)

    def _kind_changed(self, r):
        kind = self.table.cellWidget(r, 1).currentText()
        edit = self.table.cellWidget(r, 2)
        edit.setPlaceholderText(HINTS[kind])
        edit.setEnabled(kind not in ("Static", "Placements"))
        if kind == "Placements":
            edit.setText(motion_text(self.kept[r]))

    def set_motion(self, r, kind, text=""):
        """Sets row r's motion kind and parameters (for scripts and tests)."""
        self.table.cellWidget(r, 1).setCurrentIndex(KINDS.index(kind))
        self.table.cellWidget(r, 2).setText(text)

    def motions(self):
        return [parse_motion(self.table.cellWidget(r, 1).currentText(), self.table.cellWidget(r, 2).text(),
                             self.kept[r], f"{self.parts[r].Label}: motion") for r in range(self.table.rowCount())]

    def values(self):
        try:
            tolerance = float(self.tolerance.text())
        except ValueError:
            raise ValueError(f"Tolerance: not a number: {self.tolerance.text()!r}") from None
        return {"t0": self.t0.value(), "t1": self.t1.value(), "frames": self.frames.value(), "tolerance": tolerance}

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        from .task_track import busy

        try:
            values = self.values()
            motions = self.motions() if self.assembly is None else None
            driving = self.assembly_values() if self.assembly is not None else None
        except Exception as e:
            return self._fail(e)
        try:
            with busy("Tracer: clash study...", values["frames"]) as progress:
                if self.assembly is not None and self.study is None:
                    import Tracer

                    self.study = Tracer.makeClashStudy(self.doc, assembly=self.assembly, progress=progress,
                                                       **driving, **values)
                elif self.assembly is not None:
                    self._apply(None, values, progress, driving)
                elif self.study is None:
                    import Tracer

                    self.study = Tracer.makeClashStudy(self.doc, list(zip(self.parts, motions)), progress=progress,
                                                       **values)
                else:
                    self._apply(motions, values, progress)
        except Exception as e:
            return self._fail(e)
        FreeCAD.Console.PrintMessage(f"Tracer: {self.study.Label}: {len(self.study.Clashes)} clash rows\n")
        self._close()
        return True

    def _apply(self, motions, values, progress, driving=None):
        """The edits in one transaction: the motions, or for an assembly the driving joint and
        its values (`driving`), and the time range; then the recompute."""
        from ..features.clash import motion_to_json
        from ..features.document import transaction

        study = self.study
        with transaction(self.doc, "Edit Clash study"):
            if driving is not None:
                study.Joint = driving["joint"]
                study.JointStart, study.JointEnd = driving["start"], driving["end"]
            else:
                study.Motions = [motion_to_json(m) for m in motions]
            study.T0, study.T1, study.FrameCount = values["t0"], values["t1"], values["frames"]
            study.Tolerance = values["tolerance"]
            study.Proxy.progress = progress
            try:
                study.recompute()
            finally:
                study.Proxy.progress = None
            error = getattr(study.Proxy, "last_error", None)
            if error is not None:
                raise error

    def reject(self):
        self._close()
        return True

    def _close(self):
        TaskClash.current = None
        if self.study is not None and self.doc is not None:
            guidoc = FreeCADGui.getDocument(self.doc.Name)
            if guidoc is not None and guidoc.getInEdit() is not None:
                guidoc.resetEdit()
        FreeCADGui.Control.closeDialog()

    _fail = TaskTrack._fail  # the message in the report view and a message box


class ViewProviderClash(ViewProviderTrack):
    """Set by Tracer.features.clash on a study's view object: ViewProviderClash(obj.ViewObject).
    As the Track's (editing by double click, deleting the children with it), with the study's
    icon, children (curves, clash sheet), task panel and context menu."""

    def getIcon(self):
        return icon("Tracer_Clash")

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        if obj is None:
            return []
        children = [o for o in (getattr(obj, "Curves", None) or []) if o is not None]
        if getattr(obj, "ClashSheet", None) is not None:
            children.append(obj.ClashSheet)
        return children

    EDIT_TEXT, EDIT_ICON = "Edit Clash study...", "Tracer_Clash"

    def task(self, obj):
        return TaskClash(study=obj)

    def setupContextMenu(self, vobj, menu):
        self.add_edit_actions(vobj, menu)
        animation = QtGui.QAction(QtGui.QIcon(icon("Tracer_TimeSlider")), "Export animation...", menu)
        obj = vobj.Object

        def export():
            from . import share_menu

            share_menu.export_animation_dialog(obj)  # the parts moved by their motions, the curves drawn

        animation.triggered.connect(export)
        menu.addAction(animation)
