# GUI test of the Tracer workbench, run by the FreeCAD GUI under Xvfb (see CMakeLists.txt):
#     TRACER_TEST_OUT=<dir> xvfb-run -a freecad tests/gui/test_gui.py
# FreeCAD runs this file during start-up, so the test itself runs from the event loop once the
# main window is up. It drives the commands, the task panel and the time slider as a user would
# (through their widgets), prints one line per check and 'N passed, N failed', saves screenshots
# into TRACER_TEST_OUT, closes the documents without saving and exits non-zero on any failure
# or on a Python traceback in the report view.
import math
import os
import sys
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

OUT = os.environ.get("TRACER_TEST_OUT") or os.path.join(tempfile.gettempdir(), "tracer_gui_test")
TORUS_MOTION = FreeCAD.Vector(0, 0, -4)

passed, failed = [], []
expected_failures = []  # (start, end) of report view text written by intentionally failing recomputes


def check(name, condition, detail=""):
    (passed if condition else failed).append(name)
    print(f"{'PASS' if condition else 'FAIL'}: {name}{'' if condition or not detail else ' -- ' + str(detail)}")
    sys.stdout.flush()
    return condition


def report_view():
    mw = FreeCADGui.getMainWindow()
    view = mw.findChild(QtGui.QTextEdit, "Report view")
    return view.toPlainText() if view is not None else ""


def pump(ms=50):
    """Lets the GUI process its events for about `ms` milliseconds."""
    loop = QtCore.QEventLoop()
    QtCore.QTimer.singleShot(ms, loop.quit)
    loop.exec_()


def dialog_closed(seconds=10):
    """Pumps events until no task dialog is open (a closed panel is deleted later, by the event
    loop: under load 200 ms is not always enough, and a new panel opened before then is deleted
    with it). False if one is still open after `seconds`."""
    for _ in range(int(seconds * 20)):
        if not FreeCADGui.Control.activeDialog():
            pump(50)
            return True
        pump(50)
    return False


class ModalCloser:
    """Closes the next modal message box (an error shown by the panel), keeping its text."""

    def __init__(self):
        self.text = None
        self.tries = 0
        QtCore.QTimer.singleShot(100, self.poll)

    def poll(self):
        w = QtGui.QApplication.activeModalWidget()
        if isinstance(w, QtGui.QMessageBox):
            self.text = w.text()
            w.done(0)
        elif self.tries < 100:
            self.tries += 1
            QtCore.QTimer.singleShot(100, self.poll)


class ModalAnswerer:
    """Answers every modal message box until stopped: Yes to a question (the progress bar's
    'abort?'), OK to the rest; keeps their texts."""

    def __init__(self):
        self.texts = []
        self.running = True
        QtCore.QTimer.singleShot(50, self.poll)

    def poll(self):
        if not self.running:
            return
        w = QtGui.QApplication.activeModalWidget()
        if isinstance(w, QtGui.QMessageBox):
            self.texts.append(w.text())
            yes = w.button(QtGui.QMessageBox.Yes)
            (yes.click() if yes is not None else w.done(0))
        QtCore.QTimer.singleShot(50, self.poll)

    def stop(self):
        self.running = False


def command_active(name):
    cmd = FreeCADGui.Command.get(name)
    return cmd is not None and cmd.isActive()


def select_faces(doc, *objects):
    FreeCADGui.Selection.clearSelection()
    for obj in objects:
        FreeCADGui.Selection.addSelection(doc.Name, obj.Name, "Face1")
    pump()


def screenshot(guidoc, name, width, height):
    """Saves the isometric, fitted 3D view (nothing selected) as OUT/name."""
    FreeCADGui.Selection.clearSelection()
    view = guidoc.ActiveView
    view.viewIsometric()
    view.fitAll()
    pump(300)
    shot = os.path.join(OUT, name)
    view.saveImage(shot, width, height, "Current")
    check(f"screenshot {name} saved", os.path.isfile(shot) and os.path.getsize(shot) > 1000, shot)


def run():
    mw = FreeCADGui.getMainWindow()
    mw.resize(1500, 950)
    FreeCADGui.activateWorkbench("TracerWorkbench")
    pump()
    check("Tracer workbench active", FreeCADGui.activeWorkbench().name() == "TracerWorkbench",
          FreeCADGui.activeWorkbench().name())
    commands = FreeCADGui.listCommands()
    for name in ("Tracer_Track", "Tracer_TimeSlider", "Tracer_Timeline", "Tracer_Demo"):
        check(f"{name} registered", name in commands)

    from Tracer import demo
    from Tracer.gui import is_track, task_track, time_slider
    from Tracer.gui.view_provider import ViewProviderTrack

    doc = FreeCAD.newDocument("TracerGuiTest")
    torus, plane = demo.make_scenario(doc)
    doc.recompute()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    pump()

    FreeCADGui.Selection.clearSelection()
    check("Tracer_Track inactive without a selection", not command_active("Tracer_Track"))
    FreeCADGui.Selection.addSelection(doc.Name, torus.Name, "Face1")
    check("Tracer_Track inactive with one face", not command_active("Tracer_Track"))
    select_faces(doc, torus, plane)
    check("Tracer_Track active with two faces", command_active("Tracer_Track"))
    check("Tracer_TimeSlider inactive without a Track", not command_active("Tracer_TimeSlider"))

    # --- the task panel, filled in through its widgets ---------------------------------------
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if not check("task panel open", panel is not None and FreeCADGui.Control.activeDialog()):
        return
    form = panel.form
    check("face A is the torus", "Torus" in form.faceA.text(), form.faceA.text())
    check("face B is the plane", "Plane" in form.faceB.text(), form.faceB.text())
    check("no face C row for two faces", form.groupC.isHidden() and not form.groupC.isChecked())
    form.fieldA.setCurrentIndex(form.fieldA.findData("Translation"))
    check("translation page shown", form.stackA.currentWidget() is form.pageTranslationA)
    form.vectorAx.setValue(TORUS_MOTION.x)
    form.vectorAy.setValue(TORUS_MOTION.y)
    form.vectorAz.setValue(TORUS_MOTION.z)
    form.fieldB.setCurrentIndex(form.fieldB.findData("Static"))
    form.frames.setValue(11)
    form.t0.setValue(0.1)
    form.t1.setValue(0.4)
    form.tolerance.setText("1e-7")
    form.evolution.setCurrentIndex(form.evolution.findData("zeta"))
    pump(200)
    form.grab().save(os.path.join(OUT, "panel.png"))

    # A bad input: an error message, the panel stays open, the document is unchanged.
    names = sorted(o.Name for o in doc.Objects)
    form.vectorAz.setValue(0.0)
    closer = ModalCloser()
    ok = panel.accept()
    check("accept with a zero translation fails", ok is False)
    check("the error is shown in a message box", closer.text and "zero" in closer.text, closer.text)
    check("the panel stays open after an error",
          FreeCADGui.Control.activeDialog() and task_track.TaskTrack.current is panel)
    check("the document is unchanged after an error", sorted(o.Name for o in doc.Objects) == names)
    form.vectorAz.setValue(TORUS_MOTION.z)

    # Cancel a long run with Escape in the progress bar: confirm, then the document is unchanged.
    form.frames.setValue(20000)
    answers = ModalAnswerer()

    def press_escape():  # once the run is under way (the progress bar's event filter is in)
        if answers.running and not answers.texts:
            QtGui.QApplication.postEvent(
                mw, QtGui.QKeyEvent(QtCore.QEvent.KeyPress, QtCore.Qt.Key_Escape, QtCore.Qt.NoModifier))
            QtCore.QTimer.singleShot(50, press_escape)

    QtCore.QTimer.singleShot(50, press_escape)  # (an unloaded machine runs the 20000 frames in well under a second)
    start = len(report_view())
    ok = panel.accept()
    pump(200)
    expected_failures.append((start, len(report_view())))  # the cancelled recompute's traceback
    check("a cancelled run fails", ok is False)
    check("the abort was asked and confirmed", answers.texts and "abort" in answers.texts[0], answers.texts)
    check("the cancel is reported", any("Cancel" in t for t in answers.texts), answers.texts)
    check("the document is unchanged after a cancel", sorted(o.Name for o in doc.Objects) == names,
          sorted(o.Name for o in doc.Objects))
    check("the panel stays open after a cancel", task_track.TaskTrack.current is panel)
    answers.stop()
    form.frames.setValue(11)

    ok = panel.accept()
    pump(200)
    check("accept succeeds", ok is True)
    check("the panel is closed", not FreeCADGui.Control.activeDialog())
    found = [o for o in doc.Objects if is_track(o)]
    if not check("one Track in the document", len(found) == 1, [o.Name for o in doc.Objects]):
        return
    track = found[0]
    check("Track has 11 frames", len(track.Frames) == 11, len(track.Frames))
    check("new Track is up to date (no recompute pending)", "Touched" not in track.State, track.State)
    check("Track fields", (track.FieldA, track.FieldB) == ("Translation", "Static"), (track.FieldA, track.FieldB))
    check("Track vector", (track.VectorA - TORUS_MOTION).Length < 1e-12, track.VectorA)
    check("Track time range", (track.T0, track.T1, track.FrameCount) == (0.1, 0.4, 11),
          (track.T0, track.T1, track.FrameCount))
    check("Track faces", track.FaceA[0] == torus and track.FaceB[0] == plane)
    check("one loop in every frame", all(len(c.Shape.Edges) == 1 for c in track.Curves),
          [len(c.Shape.Edges) for c in track.Curves])
    vp = track.ViewObject.Proxy
    check("view provider is ViewProviderTrack", isinstance(vp, ViewProviderTrack), type(vp).__name__)
    children = vp.claimChildren()
    check("tree children: frames, curves, event sheet",
          children[:11] == list(track.Frames) and track.EventSheet in children and
          all(c in children for c in track.Curves), [c.Name for c in children])
    check("Track icon exists", os.path.isfile(vp.getIcon()), vp.getIcon())
    check("view provider state is None", vp.__getstate__() is None and vp.dumps() is None)
    menu = QtGui.QMenu()
    vp.setupContextMenu(track.ViewObject, menu)
    check("context menu: Edit Track, Time slider, Timeline plot",
          [a.text() for a in menu.actions()][:3] == ["Edit Track...", "Time slider", "Timeline plot"],
          [a.text() for a in menu.actions()])

    # --- the time slider ---------------------------------------------------------------------
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(track)
    check("Tracer_TimeSlider active with a Track", command_active("Tracer_TimeSlider"))
    FreeCADGui.runCommand("Tracer_TimeSlider")
    pump(200)
    dock = time_slider.instance()
    if not check("time slider open", dock is not None and dock.isVisible()):
        return
    check("time slider shows the Track", dock.track() == track)
    before = track.Time
    touched_before = "Touched" in track.State
    dock.slider.setValue(500)
    pump(100)
    check("slider moved: Time changed", track.Time != before, (before, track.Time))
    check("slider at the middle: Time = 0.25", abs(track.Time - 0.25) < 1e-12, track.Time)
    edges = track.Shape.Edges
    check("Track shape: one curve at t = 0.25", len(edges) == 1, len(edges))
    if edges:
        pts = edges[0].discretize(50)
        worst = max(max(demo.torus_distance(p, track.Time), abs(p.z)) for p in pts)
        check("curve at t = 0.25 on both surfaces", worst < 1e-6, worst)
    check("setting Time leaves the Track up to date", touched_before or "Touched" not in track.State,
          track.State)
    dock.snap.setChecked(True)
    dock.slider.setValue(520)  # 0.256: snaps to the frame at 0.25
    check("snap to frames", abs(track.Time - 0.25) < 1e-12, track.Time)
    dock.snap.setChecked(False)
    dock.slider.setValue(1000)
    check("slider at the end: Time = T1", abs(track.Time - 0.4) < 1e-12, track.Time)
    dock.slider.setValue(700)
    pump(100)

    # --- the timeline plot -------------------------------------------------------------------
    check("Tracer_Timeline active with a Track", command_active("Tracer_Timeline"))
    FreeCADGui.runCommand("Tracer_Timeline")
    pump(200)
    from Tracer.gui import timeline_view

    plot = timeline_view.instance()
    if check("timeline dock open", plot is not None and plot.isVisible()):
        check("timeline shows the Track's PNG", plot.track == track and plot.pixmap is not None
              and not plot.pixmap.isNull() and os.path.exists(track.Timeline), track.Timeline)
        check("timeline image is drawn", plot.image.pixmap() is not None and plot.image.pixmap().width() > 100)
        plot.grab().save(os.path.join(OUT, "timeline_dock.png"))

    # --- editing the Track (double click / setEdit) --------------------------------------------
    guidoc = FreeCADGui.getDocument(doc.Name)
    dialog_closed()
    guidoc.setEdit(track.Name, 0)
    pump(200)
    panel = task_track.TaskTrack.current
    if check("edit panel open", panel is not None and panel.track == track):
        check("edit panel shows the Track", panel.form.frames.value() == 11 and
              panel.form.fieldA.itemData(panel.form.fieldA.currentIndex()) == "Translation" and
              abs(panel.form.vectorAz.value() + 4) < 1e-12)
        panel.form.frames.setValue(6)
        ok = panel.accept()
        pump(200)
        check("edit accepted", ok is True)
        check("edited Track has 6 frames", len(track.Frames) == 6 and track.FrameCount == 6, len(track.Frames))
        check("edit mode left", guidoc.getInEdit() is None and not FreeCADGui.Control.activeDialog())
        check("edited Track is valid", track.isValid(), track.State)
    # A failing edit: the message is shown, the panel stays open, the Track is as it was.
    dialog_closed()
    guidoc.setEdit(track.Name, 0)
    pump(200)
    panel = task_track.TaskTrack.current
    if check("edit panel open again", panel is not None and panel.track == track):
        panel.form.t1.setValue(panel.form.t0.value())
        closer = ModalCloser()
        ok = panel.accept()
        pump(200)
        check("edit with t1 = t0 fails", ok is False)
        check("the edit error is shown", closer.text and "empty" in closer.text, closer.text)
        check("the edit panel stays open", FreeCADGui.Control.activeDialog() and task_track.TaskTrack.current is panel)
        check("the Track is unchanged", track.T1 == 0.4 and track.isValid() and len(track.Frames) == 6,
              (track.T1, track.State, len(track.Frames)))
        # A failure in the Track's recompute: the plane slides within itself (a field tangent
        # to the face). FreeCAD reports the failed recompute (with its traceback) in the report
        # view: that part of the report is not counted as a traceback of the GUI.
        panel.form.t1.setValue(0.4)
        panel.form.fieldB.setCurrentIndex(panel.form.fieldB.findData("Translation"))
        for spin, value in zip((panel.form.vectorBx, panel.form.vectorBy, panel.form.vectorBz), (1.0, 0.0, 0.0)):
            spin.setValue(value)
        closer = ModalCloser()
        start = len(report_view())
        ok = panel.accept()
        pump(200)
        expected_failures.append((start, len(report_view())))
        check("edit with a field tangent to its face fails", ok is False)
        check("the tracking error is shown", closer.text and "DegenerateGeometryError" in closer.text
              and "tangent" in closer.text, closer.text)
        check("the Track is restored", track.T1 == 0.4 and track.FieldB == "Static"
              and track.isValid() and len(track.Frames) == 6 and len(track.Curves) == 6,
              (track.FieldB, track.State, len(track.Frames)))
        check("the edit panel is still open", FreeCADGui.Control.activeDialog() and task_track.TaskTrack.current is panel)
        panel.reject()
        pump(100)
        check("reject leaves edit mode", guidoc.getInEdit() is None and not FreeCADGui.Control.activeDialog())
    vp.doubleClicked(track.ViewObject)
    pump(200)
    panel = task_track.TaskTrack.current
    if check("double click opens the edit panel", panel is not None and panel.track == track):
        panel.reject()
        pump(100)
        check("reject closes it", not FreeCADGui.Control.activeDialog() and guidoc.getInEdit() is None)

    # --- a morph: the plane morphs into a plane 4 higher (the same motion relative to the torus)
    import Part

    top = doc.addObject("Part::Feature", "Top")
    top.Shape = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 4))
    top.ViewObject.Visibility = False
    doc.recompute()
    select_faces(doc, torus, plane)
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if check("task panel open for the morph", panel is not None):
        form = panel.form
        form.fieldB.setCurrentIndex(form.fieldB.findData("Morph"))
        check("morph page shown", form.stackB.currentWidget() is form.pageMorphB)
        targets = [form.targetB.itemText(i) for i in range(form.targetB.count())]
        check("morph targets: the document's other faces, not Tracer's outputs",
              "Top: Face1" in targets and "Torus: Face1" in targets and "Plane: Face1" not in targets
              and not any("curves" in t or "Frame" in t for t in targets), targets)
        form.targetB.setCurrentIndex(form.targetB.findData(f"{top.Name}.Face1"))
        form.frames.setValue(4)
        form.t0.setValue(0.1)
        form.t1.setValue(0.4)
        ok = panel.accept()
        pump(200)
        check("morph accepted", ok is True)
        morphs = [o for o in doc.Objects if is_track(o) and o != track]
        if check("a second Track", len(morphs) == 1, [o.Name for o in doc.Objects]):
            morph = morphs[0]
            check("morph Track fields", (morph.FieldA, morph.FieldB) == ("Static", "Morph"),
                  (morph.FieldA, morph.FieldB))
            check("morph Track links its target", morph.TargetB and morph.TargetB[0] == top, morph.TargetB)
            check("morph Track has 4 frames, one loop each",
                  len(morph.Frames) == 4 and all(len(c.Shape.Edges) == 1 for c in morph.Curves),
                  [len(c.Shape.Edges) for c in morph.Curves])
            pump(100)
            check("time slider lists both Tracks", dock.combo.count() == 2, dock.combo.count())
            # Deleting the Track (Std_Delete, as the Delete key) deletes what it generated.
            generated = [c.Name for c in morph.ViewObject.Proxy.claimChildren()]
            morph_name = morph.Name
            FreeCADGui.Selection.clearSelection()
            FreeCADGui.Selection.addSelection(morph)
            closer = ModalCloser()  # in case FreeCAD asks about dependencies
            FreeCADGui.runCommand("Std_Delete")
            pump(300)
            check("Std_Delete asks nothing", closer.text is None, closer.text)
            check("deleting the Track deletes its frames, curves and event sheet",
                  doc.getObject(morph_name) is None and all(doc.getObject(n) is None for n in generated),
                  [n for n in generated if doc.getObject(n) is not None])
            FreeCADGui.runCommand("Std_Undo")
            pump(300)
            check("undo brings the Track and its children back",
                  doc.getObject(morph_name) is not None and all(doc.getObject(n) is not None for n in generated),
                  [n for n in [morph_name] + generated if doc.getObject(n) is None])
            check("time slider lists the restored Track", dock.combo.count() == 2, dock.combo.count())
            for name in [morph_name] + generated:  # keep the screenshot simple
                if doc.getObject(name) is not None:
                    doc.removeObject(name)
            pump(100)
            check("time slider follows the deletion", dock.combo.count() == 1 and dock.track() == track,
                  dock.combo.count())
            dock.refresh(track)

    # --- screenshots -----------------------------------------------------------------------
    torus.ViewObject.Transparency = 60
    for frame in track.Frames:
        frame.ViewObject.Visibility = False
    dock.slider.setValue(700)
    screenshot(guidoc, "screenshot.png", 1200, 800)
    select_faces(doc, torus, plane)
    FreeCADGui.runCommand("Tracer_Track")  # the panel beside the slider, for the window shot
    pump(300)
    mw.grab().save(os.path.join(OUT, "window.png"))
    if task_track.TaskTrack.current is not None:
        task_track.TaskTrack.current.reject()
    pump(100)

    # --- save and reopen: the view provider comes back ----------------------------------------
    path = os.path.join(OUT, "TracerGuiTest.FCStd")
    doc.saveAs(path)
    track_name, frame_count = track.Name, len(track.Frames)
    FreeCAD.closeDocument(doc.Name)
    pump(200)
    check("time slider empty without a document", dock.track() is None)
    doc = FreeCAD.openDocument(path)
    pump(300)
    track = doc.getObject(track_name)
    if check("reopened Track", track is not None and len(track.Frames) == frame_count):
        vp = track.ViewObject.Proxy
        check("reopened view provider is ViewProviderTrack", isinstance(vp, ViewProviderTrack), type(vp).__name__)
        check("reopened tree children", vp.claimChildren() ==
              list(track.Frames) + list(track.Curves) + [track.EventSheet], [c.Name for c in vp.claimChildren()])
        check("reopened Track keeps its line width", abs(track.ViewObject.LineWidth - 3) < 1e-9,
              track.ViewObject.LineWidth)
        dock = time_slider.show()
        pump(100)
        check("time slider on the reopened Track", dock.track() == track)
        dock.slider.setValue(250)
        check("time slider moves the reopened Track", abs(track.Time - 0.175) < 1e-12, track.Time)


THREE_PLANES = {"A": (FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1)),
                "B": (FreeCAD.Vector(0.3, 0, 0), FreeCAD.Vector(1, -0.1, 0)),
                "C": (FreeCAD.Vector(0, -1, 0), FreeCAD.Vector(0, 1, -1))}
MOTION_C = FreeCAD.Vector(0, 1, 0.2)  # C at time t: y - z = -1 + 0.8 t


def run_three():
    """Three faces selected (Ctrl-click) through the Track command: the panel's face C row,
    a three-face Track with the triple points marked, a screenshot, save and reopen."""
    import Part
    from Tracer.gui import is_track, task_track

    doc = FreeCAD.newDocument("TracerThreeGui")
    planes = []
    for name, (origin, normal) in THREE_PLANES.items():
        obj = doc.addObject("Part::Feature", f"Plane{name}")
        obj.Shape = Part.Plane(origin, normal).toShape(-2, 2, -2, 2)
        obj.ViewObject.Transparency = 70
        planes.append(obj)
    doc.recompute()
    select_faces(doc, *planes)
    check("Tracer_Track active with three faces", command_active("Tracer_Track"))
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if not check("task panel open for three faces", panel is not None):
        return
    form = panel.form
    check("the face C row shows, checked", not form.groupC.isHidden() and form.groupC.isChecked())
    check("faces A, B, C in selection order", [f.text().split(":")[0] for f in (form.faceA, form.faceB, form.faceC)]
          == ["PlaneA", "PlaneB", "PlaneC"], [f.text() for f in (form.faceA, form.faceB, form.faceC)])
    form.fieldC.setCurrentIndex(form.fieldC.findData("Translation"))
    check("face C's translation page shown", form.stackC.currentWidget() is form.pageTranslationC)
    for spin, value in zip((form.vectorCx, form.vectorCy, form.vectorCz), (MOTION_C.x, MOTION_C.y, MOTION_C.z)):
        spin.setValue(value)
    form.frames.setValue(3)
    form.t0.setValue(0.0)
    form.t1.setValue(1.0)
    pump(100)
    form.grab().save(os.path.join(OUT, "panel_three.png"))
    ok = panel.accept()
    pump(200)
    check("three-face accept succeeds", ok is True)
    found = [o for o in doc.Objects if is_track(o)]
    if not check("one three-face Track", len(found) == 1 and found[0].FaceC, [o.Name for o in doc.Objects]):
        return
    track = found[0]
    check("three-face Track fields", (track.FieldA, track.FieldB, track.FieldC) == ("Static", "Static", "Translation")
          and (track.VectorC - MOTION_C).Length < 1e-12, (track.FieldC, track.VectorC))
    worst = 0.0
    for k, points in enumerate(track.TriplePoints):
        y = -1 + 0.8 * k / 2
        exact = FreeCAD.Vector(0.3 + 0.1 * y, y, 0)
        worst = max([worst] + [(v.Point - exact).Length for v in points.Shape.Vertexes])
        check(f"frame {k}: one triple point, six edges (two per pair) meeting there",
              len(points.Shape.Vertexes) == 1 and sorted(track.Curves[k].TracerPairs) ==
              ["A-B", "A-B", "A-C", "A-C", "B-C", "B-C"], list(track.Curves[k].TracerPairs))
    check("triple points at the exact point", worst < 1e-7, worst)
    children = track.ViewObject.Proxy.claimChildren()
    check("tree children include the triple points", all(p in children for p in track.TriplePoints))
    # Re-open the panel on the Track: the face C row is there.
    guidoc = FreeCADGui.getDocument(doc.Name)
    dialog_closed()
    guidoc.setEdit(track.Name, 0)
    pump(200)
    panel = task_track.TaskTrack.current
    if check("edit panel of the three-face Track", panel is not None and panel.track == track):
        check("edit panel shows face C", panel.form.groupC.isChecked() and "PlaneC" in panel.form.faceC.text()
              and panel.form.fieldC.itemData(panel.form.fieldC.currentIndex()) == "Translation")
        panel.reject()
        pump(100)
    # The screenshot: the three pairs' lines at t = 0.5 (the Track's own shape, red) and the
    # triple point of that frame (its point feature, a large yellow dot); the rest hidden.
    for child in list(track.Frames) + list(track.Curves) + list(track.TriplePoints):
        child.ViewObject.Visibility = False
    track.TriplePoints[1].ViewObject.Visibility = True
    track.Time = 0.5
    check("the Track at t = 0.5: six edges and the triple point",
          len(track.Shape.Edges) == 6 and len(track.Shape.Vertexes) >= 1, len(track.Shape.Edges))
    screenshot(guidoc, "three_faces.png", 1000, 700)
    image = QtGui.QImage(os.path.join(OUT, "three_faces.png"))
    yellow = 0
    for x in range(0, image.width(), 2):
        for y in range(0, image.height(), 2):
            c = QtGui.QColor(image.pixel(x, y))
            # Yellow by hue: the dot lies on the three translucent planes, which tint it, and
            # FreeCAD 1.0's scene is bluer than 0.20's (its yellow there is (211, 192, 96)).
            yellow += c.red() > 180 and c.green() > 150 and c.green() - c.blue() > 60
    check("the triple point shows (yellow pixels in the screenshot)", yellow > 4, yellow)
    # Save and reopen.
    path = os.path.join(OUT, "TracerThreeGui.FCStd")
    doc.saveAs(path)
    name, events = track.Name, list(track.Events)
    FreeCAD.closeDocument(doc.Name)
    pump(100)
    doc = FreeCAD.openDocument(path)
    pump(200)
    track = doc.getObject(name)
    if check("reopened three-face Track", track is not None and track.FaceC and len(track.TriplePoints) == 3):
        check("reopened: the triple points are its children",
              all(p in track.ViewObject.Proxy.claimChildren() for p in track.TriplePoints))
        track.touch()
        doc.recompute()
        check("reopened Track recomputes the same", track.isValid() and list(track.Events) == events
              and len(track.TriplePoints) == 3 and len(track.Curves[1].Shape.Edges) == 6)
    FreeCAD.closeDocument(doc.Name)


def run_objects():
    """Two whole objects selected in the tree (a box and a sphere): the Track command tracks
    their intersection as wires across the box's faces, with the first contact and the contact
    intervals in the event sheet; one undo step; it recomputes when the box changes."""
    from Tracer import compat
    from Tracer.gui import is_track, task_track

    doc = FreeCAD.newDocument("TracerObjectsGui")
    box = doc.addObject("Part::Box", "Box")
    box.Length = box.Width = box.Height = 2
    box.ViewObject.Transparency = 60
    sphere = doc.addObject("Part::Sphere", "Sphere")
    sphere.Radius = 0.5
    sphere.Placement.Base = FreeCAD.Vector(3, 0.2, 1)
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(doc.Name, sphere.Name)
    FreeCADGui.Selection.addSelection(doc.Name, box.Name)
    pump(100)
    check("Tracer_Track active with two whole objects", command_active("Tracer_Track"))
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if not check("task panel open for two objects", panel is not None):
        return
    form = panel.form
    check("the box shows as a whole object", "whole object, 6 faces" in form.faceB.text(), form.faceB.text())
    form.fieldA.setCurrentIndex(form.fieldA.findData("Translation"))
    for spin, value in zip((form.vectorAx, form.vectorAy, form.vectorAz), (-2.0, 0.0, 0.0)):
        spin.setValue(value)
    form.fieldB.setCurrentIndex(form.fieldB.findData("Static"))
    form.frames.setValue(11)
    form.t0.setValue(0.0)
    form.t1.setValue(1.0)
    pump(100)
    ok = panel.accept()
    pump(200)
    check("objects accept succeeds", ok is True)
    found = [o for o in doc.Objects if is_track(o)]
    if not check("one Track of objects", len(found) == 1, [o.Name for o in doc.Objects]):
        return
    track = found[0]
    # The sphere has one face: it links that face, as before; the box, whole.
    check("it links the box as a whole object", track.FaceA[0] == sphere and track.FaceB[0] == box
          and not [x for x in track.FaceB[1] if x], (track.FaceA, track.FaceB))
    # The sphere's centre x = 3 - 2 t: it first touches the face x = 2 at t = 0.25.
    check("first contact at the exact time", track.FirstContact and abs(float(track.FirstContact) - 0.25) < 1e-9,
          track.FirstContact)
    check("one contact interval from 0.25", len(track.ContactIntervals) == 1
          and abs(float(track.ContactIntervals[0].split(";")[0]) - 0.25) < 1e-9, list(track.ContactIntervals))
    wires = track.Curves[4].Shape.Wires  # t = 0.4: the circle crosses the edge y = 0
    check("t = 0.4: one closed wire across two faces", len(wires) == 1 and wires[0].isClosed()
          and len(track.Curves[4].TracerWireFaces[0].split()) == 2, list(track.Curves[4].TracerWireFaces))
    sheet = track.EventSheet
    cells = [compat.cell_text(sheet, f"A{r}") for r in range(1, 40)]
    check("the event sheet has the contact intervals", "Contact intervals" in cells, cells)
    check("its Faces column", compat.cell_text(sheet, "L1") == "Faces", sheet.getContents("L1"))
    screenshot(FreeCADGui.getDocument(doc.Name), "objects.png", 1000, 700)
    # One undo step: undo removes the Track and all it made.
    name = track.Name
    doc.undo()
    pump(100)
    check("undo removes the Track of objects", not [o for o in doc.Objects if o.Name.startswith(name)],
          [o.Name for o in doc.Objects])
    doc.redo()
    pump(100)
    track = next((o for o in doc.Objects if is_track(o)), None)
    if check("redo brings it back", track is not None):
        # It follows the box: a longer box is met earlier, at (3 - 0.5 - 2.2) / 2 = 0.15.
        box.Length = 2.2
        doc.recompute()
        pump(100)
        check("the Track recomputes when the box changes", track.isValid() and track.FirstContact
              and abs(float(track.FirstContact) - 0.15) < 1e-9, track.FirstContact)
    FreeCAD.closeDocument(doc.Name)


def run_rotation():
    """A Rotation Track through the task panel: a plate turning once about z against a sphere
    (the events at the analytic angles, as in test_rigid_motion.py), the Time slider's shape on
    the turned plate, the edit panel showing the rotation."""
    import math
    from Tracer.gui import is_track, task_track

    doc = FreeCAD.newDocument("TracerRotationGui")
    plate = doc.addObject("Part::Plane", "Plate")
    plate.Length, plate.Width = 2, 2
    plate.Placement = FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(0, 1, 0), -90))
    sphere = doc.addObject("Part::Sphere", "Sphere")
    sphere.Radius = 0.5
    sphere.Placement.Base = FreeCAD.Vector(1.2, 0, 0.3)
    doc.recompute()
    select_faces(doc, plate, sphere)
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if not check("rotation: task panel open", panel is not None):
        return
    form = panel.form
    check("the field list offers Rotation, Screw and Placements",
          all(form.fieldA.findData(k) >= 0 for k in ("Rotation", "Screw", "Placements")))
    form.fieldA.setCurrentIndex(form.fieldA.findData("Rotation"))
    fa = panel.faces[0]
    check("rotation page shown", form.stackA.currentWidget() is fa.motionPage and fa.angle.isVisible()
          and not fa.advance.isVisible())
    for b, v in zip(fa.axis, (0, 0, 1)):
        b.setValue(v)
    fa.angle.setValue(360)
    form.fieldB.setCurrentIndex(form.fieldB.findData("Static"))
    form.frames.setValue(13)
    form.t0.setValue(0.0)
    form.t1.setValue(1.0)
    form.tolerance.setText("1e-8")
    pump(100)
    form.grab().save(os.path.join(OUT, "panel_rotation.png"))
    ok = panel.accept()
    pump(200)
    check("rotation accept succeeds", ok is True)
    found = [o for o in doc.Objects if is_track(o)]
    if not check("one Rotation Track", len(found) == 1 and found[0].FieldA == "Rotation"):
        return
    track = found[0]
    exact = [("create", (math.pi + math.acos(5 / 12)) / (2 * math.pi)),
             ("loop_opens", (math.pi + math.acos(1 / 3)) / (2 * math.pi)),
             ("segment_closes", (2 * math.pi - math.acos(1 / 3)) / (2 * math.pi)),
             ("annihilate", (2 * math.pi - math.acos(5 / 12)) / (2 * math.pi))]
    import Tracer

    events = Tracer.events_of(track)
    check("rotation events at the analytic angles", [e["kind"] for e in events] == [k for k, _ in exact]
          and all(abs(e["time"] - t) < 1e-9 for e, (_, t) in zip(events, exact)), events)
    track.Time = 0.7
    doc.recompute()
    n = FreeCAD.Vector(math.cos(2 * math.pi * 0.7), math.sin(2 * math.pi * 0.7), 0)
    check("the Track at t = 0.7 lies on the turned plate", track.Shape.Vertexes
          and max(abs(v.Point.dot(n)) for v in track.Shape.Vertexes) < 1e-6)
    guidoc = FreeCADGui.getDocument(doc.Name)
    dialog_closed()
    guidoc.setEdit(track.Name, 0)
    pump(200)
    panel = task_track.TaskTrack.current
    if check("edit panel of the Rotation Track", panel is not None and panel.track == track):
        check("edit panel shows the rotation", panel.form.fieldA.itemData(panel.form.fieldA.currentIndex())
              == "Rotation" and abs(panel.faces[0].angle.value() - 360) < 1e-9)
        panel.reject()
        pump(100)
    FreeCAD.closeDocument(doc.Name)


def run_curves():
    """The curve commands on a prepared selection: each makes its feature, with a sketch where
    the curve is planar; a screenshot of the curves on the model."""
    import Part

    for name in ("Tracer_Section", "Tracer_Gradient", "Tracer_ClosestPoint", "Tracer_Intersection",
                 "Tracer_Parallel", "Tracer_IsoDistance", "Tracer_Helix", "Tracer_Silhouette"):
        check(f"{name} registered", name in FreeCADGui.listCommands())
    doc = FreeCAD.newDocument("TracerCurvesGui")
    sphere = doc.addObject("Part::Sphere", "Sphere")
    sphere.Radius = 2.0
    plane = doc.addObject("Part::Plane", "Plane")
    plane.Length = plane.Width = 6
    plane.Placement.Base = FreeCAD.Vector(-3, -3, 1)
    doc.recompute()
    guidoc = FreeCADGui.getDocument(doc.Name)
    guidoc.ActiveView.viewIsometric()
    guidoc.ActiveView.fitAll()
    pump(200)

    def curve_features():
        return [o for o in doc.Objects if "Kind" in o.PropertiesList]

    FreeCADGui.Selection.clearSelection()
    check("Tracer_Section inactive without a selection", not command_active("Tracer_Section"))
    FreeCADGui.Selection.addSelection(doc.Name, sphere.Name, "Face1", 0.0, 0.0, 1.0)
    check("Tracer_Section active with one face", command_active("Tracer_Section"))
    check("Tracer_Intersection inactive with one face", not command_active("Tracer_Intersection"))
    FreeCADGui.runCommand("Tracer_Silhouette")
    pump(100)
    made = curve_features()
    if check("silhouette feature made", len(made) == 1 and made[0].Kind == "Silhouette", [o.Name for o in made]):
        check("silhouette: one closed curve on the sphere", made[0].Components == 1 and made[0].Stops == ["closed"],
              (made[0].Components, made[0].Stops))
        check("silhouette has a sketch", made[0].Sketch is not None)
    select_faces(doc, sphere, plane)
    check("Tracer_Intersection active with two faces", command_active("Tracer_Intersection"))
    FreeCADGui.runCommand("Tracer_Intersection")
    pump(100)
    made = [o for o in curve_features() if o.Kind == "Intersection"]
    if check("intersection feature made", len(made) == 1):
        check("intersection: the circle of radius sqrt(3)",
              made[0].Components == 1 and abs(made[0].Lengths[0] - 2 * math.pi * math.sqrt(3)) < 1e-6,
              list(made[0].Lengths))
    count = len(doc.Objects)
    doc.undo()
    check("undo removes the last curve feature", len(doc.Objects) < count)
    doc.redo()
    sphere.ViewObject.Transparency = 60
    pump(200)
    guidoc.ActiveView.saveImage(os.path.join(OUT, "curves.png"), 1000, 700, "Current")
    check("curves screenshot saved", os.path.isfile(os.path.join(OUT, "curves.png")))
    FreeCAD.closeDocument(doc.Name)


def main():
    os.makedirs(OUT, exist_ok=True)
    try:
        run()
        run_three()
        run_objects()
        run_rotation()
        run_curves()
    except Exception:
        traceback.print_exc()
        check("test ran without an exception", False, traceback.format_exc())
    text = report_view()
    checked = text
    for start, end in reversed(expected_failures):
        checked = checked[:start] + checked[end:]
    check("no traceback in the report view", "Traceback" not in checked, checked[-3000:])
    with open(os.path.join(OUT, "report_view.txt"), "w") as f:
        f.write(text)
    print(f"{len(passed)} passed, {len(failed)} failed")
    if failed:
        print("failed: " + ", ".join(failed))
    sys.stdout.flush()
    try:
        if FreeCADGui.Control.activeDialog():
            FreeCADGui.Control.closeDialog()
        for name in list(FreeCAD.listDocuments()):
            FreeCAD.closeDocument(name)
        FreeCADGui.getMainWindow().close()
    except Exception:
        traceback.print_exc()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(1 if failed else 0)


def watchdog():
    print(f"TIMEOUT: the GUI test did not finish in {WATCHDOG_S} s")
    print(f"{len(passed)} passed, {len(failed) + 1} failed")
    sys.stdout.flush()
    os._exit(2)


WATCHDOG_S = 240
QtCore.QTimer.singleShot(WATCHDOG_S * 1000, watchdog)
QtCore.QTimer.singleShot(500, main)
