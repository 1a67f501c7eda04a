"""The Track's exports in the GUI: a file dialog, then Tracer.export_step, export_events_csv or
export_animation, with a message for the user on failure. Used by the Track's context menu and
by the commands of Tracer.commands.share."""

import os

import FreeCAD
from PySide import QtCore, QtGui

from . import icon

# (action text, icon, function name below)
ACTIONS = [
    ("Export curves to STEP...", "Tracer_Frame", "export_step_dialog"),
    ("Export events to CSV...", "Tracer_Timeline", "export_csv_dialog"),
    ("Export animation...", "Tracer_TimeSlider", "export_animation_dialog"),
]


def _default_path(track, suffix):
    doc = track.Document
    folder = os.path.dirname(doc.FileName) if doc.FileName else os.path.expanduser("~")
    return os.path.join(folder, f"{doc.Name}_{track.Label}{suffix}")


def _ask(track, title, suffix, filters):
    import FreeCADGui

    chosen, _ = QtGui.QFileDialog.getSaveFileName(FreeCADGui.getMainWindow(), title, _default_path(track, suffix),
                                                  filters)
    return chosen


def _run(what, fn):
    """Runs an export with a wait cursor; an error goes to the report view and a message box."""
    QtGui.QApplication.setOverrideCursor(QtCore.Qt.WaitCursor)
    try:
        result = fn()
    except Exception as e:
        QtGui.QApplication.restoreOverrideCursor()
        kind = type(e).__name__
        FreeCAD.Console.PrintError(f"Tracer: {what} failed: {kind}: {e}\n")
        if kind != "CancelledError":
            QtGui.QMessageBox.critical(None, "Tracer", f"{what} failed:\n{kind}: {e}")
        return None
    QtGui.QApplication.restoreOverrideCursor()
    return result


def export_step_dialog(track, path=None):
    """Asks for a .step file (unless `path` is given) and writes every frame's curves to it."""
    import Tracer

    path = path or _ask(track, "Export the curves of every frame", ".step", "STEP (*.step *.stp)")
    if not path:
        return None
    files = _run("STEP export", lambda: Tracer.export_step(track, path))
    if files:
        FreeCAD.Console.PrintMessage(f"Tracer: wrote {path} ({track.FrameCount} frames)\n")
    return files


def export_csv_dialog(track, path=None):
    """Asks for a .csv file (unless `path` is given) and writes the Track's events to it."""
    import Tracer

    path = path or _ask(track, "Export the events", ".csv", "CSV (*.csv)")
    if not path:
        return None
    count = _run("CSV export", lambda: Tracer.export_events_csv(track, path))
    if count is not None:
        FreeCAD.Console.PrintMessage(f"Tracer: wrote {path} ({count} events)\n")
    return count


def export_animation_dialog(track, path=None, **options):
    """Asks for a .gif (or .mp4 where ffmpeg is installed) and renders the Track's animation."""
    from . import animation

    if not path:
        filters = "Animated GIF (*.gif)" + (";;MP4 video (*.mp4)" if animation.ffmpeg() else "")
        path = _ask(track, "Export the animation", ".gif", filters)
    if not path:
        return None
    return _run("Animation export", lambda: animation.export_animation(track, path, **options))


def add_actions(menu, track):
    """Adds the export actions for `track` to a context menu."""
    menu.addSeparator()
    for text, pixmap, name in ACTIONS:
        action = QtGui.QAction(QtGui.QIcon(icon(pixmap)), text, menu)
        action.triggered.connect(lambda checked=False, fn=globals()[name]: fn(track))
        menu.addAction(action)
