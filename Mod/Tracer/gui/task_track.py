"""Task panel that creates a Track from two or three faces, or edits an existing Track.

    FreeCADGui.Control.showDialog(TaskTrack(faces=[(objA, 'Face1'), (objB, 'Face1')]))
    FreeCADGui.Control.showDialog(TaskTrack(faces=[a, b, c]))  # three faces: the Face C row shows
    FreeCADGui.Control.showDialog(TaskTrack(track=track))     # what setEdit does

The form is Resources/ui/track.ui. accept() runs the tracking (Tracer.makeTrack, or the edited
properties and a recompute); on an error it shows the message and the panel stays open.
"""

import contextlib
import inspect

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from . import face_label, icon, is_track, ui_file

# (Track enumeration value, text in the combo box, page of the form's stacked widget)
FIELDS = [
    ("Static", "Static", 0),
    ("Translation", "Translation", 1),
    ("NormalOffset", "Normal offset", 2),
    ("Morph", "Morph into a face", 3),
    ("Rotation", "Rotation", 4),  # page 4: the motion page, made in FaceControls
    ("Screw", "Screw motion", 4),
    ("Placements", "Keyframed placements", 4),
]
MOTION_KINDS = ("Rotation", "Screw", "Placements")
FIELD_TIPS = {
    "Static": "The face does not move: U = 0",
    "Translation": "A rigid translation: X(s,t) = x(s) + t v",
    "NormalOffset": "An offset along the unit normal: X(s,t) = x(s) + t d n(s)",
    "Morph": "The face becomes another face at time 1: U = y(s) - x(s) on the two faces' "
             "normalised parameter boxes",
    "Rotation": "The face turns by the angle about the axis through the centre, uniformly over [T0, T1]",
    "Screw": "The face turns about the axis and slides along it by the advance, uniformly over [T0, T1]",
    "Placements": "The face follows the object's placements at the given times (the screw motion "
                  "between consecutive ones); the face as linked is at the first",
}
EVOLUTIONS = [
    ("zeta", "zeta: the velocity decomposed in face A's basis {U, X_u, X_v} (the paper's Algorithm 1)"),
    ("eta", "eta: the same in face B's basis"),
    ("chi", "chi: front propagation, the velocity has no component along the curve"),
]
MAX_TARGET_FACES = 500  # morph targets listed in the combo box


def _link_sub(value):
    """(object, 'FaceN') from an App::PropertyLinkSub value ((obj, ['Face1']) or None)."""
    if not value:
        return None
    obj, subs = value[0], value[1]
    if isinstance(subs, str):
        subs = [subs]
    return (obj, subs[0] if subs else "")


def _accepts_progress(fn):
    try:
        return "progress" in inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False


@contextlib.contextmanager
def busy(text, steps=None):
    """Wait cursor and a status bar message while the tracking runs. With `steps`, also
    FreeCAD's progress bar, and yields a progress callback (done, total, t) for the tracker
    that advances it and returns False (cancel) when the user pressed Escape; without, yields
    None (the Track's own recompute shows its progress bar)."""
    QtGui.QApplication.setOverrideCursor(QtCore.Qt.WaitCursor)
    bar = FreeCADGui.getMainWindow().statusBar()
    bar.showMessage(text)
    QtGui.QApplication.processEvents(QtCore.QEventLoop.ExcludeUserInputEvents)
    indicator = None
    if steps is not None:
        indicator = FreeCAD.Base.ProgressIndicator()
        indicator.start(text, steps)
    state = {"open": indicator is not None}

    def progress(*args):
        if not state["open"]:
            return True
        try:
            indicator.next(True)
        except RuntimeError:  # Escape pressed: the indicator aborts
            state["open"] = False
            return False
        return True

    try:
        yield progress if indicator is not None else None
    finally:
        if state["open"]:
            indicator.stop()
        bar.clearMessage()
        QtGui.QApplication.restoreOverrideCursor()


class FaceControls:
    """The widgets of one face's group box (suffix 'A', 'B' or 'C')."""

    def __init__(self, form, key):
        self.key = key
        get = lambda name: getattr(form, name + key)  # noqa: E731
        self.label, self.pick, self.field, self.stack = get("face"), get("pick"), get("field"), get("stack")
        self.vector = [getattr(form, f"vector{key}{c}") for c in "xyz"]
        self.distance, self.target = get("distance"), get("target")
        for i, (value, text, _) in enumerate(FIELDS):
            self.field.addItem(text, value)
            self.field.setItemData(i, FIELD_TIPS[value], QtCore.Qt.ToolTipRole)
        self.field.currentIndexChanged.connect(self._kind_changed)
        self.face = None  # (object, 'FaceN')
        self.keyframes = []  # Placements: FreeCAD.Placement of the face's object, one per time
        self._make_motion_page()

    def _make_motion_page(self):
        """Page 4 of the stack: centre, axis, angle, advance (Screw) and keyframes (Placements)."""
        page = QtGui.QWidget()
        layout = QtGui.QFormLayout(page)

        def spins(values, lo=-1e6, hi=1e6, decimals=4):
            row = QtGui.QHBoxLayout()
            boxes = []
            for v in values:
                b = QtGui.QDoubleSpinBox()
                b.setRange(lo, hi)
                b.setDecimals(decimals)
                b.setValue(v)
                row.addWidget(b)
                boxes.append(b)
            return row, boxes

        row, self.center = spins((0, 0, 0))
        layout.addRow("Centre", row)
        row, self.axis = spins((0, 0, 1))
        layout.addRow("Axis", row)
        self.angle = QtGui.QDoubleSpinBox()
        self.angle.setRange(-36000, 36000)
        self.angle.setDecimals(4)
        self.angle.setValue(90)
        self.angle.setSuffix(" deg")
        self.advance = QtGui.QDoubleSpinBox()
        self.advance.setRange(-1e6, 1e6)
        self.advance.setDecimals(4)
        self.angleLabel, self.advanceLabel = QtGui.QLabel("Angle"), QtGui.QLabel("Advance")
        layout.addRow(self.angleLabel, self.angle)
        layout.addRow(self.advanceLabel, self.advance)
        self.keyTimes = QtGui.QLineEdit()
        self.keyTimes.setToolTip("The keyframes' times, comma separated, one per placement")
        self.keyAdd = QtGui.QPushButton("Add the object's placement")
        self.keyAdd.setToolTip("Records the face's object's current Placement as the next keyframe "
                               "(move the object between clicks)")
        self.keyClear = QtGui.QPushButton("Clear")
        self.keyCount = QtGui.QLabel()
        buttons = QtGui.QHBoxLayout()
        for w in (self.keyAdd, self.keyClear, self.keyCount):
            buttons.addWidget(w)
        self.timesLabel, self.keysLabel = QtGui.QLabel("Times"), QtGui.QLabel("Placements")
        layout.addRow(self.timesLabel, self.keyTimes)
        layout.addRow(self.keysLabel, buttons)
        self.keyAdd.clicked.connect(self._add_keyframe)
        self.keyClear.clicked.connect(lambda: self.set_keyframes([], []))
        self.motionRows = {"Rotation": [self.angleLabel, self.angle] + self.center + self.axis,
                           "Screw": [self.angleLabel, self.angle, self.advanceLabel, self.advance] + self.center + self.axis,
                           "Placements": [self.timesLabel, self.keyTimes, self.keysLabel, self.keyAdd, self.keyClear,
                                          self.keyCount]}
        self.motionPage = page
        self.stack.addWidget(page)
        self.set_keyframes([], [])

    def _add_keyframe(self):
        if not self.face or self.face[0] is None:
            return
        self.keyframes.append(FreeCAD.Placement(self.face[0].Placement))
        self.keyCount.setText(f"{len(self.keyframes)} placements")

    def set_keyframes(self, times, placements):
        self.keyframes = [FreeCAD.Placement(p) for p in placements]
        self.keyTimes.setText(", ".join(f"{t:g}" for t in times))
        self.keyCount.setText(f"{len(self.keyframes)} placements")

    def key_times(self):
        text = self.keyTimes.text().strip()
        try:
            return [float(v) for v in text.replace(";", ",").split(",") if v.strip()]
        except ValueError:
            raise ValueError(f"Face {self.key}: the keyframe times must be numbers, got {text!r}") from None

    def _show_motion_rows(self, kind):
        shown = set(map(id, self.motionRows.get(kind, [])))
        for rows in self.motionRows.values():
            for w in rows:
                w.setVisible(id(w) in shown)

    def _kind_changed(self, index):
        page = FIELDS[index][2] if 0 <= index < len(FIELDS) else 0
        self.stack.setCurrentIndex(page)
        if page == 4:
            self._show_motion_rows(FIELDS[index][0])
        # The stack takes the height of the page shown, not of its tallest page.
        for i in range(self.stack.count()):
            policy = QtGui.QSizePolicy.Preferred if i == page else QtGui.QSizePolicy.Ignored
            self.stack.widget(i).setSizePolicy(policy, policy)
        self.stack.adjustSize()

    def kind(self):
        return self.field.itemData(self.field.currentIndex())

    def set_kind(self, kind):
        i = self.field.findData(kind)
        self.field.setCurrentIndex(i if i >= 0 else 0)
        self._kind_changed(self.field.currentIndex())

    def set_face(self, face):
        self.face = face
        self.label.setText(face_label(*face) if face else "(no face: select one, then press Pick)")
        self.label.setToolTip(f"{face[0].Name}.{face[1]}" if face else "")

    def vector_value(self):
        return FreeCAD.Vector(*(s.value() for s in self.vector))

    def set_vector(self, v):
        for s, c in zip(self.vector, (v.x, v.y, v.z)):
            s.setValue(c)

    def target_value(self):
        data = self.target.itemData(self.target.currentIndex())
        if not data:
            return None
        name, sub = data.split(".", 1)
        obj = FreeCAD.ActiveDocument.getObject(name) if FreeCAD.ActiveDocument else None
        return (obj, sub) if obj is not None else None

    def fill_targets(self, doc, preferred=None):
        """Lists the faces of the document's Part objects (not this face, nor Tracer's own
        outputs) as morph targets; selects `preferred` ((obj, sub)) or keeps the current one."""
        current = self.target.itemData(self.target.currentIndex()) if self.target.count() else None
        want = f"{preferred[0].Name}.{preferred[1]}" if preferred else current
        self.target.blockSignals(True)
        self.target.clear()
        generated = set()
        for o in doc.Objects:
            if is_track(o):
                generated |= {c.Name for c in (list(getattr(o, "Frames", []) or []) + list(getattr(o, "Curves", []) or []))
                              if c is not None}
        count = 0
        for o in doc.Objects:
            if count >= MAX_TARGET_FACES:
                break
            if is_track(o) or o.Name in generated or not o.isDerivedFrom("Part::Feature"):
                continue
            try:
                n = len(o.Shape.Faces)
            except Exception:
                continue
            for i in range(1, n + 1):
                sub = f"Face{i}"
                if self.face and self.face[0] == o and self.face[1] == sub:
                    continue
                self.target.addItem(f"{o.Label}: {sub}", f"{o.Name}.{sub}")
                count += 1
        if want:
            i = self.target.findData(want)
            if i >= 0:
                self.target.setCurrentIndex(i)
        self.target.blockSignals(False)

    def field_spec(self):
        """The Tracer field for the chosen deformation (raises Tracer's errors)."""
        import Tracer

        kind = self.kind()
        if kind == "Translation":
            return Tracer.Translation(self.vector_value())
        if kind == "NormalOffset":
            return Tracer.NormalOffset(self.distance.value())
        if kind == "Morph":
            target = self.target_value()
            if target is None:
                raise ValueError(f"Face {self.key}: choose the face to morph into")
            return Tracer.Morph(target)  # (object, 'FaceN'): the Track links it
        centre = FreeCAD.Vector(*(b.value() for b in self.center))
        axis = FreeCAD.Vector(*(b.value() for b in self.axis))
        if kind == "Rotation":
            return Tracer.Rotation(centre, axis, self.angle.value())
        if kind == "Screw":
            return Tracer.Screw(centre, axis, self.angle.value(), self.advance.value())
        if kind == "Placements":
            return Tracer.Placements(self.key_times(), self.keyframes)
        return Tracer.Static()


class TaskTrack:
    """Creates a Track from two or three faces, or edits `track`. Face C's group shows for
    three faces (or a three-face Track) only; unchecking it tracks faces A and B alone."""

    current = None  # the open panel, for scripts and tests

    def __init__(self, faces=None, track=None):
        self.track = track
        self.doc = track.Document if track is not None else FreeCAD.ActiveDocument
        self.form = FreeCADGui.PySideUic.loadUi(ui_file("track"))
        self.form.setWindowIcon(QtGui.QIcon(icon("Tracer_Track")))
        self.form.setWindowTitle("Edit Track" if track is not None else "Track intersection")
        # Fit the narrow combo view: spin and combo boxes may shrink below their text's width.
        for w in self.form.findChildren(QtGui.QAbstractSpinBox) + self.form.findChildren(QtGui.QComboBox):
            w.setMinimumWidth(70)
        self.faces = [FaceControls(self.form, "A"), FaceControls(self.form, "B"), FaceControls(self.form, "C")]
        for fc in self.faces:
            fc.pick.clicked.connect(lambda checked=False, fc=fc: self.pick_face(fc))
        for value, tip in EVOLUTIONS:
            self.form.evolution.addItem(value, value)
            self.form.evolution.setItemData(self.form.evolution.count() - 1, tip, QtCore.Qt.ToolTipRole)
        validator = QtGui.QDoubleValidator(0.0, 1e3, 20, self.form.tolerance)
        validator.setNotation(QtGui.QDoubleValidator.ScientificNotation)
        self.form.tolerance.setValidator(validator)
        if track is not None:
            self._load(track)
        else:
            faces = list(faces or [])[:3]
            three = len(faces) == 3
            faces += [None] * (3 - len(faces))
            for fc, face in zip(self.faces, faces):
                fc.set_face(face)
                fc.set_kind("Static")
                fc.set_vector(FreeCAD.Vector(0, 0, -1))
            for fc, other in zip(self.faces, (faces[1], faces[0], None)):
                if self.doc is not None:
                    fc.fill_targets(self.doc, preferred=other)
            self._show_c(three)
            self._load_preferences()
        TaskTrack.current = self

    def _load_preferences(self):
        """A new Track's frames, tolerance and evolution field: Tracer's preferences."""
        from ..features import preferences

        p = preferences.get()
        self.form.frames.setValue(p["Frames"])
        self.form.tolerance.setText(f"{p['Tolerance']:g}")
        self.form.evolution.setCurrentIndex(max(self.form.evolution.findData(p["Evolution"]), 0))

    def _show_c(self, three):
        self.form.groupC.setChecked(three)
        self.form.groupC.setVisible(three)

    def active_faces(self):
        """The controls of the faces in use: A and B, and C when its group is checked."""
        return self.faces if self.form.groupC.isChecked() else self.faces[:2]

    # --- form <-> Track --------------------------------------------------------------------
    def _load(self, track):
        from ..features.track import is_three

        self._show_c(is_three(track))
        for fc, key in zip(self.faces, "ABC"):
            if key == "C" and not is_three(track):
                fc.set_face(None)
                fc.set_kind("Static")
                fc.set_vector(FreeCAD.Vector(0, 0, -1))
                continue
            fc.set_face(_link_sub(getattr(track, "Face" + key)))
            fc.set_kind(getattr(track, "Field" + key))
            v = getattr(track, "Vector" + key)
            fc.set_vector(v if v.Length > 0 else FreeCAD.Vector(0, 0, -1))  # a start for a static face
            fc.distance.setValue(getattr(track, "Distance" + key) or 1.0)
            for boxes, name in ((fc.center, "Center"), (fc.axis, "Axis")):
                v = getattr(track, name + key)
                for b, c in zip(boxes, (v.x, v.y, v.z)):
                    b.setValue(c)
            fc.angle.setValue(getattr(track, "Angle" + key) or 90.0)
            fc.advance.setValue(getattr(track, "Advance" + key))
            fc.set_keyframes(getattr(track, "KeyTimes" + key), getattr(track, "KeyPlacements" + key))
            fc.fill_targets(self.doc, preferred=_link_sub(getattr(track, "Target" + key)))
        self.form.t0.setValue(track.T0)
        self.form.t1.setValue(track.T1)
        self.form.frames.setValue(track.FrameCount)
        self.form.tolerance.setText(f"{track.Tolerance:g}")
        i = self.form.evolution.findData(track.Evolution)
        self.form.evolution.setCurrentIndex(max(i, 0))

    def pick_face(self, fc):
        from . import selected_faces

        others = [o for o in self.faces if o is not fc]
        candidates = [f for f in selected_faces() if f not in [o.face for o in others]] or selected_faces()
        if not candidates:
            QtGui.QMessageBox.information(self.form, "Tracer", "Select a face in the 3D view first.")
            return
        fc.set_face(candidates[0])
        for c in [fc] + others:
            c.fill_targets(self.doc)

    def values(self):
        """The form's settings; raises ValueError with a message for the user."""
        for fc in self.active_faces():
            if fc.face is None or fc.face[0] is None:
                raise ValueError(f"Face {fc.key}: no face chosen")
        try:
            tolerance = float(self.form.tolerance.text())
        except ValueError:
            raise ValueError(f"Tolerance: expected a number, got {self.form.tolerance.text()!r}") from None
        if not tolerance > 0:
            raise ValueError("Tolerance must be positive")
        return {
            "t0": self.form.t0.value(),
            "t1": self.form.t1.value(),
            "frames": self.form.frames.value(),
            "tolerance": tolerance,
            "evolution": self.form.evolution.itemData(self.form.evolution.currentIndex()),
        }

    # --- task dialog interface -----------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def isAllowedAlterSelection(self):
        return True

    def isAllowedAlterView(self):
        return True

    def check(self, values, fields):
        """Builds a Tracker from the form (cheap: no tracking) so that input errors come back
        with Tracer's message before the document is touched, rather than from a failed
        recompute."""
        import Tracer

        shapes = []
        for fc in self.active_faces():
            obj, sub = fc.face
            shapes.append(obj.Shape.getElement(sub) if sub else obj.Shape)
        three = {"faceC": shapes[2], "fieldC": fields[2]} if len(shapes) == 3 else {}
        tracker = Tracer.Tracker(shapes[0], shapes[1], fieldA=fields[0], fieldB=fields[1],
                                 t0=values["t0"], t1=values["t1"], tolerance=values["tolerance"],
                                 evolution=values["evolution"], **three)
        if not three:
            tracker.times(values["frames"])

    def accept(self):
        try:
            values = self.values()
            fields = [fc.field_spec() for fc in self.active_faces()]
            with busy("Tracer: checking the input..."):
                self.check(values, fields)
        except Exception as e:
            return self._fail(e)
        ok = self._create(values, fields) if self.track is None else self._apply(values)
        if not ok:
            return False
        self._close()
        return True

    def reject(self):
        self._close()
        return True

    def _close(self):
        TaskTrack.current = None
        if self.track is not None:
            guidoc = FreeCADGui.getDocument(self.doc.Name) if self.doc is not None else None
            if guidoc is not None and guidoc.getInEdit() is not None:
                guidoc.resetEdit()  # unsetEdit closes the dialog
        FreeCADGui.Control.closeDialog()

    def _fail(self, error):
        kind = type(error).__name__
        message = str(error) or kind
        FreeCAD.Console.PrintError(f"Tracer: {message}\n")
        # Tracer's errors are named (InvalidInputError: ...); the form's own checks are not.
        QtGui.QMessageBox.critical(self.form, "Tracer", message if kind == "ValueError" else f"{kind}: {message}")
        return False

    def _create(self, values, fields):
        import Tracer

        faces = [fc.face for fc in self.active_faces()]
        try:
            own_progress = _accepts_progress(Tracer.makeTrack)
            with busy("Tracer: tracking intersection curves...", values["frames"] if own_progress else None) as progress:
                extra = {"progress": progress} if own_progress else {}
                track = Tracer.makeTrack(self.doc, faces=faces, fields=fields, name="Track", **values, **extra)
        except Exception as e:
            return self._fail(e)
        self.track_created = track
        events = len(getattr(track, "Events", []) or [])
        FreeCAD.Console.PrintMessage(
            f"Tracer: {track.Label}: {len(track.Frames)} frames on [{track.T0:g}, {track.T1:g}], {events} events\n")
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(track)
        return True

    def _changes(self, values):
        track = self.track
        new = {
            "T0": values["t0"], "T1": values["t1"], "FrameCount": values["frames"],
            "Tolerance": values["tolerance"], "Evolution": values["evolution"],
        }
        active = self.active_faces()
        if len(active) == 2:
            new["FaceC"] = None  # a two-face Track (or the third face dropped)
        for fc, key in zip(active, "ABC"):
            new["Face" + key] = fc.face
            new["Field" + key] = fc.kind()
            if fc.kind() == "Translation":
                new["Vector" + key] = fc.vector_value()
            elif fc.kind() == "NormalOffset":
                new["Distance" + key] = fc.distance.value()
            elif fc.kind() == "Morph":
                new["Target" + key] = fc.target_value()
            elif fc.kind() in MOTION_KINDS:
                spec = fc.field_spec()  # checks the inputs (raises Tracer's errors)
                if fc.kind() == "Placements":
                    new["KeyTimes" + key] = list(spec.times)
                    new["KeyPlacements" + key] = list(fc.keyframes)
                else:
                    new["Center" + key] = FreeCAD.Vector(*spec.center)
                    new["Axis" + key] = FreeCAD.Vector(*spec.axis)
                    new["Angle" + key] = spec.angle
                    if fc.kind() == "Screw":
                        new["Advance" + key] = spec.advance
        changes = {}
        for prop, value in new.items():
            old = getattr(track, prop)
            if prop.startswith(("Face", "Target")):
                same = _link_sub(old) == value
                value = (value[0], [value[1]]) if value else None
            elif prop.startswith(("Vector", "Center", "Axis")):
                same = (old - value).Length <= 1e-4  # the spin boxes' 4 decimals
            elif prop.startswith("KeyPlacements"):
                same = len(old) == len(value) and all(
                    (a.Base - b.Base).Length <= 1e-9 and abs(a.Rotation.Angle - b.Rotation.Angle) <= 1e-12
                    and (a.Rotation.Axis - b.Rotation.Axis).Length <= 1e-12 for a, b in zip(old, value))
            elif prop in ("T0", "T1"):
                same = abs(old - value) <= 0.6e-6  # 6 decimals
            elif prop.startswith("Distance"):
                same = abs(old - value) <= 0.6e-4
            elif prop == "Tolerance":
                same = abs(old - value) <= 1e-5 * abs(old)  # shown with 6 significant digits
            else:
                same = old == value
            if not same:
                changes[prop] = value
        return changes

    def _apply(self, values):
        track, doc = self.track, self.doc
        changes = self._changes(values)
        if not changes and track.isValid():
            return True
        doc.openTransaction("Edit Track")
        try:
            for prop, value in changes.items():
                setattr(track, prop, value)
            with busy("Tracer: tracking intersection curves..."):
                # The Track on its own first: inside a document recompute FreeCAD's own
                # "Recompute..." progress would hide the Track's (and its cancel).
                track.recompute()
                if track.isValid():
                    track.purgeTouched()
                    doc.recompute()  # whatever uses the Track
            # The Track keeps the exception of a failed execute: FreeCAD 0.20 treats one that is
            # a NotImplementedError (Tracer.UnsupportedError) as "no execute" and reports nothing.
            error = getattr(track.Proxy, "last_error", None)
            if error is not None:
                raise error
            if not track.isValid():
                raise RuntimeError(track.getStatusString() or "the Track failed to recompute")
        except Exception as e:
            doc.abortTransaction()
            try:  # back to the Track as it was
                if not track.isValid() or "Touched" in track.State:
                    with busy("Tracer: restoring the Track..."):
                        track.touch()
                        doc.recompute()
            except Exception:
                pass
            return self._fail(e)
        doc.commitTransaction()
        FreeCAD.Console.PrintMessage(f"Tracer: {track.Label}: {len(track.Frames)} frames on "
                                     f"[{track.T0:g}, {track.T1:g}]\n")
        return True
