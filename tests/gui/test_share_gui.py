# GUI test of sharing a Track (issue 17), run by the FreeCAD GUI under Xvfb (CMakeLists.txt):
#     TRACER_TEST_OUT=<dir> xvfb-run -a freecad tests/gui/test_share_gui.py
# Edit -> Preferences -> Tracer filled in through its widgets and its values reaching a new
# Track (task panel, Track, view provider, frame sketches, timeline folder); the demo Track's
# animation exported to a GIF (one image per frame; images at different times differ where the
# curves and the torus moved; cancel); the export actions of the Track's context menu. Prints
# one line per check and 'N passed, N failed', exits non-zero on any failure.
import os
import sys
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

OUT = os.environ.get("TRACER_TEST_OUT") or os.path.join(tempfile.gettempdir(), "tracer_gui_test")
passed, failed = [], []


def check(name, condition, detail=""):
    (passed if condition else failed).append(name)
    print(f"{'PASS' if condition else 'FAIL'}: {name}{'' if condition or not detail else ' -- ' + str(detail)}")
    sys.stdout.flush()
    return condition


def pump(ms=50):
    loop = QtCore.QEventLoop()
    QtCore.QTimer.singleShot(ms, loop.quit)
    loop.exec_()


class DialogDriver:
    """Waits for the preferences dialog (modal), runs `act(dialog)` on it, then presses OK."""

    def __init__(self, act):
        self.act, self.error, self.done, self.tries = act, None, False, 0
        QtCore.QTimer.singleShot(200, self.poll)

    def poll(self):
        w = QtGui.QApplication.activeModalWidget()
        if w is not None and w.findChild(QtGui.QWidget, "TracerPreferences") is not None:
            try:
                self.act(w)
            except Exception:
                self.error = traceback.format_exc()
            box = w.findChild(QtGui.QDialogButtonBox)
            box.button(QtGui.QDialogButtonBox.Ok).click()
            self.done = True
        elif self.tries < 100:
            self.tries += 1
            QtCore.QTimer.singleShot(100, self.poll)
        elif w is not None:
            w.reject()


def reset_preferences():
    """Tracer's preferences back to their defaults, in memory and in the shared test HOME's
    user.cfg (the preferences dialog writes the file on OK; other tests read it)."""
    try:
        from Tracer.features import preferences

        preferences.reset()
        FreeCAD.saveParameter()
    except Exception:
        traceback.print_exc()


def red_pixels(image):
    """Pixels of the Track's red curves (0.80, 0.11, 0.16) in an RGB image."""
    return {(x, y) for (x, y), (r, g, b) in zip(((x, y) for y in range(image.height) for x in range(image.width)),
                                               image.getdata()) if r > 150 and g < 90 and b < 90}


def run_preferences():
    from Tracer import demo
    from Tracer.features import preferences
    from Tracer.gui import is_track, preferences_page, task_track

    preferences.reset()
    timelines = os.path.join(OUT, "timelines")
    green = preferences.packed((0.0, 0.8, 0.0))

    def fill(dialog):
        page = preferences_page.PreferencesPage.current
        form = dialog.findChild(QtGui.QWidget, "TracerPreferences")
        check("the Tracer page is in the dialog", page is not None and form is page.form)
        check("the page shows the defaults", form.frames.value() == 21 and form.tolerance.text() == "1e-07"
              and form.evolution.itemData(form.evolution.currentIndex()) == "zeta"
              and abs(form.lineWidth.value() - 3.0) < 1e-9, (form.frames.value(), form.tolerance.text()))
        check("k is disabled while every frame gets a sketch", not form.sketchEvery.isEnabled())
        form.tolerance.setText("2e-7")
        form.frames.setValue(9)
        form.evolution.setCurrentIndex(form.evolution.findData("eta"))
        page.curve_color.set(green)
        form.lineWidth.setValue(5.0)
        form.sketchMode.setCurrentIndex(form.sketchMode.findData("every"))
        check("k is enabled for every k-th frame", form.sketchEvery.isEnabled())
        form.sketchEvery.setValue(4)
        form.timelinePlace.setCurrentIndex(form.timelinePlace.findData("folder"))
        form.timelineFolder.setText(timelines)
        pump(100)
        form.grab().save(os.path.join(OUT, "preferences_page.png"))

    driver = DialogDriver(fill)
    FreeCADGui.runCommand("Std_DlgPreferences")  # modal: the driver fills it and presses OK
    pump(200)
    check("the preferences dialog was driven", driver.done and driver.error is None, driver.error)
    p = preferences.get()
    check("the page stored its values", (p["Tolerance"], p["Frames"], p["Evolution"], p["CurveColor"], p["LineWidth"],
                                         p["SketchMode"], p["SketchEvery"], p["TimelinePlace"], p["TimelineFolder"])
          == (2e-7, 9, "eta", green, 5.0, "every", 4, "folder", timelines), p)

    doc = FreeCAD.newDocument("TracerPrefsGui")
    torus, plane = demo.make_scenario(doc)
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    for obj in (torus, plane):
        FreeCADGui.Selection.addSelection(doc.Name, obj.Name, "Face1")
    FreeCADGui.runCommand("Tracer_Track")
    pump(200)
    panel = task_track.TaskTrack.current
    if check("task panel open", panel is not None):
        form = panel.form
        check("the panel starts from the preferences",
              form.frames.value() == 9 and float(form.tolerance.text()) == 2e-7
              and form.evolution.itemData(form.evolution.currentIndex()) == "eta",
              (form.frames.value(), form.tolerance.text(), form.evolution.currentIndex()))
        form.fieldA.setCurrentIndex(form.fieldA.findData("Translation"))
        for spin, v in zip((form.vectorAx, form.vectorAy, form.vectorAz), demo.MOTION):
            spin.setValue(v)
        ok = panel.accept()
        pump(200)
        check("the Track is made", ok is True)
    found = [o for o in doc.Objects if is_track(o)]
    if check("one Track", len(found) == 1):
        track = found[0]
        check("the Track has the preferences' frames, tolerance, field",
              (track.FrameCount, track.Tolerance, track.Evolution) == (9, 2e-7, "eta"),
              (track.FrameCount, track.Tolerance, track.Evolution))
        check("sketches for frames 0, 4, 8", track.SketchEvery == 4 and
              [round(s.TracerTime, 9) for s in track.Frames] == [0.0, 0.5, 1.0], [s.TracerTime for s in track.Frames])
        vo = track.ViewObject
        check("the Track's curves are green and 5 wide", tuple(round(c, 3) for c in vo.LineColor[:3]) == (0.0, 0.8, 0.0)
              and abs(vo.LineWidth - 5.0) < 1e-9, (vo.LineColor, vo.LineWidth))
        curve = track.Curves[0].ViewObject
        check("the frame curves in the frame colour and 5 wide",
              tuple(round(c, 3) for c in curve.LineColor[:3]) == tuple(round(c, 3) for c in preferences.rgb(
                  preferences.DEFAULTS["FrameCurveColor"][1])) and abs(curve.LineWidth - 5.0) < 1e-9,
              (curve.LineColor, curve.LineWidth))
        check("the timeline image is in the chosen folder", os.path.dirname(track.Timeline) == timelines
              and os.path.isfile(track.Timeline), track.Timeline)
    reset_preferences()
    FreeCAD.closeDocument(doc.Name)


def run_animation():
    from PIL import Image, ImageChops

    import Tracer
    from Tracer import compat, demo
    from Tracer.gui import animation, share_menu

    doc = FreeCAD.newDocument("TracerAnimationGui")
    torus, plane = demo.make_scenario(doc)
    doc.recompute()
    track = Tracer.makeTrack(doc, faces=[(torus, "Face1"), (plane, "Face1")],
                             fields=[Tracer.Translation(FreeCAD.Vector(*demo.MOTION)), Tracer.Static()],
                             t0=0.0, t1=1.0, frames=11, tolerance=1e-7)
    visible = [c.ViewObject.Visibility for c in list(track.Frames) + list(track.Curves)]
    torus.ViewObject.Transparency = 50
    guidoc = FreeCADGui.getDocument(doc.Name)
    view = guidoc.ActiveView
    view.viewIsometric()
    view.fitAll()
    FreeCADGui.Selection.clearSelection()
    pump(200)

    menu = QtGui.QMenu()
    track.ViewObject.Proxy.setupContextMenu(track.ViewObject, menu)
    texts = [a.text() for a in menu.actions() if a.text()]
    check("context menu: the three exports", texts[-3:] == ["Export curves to STEP...", "Export events to CSV...",
                                                            "Export animation..."], texts)
    for name in ("Tracer_ExportStep", "Tracer_ExportCsv", "Tracer_ExportAnimation"):
        check(f"{name} registered", name in FreeCADGui.listCommands())
    FreeCADGui.Selection.addSelection(track)
    check("Tracer_ExportAnimation active with a Track", FreeCADGui.Command.get("Tracer_ExportAnimation").isActive())
    FreeCADGui.Selection.clearSelection()

    step, csv_path = os.path.join(OUT, "share_curves.step"), os.path.join(OUT, "share_events.csv")
    files = share_menu.export_step_dialog(track, step)
    check("STEP export from the GUI", files == [step] and os.path.getsize(step) > 1000, files)
    check("CSV export from the GUI", share_menu.export_csv_dialog(track, csv_path) == 4)

    time_before = track.Time
    path = os.path.join(OUT, "animation.gif")
    seen = []
    result = share_menu.export_animation_dialog(track, path, width=400, height=300,
                                                progress=lambda done, total: seen.append(done) or True)
    check("animation exported", result is not None and os.path.isfile(path), result)
    check("progress after every frame", seen == list(range(1, 12)), seen)
    check("the Track's Time is restored", track.Time == time_before and "Touched" not in track.State,
          (track.Time, track.State))
    check("the frame sketches and curves are shown again (hidden while rendering)",
          [c.ViewObject.Visibility for c in list(track.Frames) + list(track.Curves)] == visible
          and all(compat.coin_child(c.ViewObject, "Switch").whichChild.getValue() != -1 for c in track.Curves))
    check("the torus is back in place", abs(compat.coin_child(torus.ViewObject, "Transform", first_only=True).translation.getValue()[2]) < 1e-12)
    if not result:
        return
    gif = Image.open(path)
    check("one GIF image per frame", gif.n_frames == 11, gif.n_frames)
    images = []
    for k in range(gif.n_frames):
        gif.seek(k)
        images.append(gif.convert("RGB"))
    for k in (0, 3, 5, 10):
        images[k].save(os.path.join(OUT, f"animation_frame{k:02d}.png"))
    counts = result["curves"]
    check("curve counts per frame: the exact loop counts", counts == [demo.exact_loop_count(t) for t in result["times"]],
          counts)
    caption = int(300 * 0.12)  # the caption box's height (about 2.2 font sizes of 300 / 24)
    below = [img.crop((0, caption, img.width, img.height)) for img in images]
    reds = [red_pixels(img) for img in below]
    check("no red curve before the first event (t = 0) and after the last (t = 1)",
          not reds[0] and not reds[10], (len(reds[0]), len(reds[10])))
    check("red curves on every frame that has curves", all(len(reds[k]) > 30 for k in range(1, 10)),
          [len(r) for r in reds])
    check("the curves moved between t = 0.3 and t = 0.5", len(reds[3] ^ reds[5]) > 30, len(reds[3] ^ reds[5]))
    diff = ImageChops.difference(below[3], below[5]).convert("L").point(lambda v: 255 if v > 40 else 0)
    check("images at t = 0.3 and t = 0.5 differ (torus and curves)", diff.getbbox() is not None
          and sum(1 for v in diff.getdata() if v) > 500, diff.getbbox())
    top = [img.crop((0, 0, img.width, caption)) for img in images]
    check("the captions differ (the time is written)", ImageChops.difference(top[3], top[5]).getbbox() is not None)

    # Cancel after three frames: CancelledError, no file, the Track as it was.
    cancelled = os.path.join(OUT, "cancelled.gif")
    if os.path.exists(cancelled):
        os.remove(cancelled)
    try:
        Tracer.export_animation(track, cancelled, width=200, height=150, progress=lambda done, total: done < 3)
        check("a cancelled export raises", False)
    except Tracer.CancelledError:
        check("a cancelled export raises CancelledError", True)
    check("a cancelled export leaves no file", not os.path.exists(cancelled))
    check("the Time is restored after a cancel", track.Time == time_before)
    if animation.ffmpeg():
        mp4 = os.path.join(OUT, "animation.mp4")
        Tracer.export_animation(track, mp4, width=320, height=240)
        check("MP4 written", os.path.getsize(mp4) > 1000)
        import shutil
        import subprocess

        if shutil.which("ffprobe"):
            probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                    "stream=nb_read_frames,codec_name", "-of", "csv=p=0", mp4],
                                   capture_output=True, text=True).stdout.strip()
            check("MP4: H.264, one video frame per Track frame", probe == "h264,11", probe)
    else:
        try:
            Tracer.export_animation(track, os.path.join(OUT, "x.mp4"))
            check("MP4 without ffmpeg refused", False)
        except Tracer.UnsupportedError as e:
            check("MP4 without ffmpeg refused, naming ffmpeg", "ffmpeg" in str(e), str(e))
    FreeCAD.closeDocument(doc.Name)


def run_rotation_animation():
    """A plate turning once about z against a sphere: the animation turns the plate's display
    by the motion at each frame time (checked against the analytic rotation), and the images
    at two times differ."""
    from PIL import Image, ImageChops

    import Tracer
    from Tracer import compat
    from Tracer.gui import animation

    doc = FreeCAD.newDocument("TracerRotationAnimation")
    plate = doc.addObject("Part::Plane", "Plate")
    plate.Length, plate.Width = 2, 2
    rest = FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(0, 1, 0), -90))
    plate.Placement = rest
    sphere = doc.addObject("Part::Sphere", "Sphere")
    sphere.Radius = 0.5
    sphere.Placement.Base = FreeCAD.Vector(1.2, 0, 0.3)
    doc.recompute()
    track = Tracer.makeTrack(doc, faces=[(plate, "Face1"), (sphere, "Face1")],
                             fields=[Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 360), Tracer.Static()],
                             t0=0.0, t1=1.0, frames=5, tolerance=1e-7)
    motions = animation._Motions(track)
    check("rotation: the plate's display is moved, the sphere's not", len(motions.moves) == 1)
    node = compat.coin_child(plate.ViewObject, "Transform", first_only=True)
    worst = 0.0
    for t in (0.25, 0.6):
        motions.at(t)
        shown = FreeCAD.Placement(FreeCAD.Vector(*node.translation.getValue().getValue()),
                                  FreeCAD.Rotation(*node.rotation.getValue().getValue()))
        want = FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), 360 * t)).multiply(rest)
        for corner in (FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(2, 0, 0), FreeCAD.Vector(0, 2, 0)):
            worst = max(worst, (shown.multVec(corner) - want.multVec(corner)).Length)
    motions.restore()
    check("rotation: the display turned by 360 t about z", worst < 1e-6, worst)
    back = FreeCAD.Rotation(*node.rotation.getValue().getValue())
    check("rotation: the display is back at rest",
          max((back.multVec(v) - rest.Rotation.multVec(v)).Length for v in (FreeCAD.Vector(1, 0, 0),
                                                                           FreeCAD.Vector(0, 1, 0))) < 1e-6,
          (back.Q, rest.Rotation.Q))
    guidoc = FreeCADGui.getDocument(doc.Name)
    guidoc.ActiveView.viewIsometric()
    guidoc.ActiveView.fitAll()
    pump(100)
    path = os.path.join(OUT, "rotation.gif")
    result = Tracer.export_animation(track, path, width=300, height=225)
    gif = Image.open(path)
    check("rotation: one GIF image per frame", gif.n_frames == 5, gif.n_frames)
    images = []
    for k in range(gif.n_frames):
        gif.seek(k)
        images.append(gif.convert("RGB").crop((0, 30, 300, 225)))
    images[1].save(os.path.join(OUT, "rotation_frame1.png"))
    diff = ImageChops.difference(images[1], images[2]).convert("L").point(lambda v: 255 if v > 40 else 0)
    check("rotation: images at t = 0.25 and t = 0.5 differ (the plate turned)",
          sum(1 for v in diff.getdata() if v) > 300, result["curves"])
    FreeCAD.closeDocument(doc.Name)


def main():
    os.makedirs(OUT, exist_ok=True)
    try:
        FreeCADGui.getMainWindow().resize(1400, 900)
        FreeCADGui.activateWorkbench("TracerWorkbench")
        pump()
        run_preferences()
        run_animation()
        run_rotation_animation()
    except Exception:
        traceback.print_exc()
        check("test ran without an exception", False, traceback.format_exc())
    finally:
        reset_preferences()
    print(f"{len(passed)} passed, {len(failed)} failed")
    if failed:
        print("failed: " + ", ".join(failed))
    sys.stdout.flush()
    try:
        for name in list(FreeCAD.listDocuments()):
            FreeCAD.closeDocument(name)
        FreeCADGui.getMainWindow().close()
    except Exception:
        traceback.print_exc()
    sys.stdout.flush()
    os._exit(1 if failed else 0)


def watchdog():
    print(f"TIMEOUT: the GUI test did not finish in {WATCHDOG_S} s")
    print(f"{len(passed)} passed, {len(failed) + 1} failed")
    sys.stdout.flush()
    os._exit(2)


WATCHDOG_S = 200
QtCore.QTimer.singleShot(WATCHDOG_S * 1000, watchdog)
QtCore.QTimer.singleShot(500, main)
