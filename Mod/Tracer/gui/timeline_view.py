"""A dock widget that shows a Track's timeline plot (loop count over time, events marked).

The plot is the PNG the Track writes beside its document at each recompute (`track.Timeline`);
the dock reloads it whenever that property changes, and scales it to the dock's width.

    from Tracer.gui import timeline_view
    dock = timeline_view.show(track)   # created once, then reused
"""

import os

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from . import alive as _alive, is_track

_dock = None


def instance():
    """The timeline dock, or None if it was never opened (or was closed)."""
    return _dock if _alive(_dock) else None


def show(track):
    """Shows the timeline dock on `track` (created on first use, beside the time slider).
    Returns the dock."""
    global _dock
    if not _alive(_dock):
        mw = FreeCADGui.getMainWindow()
        _dock = TimelineDock(mw)
        mw.addDockWidget(QtCore.Qt.BottomDockWidgetArea, _dock)
    _dock.set_track(track)
    _dock.show()
    _dock.raise_()
    return _dock


class _TrackObserver:
    """Reloads the plot when the shown Track's Timeline changes, and forgets a deleted Track."""

    def __init__(self, dock):
        self.dock = dock

    def slotChangedObject(self, obj, prop):
        dock = self.dock
        if prop == "Timeline" and _alive(dock) and dock.track is obj:
            QtCore.QTimer.singleShot(0, lambda: _alive(dock) and dock.reload())

    def slotDeletedObject(self, obj):
        if _alive(self.dock) and self.dock.track is obj:
            self.dock.set_track(None)


class TimelineDock(QtGui.QDockWidget):
    def __init__(self, parent=None):
        super().__init__("Tracer timeline", parent)
        self.setObjectName("TracerTimeline")
        self.track = None
        self.pixmap = None
        self.image = QtGui.QLabel()
        self.image.setObjectName("TracerTimelineImage")
        self.image.setAlignment(QtCore.Qt.AlignCenter)
        self.image.setMinimumSize(200, 90)
        self.image.setSizePolicy(QtGui.QSizePolicy.Ignored, QtGui.QSizePolicy.Ignored)
        self.setWidget(self.image)
        self.observer = None

    def set_track(self, track):
        if self.observer is None:  # (again) after the dock was closed
            self.observer = _TrackObserver(self)
            FreeCAD.addDocumentObserver(self.observer)
        self.track = track if track is not None and is_track(track) else None
        self.reload()

    def reload(self):
        """Loads the Track's PNG; says why there is none (no Track, not recomputed yet, ...)."""
        track, self.pixmap = self.track, None
        path = getattr(track, "Timeline", "") if track is not None else ""
        if track is None:
            self.setWindowTitle("Tracer timeline")
            self.image.setText("No Track")
        elif not path or not os.path.exists(path):
            self.setWindowTitle(f"Tracer timeline: {track.Label}")
            self.image.setText("No timeline plot yet: recompute the Track")
        else:
            self.setWindowTitle(f"Tracer timeline: {track.Label}")
            pixmap = QtGui.QPixmap(path)
            if pixmap.isNull():
                self.image.setText(f"Cannot read {path}")
            else:
                self.pixmap = pixmap
        self._scale()

    def _scale(self):
        if self.pixmap is not None:
            self.image.setPixmap(self.pixmap.scaled(self.image.size(), QtCore.Qt.KeepAspectRatio,
                                                    QtCore.Qt.SmoothTransformation))

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._scale()

    def closeEvent(self, event):
        if self.observer is not None:
            try:
                FreeCAD.removeDocumentObserver(self.observer)
            except Exception:
                pass
            self.observer = None
        super().closeEvent(event)
