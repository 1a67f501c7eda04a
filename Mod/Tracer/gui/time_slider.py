"""A dock widget that scrubs a Track through time.

The slider (0..SLIDER_STEPS) maps linearly onto [T0, T1] of the chosen Track; moving it sets
`track.Time`, which puts the curves at exactly that time into the Track's Shape (no recompute
of the document is needed). "Snap to frames" rounds to the Track's frame times; Play animates.

    from Tracer.gui import time_slider
    dock = time_slider.show(track)     # creates the dock once, then reuses it
    dock.slider.setValue(500)          # track.Time = (T0 + T1) / 2
"""

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from . import alive as _alive, icon, is_timed, selected_tracks, tracks

SLIDER_STEPS = 1000
PLAY_INTERVAL_MS = 40
PLAY_STEP = 5

_dock = None


def instance():
    """The time slider dock, or None if it was never opened."""
    return _dock if _alive(_dock) else None


def show(track=None):
    """Shows the time slider dock (created on first use) on `track`, or on the selected Track,
    or on the first Track of the active document. Returns the dock."""
    global _dock
    if not _alive(_dock):
        mw = FreeCADGui.getMainWindow()
        _dock = TimeSliderDock(mw)
        mw.addDockWidget(QtCore.Qt.BottomDockWidgetArea, _dock)
    _dock.show()
    _dock.raise_()
    if track is None:
        chosen = selected_tracks(is_timed)
        track = chosen[0] if chosen else None
    _dock.refresh(track)
    return _dock


def frame_times(track):
    """The Track's evenly spaced frame times, T0 and T1 included."""
    n = max(int(track.FrameCount), 1)
    if n == 1:
        return [track.T0]
    return [track.T0 + (track.T1 - track.T0) * i / (n - 1) for i in range(n)]


class _DocumentObserver:
    """Refreshes the dock when Tracks appear, vanish or change (deferred to the event loop)."""

    WATCHED = {"Label", "T0", "T1", "FrameCount", "Time", "Shape"}

    def __init__(self, dock):
        self.dock = dock

    def _later(self, track=None):
        dock = self.dock
        if _alive(dock):
            QtCore.QTimer.singleShot(0, lambda: _alive(dock) and dock.refresh(track, keep=True))

    def slotCreatedObject(self, obj):
        self._later()

    def slotDeletedObject(self, obj):
        self._later()

    def slotChangedObject(self, obj, prop):
        if prop in self.WATCHED and _alive(self.dock) and self.dock.is_current(obj):
            if self.dock.setting:  # the dock's own change of Time (and the Shape it brings)
                return
            self._later()

    def slotActivateDocument(self, doc):
        self._later()

    def slotDeletedDocument(self, doc):
        self._later()


class _SelectionObserver:
    """Follows the selection: selecting a Track (or one of its children) shows it."""

    def __init__(self, dock):
        self.dock = dock

    def addSelection(self, doc, obj, sub, pnt):
        dock = self.dock
        if not _alive(dock) or not dock.isVisible():
            return
        d = FreeCAD.getDocument(doc) if doc in FreeCAD.listDocuments() else None
        o = d.getObject(obj) if d else None
        if o is None:
            return
        candidates = [o] if is_timed(o) else [p for p in o.InList if is_timed(p)]
        if candidates and not dock.is_current(candidates[0]):
            track = candidates[0]
            QtCore.QTimer.singleShot(0, lambda: _alive(dock) and dock.refresh(track))


class TimeSliderDock(QtGui.QDockWidget):
    def __init__(self, parent=None):
        super().__init__("Tracer time", parent)
        self.setObjectName("Tracer_TimeSlider")
        self.setWindowIcon(QtGui.QIcon(icon("Tracer_TimeSlider")))
        self.setting = False  # True while this dock sets track.Time
        self._doc_name = self._track_name = None

        body = QtGui.QWidget(self)
        layout = QtGui.QVBoxLayout(body)
        layout.setContentsMargins(6, 4, 6, 4)

        top = QtGui.QHBoxLayout()
        badge = QtGui.QLabel()
        badge.setPixmap(QtGui.QIcon(icon("Tracer_TimeSlider")).pixmap(20, 20))
        top.addWidget(badge)
        top.addWidget(QtGui.QLabel("Track"))
        self.combo = QtGui.QComboBox()
        self.combo.setToolTip("The Track the slider moves through time")
        self.combo.setSizeAdjustPolicy(QtGui.QComboBox.AdjustToContents)
        self.combo.currentIndexChanged.connect(self._track_chosen)
        top.addWidget(self.combo, 1)
        self.snap = QtGui.QCheckBox("Snap to frames")
        self.snap.setIcon(QtGui.QIcon(icon("Tracer_Frame")))
        self.snap.setToolTip("Round the time to the nearest frame time of the Track")
        self.snap.toggled.connect(lambda on: self._value_changed(self.slider.value()))
        top.addWidget(self.snap)
        layout.addLayout(top)

        row = QtGui.QHBoxLayout()
        self.play = QtGui.QToolButton()
        self.play.setCheckable(True)
        self.play.setIcon(self.style().standardIcon(QtGui.QStyle.SP_MediaPlay))
        self.play.setToolTip("Play the Track from its current time (loops)")
        self.play.toggled.connect(self._play_toggled)
        row.addWidget(self.play)
        self.start_label = QtGui.QLabel("t0")
        row.addWidget(self.start_label)
        self.slider = QtGui.QSlider(QtCore.Qt.Horizontal)
        self.slider.setRange(0, SLIDER_STEPS)
        self.slider.setPageStep(SLIDER_STEPS // 20)
        self.slider.setTickPosition(QtGui.QSlider.TicksBelow)
        self.slider.setToolTip("Time: moves the Track's curves between T0 and T1")
        self.slider.valueChanged.connect(self._value_changed)
        row.addWidget(self.slider, 1)
        self.end_label = QtGui.QLabel("t1")
        row.addWidget(self.end_label)
        layout.addLayout(row)

        self.info = QtGui.QLabel()
        self.info.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
        layout.addWidget(self.info)
        self.setWidget(body)

        self.timer = QtCore.QTimer(self)
        self.timer.setInterval(PLAY_INTERVAL_MS)
        self.timer.timeout.connect(self._tick)

        self._doc_observer = _DocumentObserver(self)
        self._sel_observer = _SelectionObserver(self)
        FreeCAD.addDocumentObserver(self._doc_observer)
        FreeCADGui.Selection.addObserver(self._sel_observer)
        self.destroyed.connect(lambda *a, d=self._doc_observer, s=self._sel_observer: _remove_observers(d, s))

    # --- the Track shown ---------------------------------------------------------------------
    def track(self):
        doc = FreeCAD.getDocument(self._doc_name) if self._doc_name in FreeCAD.listDocuments() else None
        obj = doc.getObject(self._track_name) if doc is not None and self._track_name else None
        return obj if obj is not None and is_timed(obj) else None

    def is_current(self, obj):
        try:
            return obj.Name == self._track_name and obj.Document.Name == self._doc_name
        except Exception:
            return False

    def refresh(self, track=None, keep=False):
        """Lists the active document's Tracks and shows `track` (or keeps the current one, or
        takes the first)."""
        if track is None or not is_timed(track):
            track = self.track() if keep or track is None else None
        doc = track.Document if track is not None else FreeCAD.ActiveDocument
        found = tracks(doc, is_timed)
        if track is None and found:
            track = found[0]
        self.combo.blockSignals(True)
        self.combo.clear()
        for t in found:
            self.combo.addItem(QtGui.QIcon(icon("Tracer_Track")), t.Label, t.Name)
        if track is not None:
            self.combo.setCurrentIndex(max(self.combo.findData(track.Name), 0))
        self.combo.blockSignals(False)
        self._doc_name = doc.Name if doc is not None else None
        self._track_name = track.Name if track is not None else None
        self._sync()

    def _track_chosen(self, index):
        self._track_name = self.combo.itemData(index) if index >= 0 else None
        self._sync()

    def _sync(self):
        """Slider, ticks and labels from the Track (without setting its time)."""
        track = self.track()
        enabled = track is not None
        for w in (self.slider, self.play, self.snap, self.combo):
            w.setEnabled(enabled)
        if not enabled:
            self.play.setChecked(False)
            self.start_label.setText("t0")
            self.end_label.setText("t1")
            self.info.setText("No Track in the active document: select two faces and use Track intersection.")
            return
        t0, t1 = track.T0, track.T1
        self.start_label.setText(f"{t0:g}")
        self.end_label.setText(f"{t1:g}")
        n = max(int(track.FrameCount), 1)
        self.slider.setTickInterval(max(1, round(SLIDER_STEPS / (n - 1))) if n > 1 else SLIDER_STEPS)
        self.slider.blockSignals(True)
        self.slider.setValue(self.position_of(track, track.Time))
        self.slider.blockSignals(False)
        self._show_info(track)

    @staticmethod
    def position_of(track, t):
        span = track.T1 - track.T0
        if span == 0:
            return 0
        return int(round(min(max((t - track.T0) / span, 0.0), 1.0) * SLIDER_STEPS))

    def time_at(self, track, value):
        t = track.T0 + (track.T1 - track.T0) * value / SLIDER_STEPS
        if self.snap.isChecked():
            t = min(frame_times(track), key=lambda ft: abs(ft - t))
        return t

    def _show_info(self, track, error=None):
        if error:
            self.info.setText(f"<span style='color:#c01c28'>{error}</span>")
            return
        times = frame_times(track)
        i = min(range(len(times)), key=lambda k: abs(times[k] - track.Time))
        try:
            curves = len(track.Shape.Edges)
        except Exception:
            curves = 0
        at = "at" if abs(times[i] - track.Time) <= 1e-12 * max(1.0, abs(track.Time)) else "nearest"
        self.info.setText(f"<b>t = {track.Time:.6f}</b> &nbsp; {curves} curve{'s' if curves != 1 else ''}"
                          f" &nbsp; <span style='color:gray'>frame {i + 1} of {len(times)} ({at} t = {times[i]:.6f})</span>")

    # --- moving through time -----------------------------------------------------------------
    def _value_changed(self, value):
        track = self.track()
        if track is None:
            return
        t = self.time_at(track, value)
        try:
            if track.Time != t:
                was_touched = "Touched" in track.State
                self.setting = True
                try:
                    track.Time = t
                finally:
                    self.setting = False
                if not was_touched and "Touched" in track.State:
                    track.purgeTouched()  # the Shape is up to date: no recompute is due
            FreeCADGui.updateGui()
        except Exception as e:  # shown in the dock and the report view, never a traceback
            self.play.setChecked(False)
            FreeCAD.Console.PrintError(f"Tracer: {track.Label}: time {t:g}: {e}\n")
            self._show_info(track, error=f"{type(e).__name__}: {e}")
            return
        self._show_info(track)

    def _play_toggled(self, on):
        self.play.setIcon(self.style().standardIcon(QtGui.QStyle.SP_MediaPause if on else QtGui.QStyle.SP_MediaPlay))
        if on:
            self.timer.start()
        else:
            self.timer.stop()

    def _tick(self):
        if self.track() is None:
            self.play.setChecked(False)
            return
        value = self.slider.value() + PLAY_STEP
        self.slider.setValue(0 if value > SLIDER_STEPS else value)

    def closeEvent(self, event):
        self.play.setChecked(False)
        super().closeEvent(event)


def _remove_observers(doc_observer, sel_observer):
    try:
        FreeCAD.removeDocumentObserver(doc_observer)
    except Exception:
        pass
    try:
        FreeCADGui.Selection.removeObserver(sel_observer)
    except Exception:
        pass
