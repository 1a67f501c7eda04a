"""An animation of a Track: the 3D view rendered at every frame time, the part and the curves
at that time, the time and the curve count written on each image, into an animated GIF (or an
MP4 through ffmpeg, where it is installed)::

    Tracer.export_animation(track, "/tmp/sweep.gif")                  # in the GUI
    Tracer.export_animation(track, "/tmp/sweep.mp4", fps=25)          # needs ffmpeg
    # from a macro without a screen: xvfb-run -a freecad macro.py

Each frame sets the Track's Time (its shape becomes the curves at exactly that time, as the
time slider does) and moves the displayed part: a face that moves rigidly (Translation: by
t v; Rotation, Screw, Placements: by the motion g(t)) has its object's display moved so,
through the object's Coin transform only, so the document is not changed and nothing
recomputes. Faces that morph or offset along their normals are shown at rest (limit: their
deformed surfaces are not drawn, nor a normal offset riding on a rigid motion). The images come from
View3DInventor.saveImage (off-screen, so the window may be hidden or under Xvfb); the text is
drawn with Pillow's ImageDraw, the GIF written by Pillow. Afterwards the Track's Time and the
displays are as they were.

Progress: a line on the console every tenth of the frames, FreeCAD's progress bar in the GUI
(Escape cancels), and `progress(done, total)` when given (returning False cancels); a
cancelled export raises Tracer.CancelledError and leaves no file.
"""

import os
import shutil
import subprocess
import tempfile

import FreeCAD
import FreeCADGui

from .. import compat
from ..api.errors import CancelledError, InvalidInputError, UnsupportedError
from ..api.fields import placement_of
from ..features import export as _export
from ..features import samples as _samples

FONT_FILES = ("DejaVuSans.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")


def ffmpeg():
    """The ffmpeg executable, or None."""
    return shutil.which("ffmpeg")


def _font(size):
    from PIL import ImageFont

    for name in FONT_FILES:
        try:
            return ImageFont.truetype(name, size)
        except OSError:
            continue
    return ImageFont.load_default()  # a small bitmap font: still legible


def caption(image, text, size):
    """Writes `text` in the image's top left corner, dark on a light box (Pillow ImageDraw)."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(image)
    font = _font(size)
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
    pad = max(2, size // 4)
    draw.rectangle([0, 0, right - left + 3 * pad, bottom - top + 3 * pad], fill=(255, 255, 255))
    draw.text((pad - left, pad - top), text, fill=(0, 0, 0), font=font)
    return image


class _Motions:
    """Moves the displays of the objects whose faces move rigidly (Translation, Rotation, Screw,
    Placements) to time t, through their Coin transforms only, and puts them back."""

    RIGID = ("Translation", "Rotation", "Screw", "Placements")

    def __init__(self, track):
        self.moves = []  # (transform node, placement at rest, t -> FreeCAD.Placement of the motion)
        seen = set()
        # A feature may list its moving objects itself (a Clash study: every part and its motion).
        listed = getattr(getattr(track, "Proxy", None), "rigid_parts", None)
        for obj, motion in listed(track) if listed is not None else []:
            self._add(obj, lambda motion=motion: motion, seen)
        for side in "ABC" if listed is None else "":
            link = getattr(track, f"Face{side}", None)
            if not link or link[0] is None or getattr(track, f"Field{side}", "") not in self.RIGID:
                continue
            self._add(link[0], lambda side=side: self.motion_of(track, side), seen)

    def _add(self, obj, motion, seen):
        """Moves obj's display by motion() (t -> FreeCAD.Placement), once per object."""
        if obj.Name in seen or obj.ViewObject is None:
            return
        seen.add(obj.Name)
        node = self._transform(obj.ViewObject)
        if node is not None:
            rest = FreeCAD.Placement(FreeCAD.Vector(*node.translation.getValue().getValue()),
                                     FreeCAD.Rotation(*node.rotation.getValue().getValue()))
            self.moves.append((node, rest, motion()))

    @staticmethod
    def motion_of(track, side):
        """t -> the rigid motion g(t) of the face as a FreeCAD.Placement (fields.placement_of)."""
        return placement_of(track.Proxy.field_of(track, side), track.T0, track.T1)

    @staticmethod
    def _transform(vobj):
        return compat.coin_child(vobj, "Transform", first_only=True)

    @staticmethod
    def _set(node, placement):
        node.translation.setValue(*placement.Base)
        node.rotation.setValue(*placement.Rotation.Q)  # (x, y, z, w), as Coin's SbRotation

    def at(self, t):
        for node, rest, motion in self.moves:
            self._set(node, motion(t).multiply(rest))

    def restore(self):
        for node, rest, _ in self.moves:
            self._set(node, rest)


class _HiddenChildren:
    """Hides the displays of the Track's frame sketches, frame curves and triple points (the
    curves at other times) while the frames render, through their display-mode switches only,
    and shows them again."""

    def __init__(self, track):
        self.switches = []
        for name in ("Frames", "Curves", "TriplePoints"):
            for child in getattr(track, name, None) or []:
                switch = self._switch(getattr(child, "ViewObject", None))
                if switch is not None and switch.whichChild.getValue() != -1:
                    self.switches.append((switch, switch.whichChild.getValue()))
                    switch.whichChild = -1

    @staticmethod
    def _switch(vobj):
        return compat.coin_child(vobj, "Switch")

    def restore(self):
        for switch, child in self.switches:
            switch.whichChild = child


class _Progress:
    """Console lines, FreeCAD's progress bar (cancellable) and the caller's callback."""

    def __init__(self, total, callback):
        self.total, self.callback = total, callback
        self.indicator = None
        try:
            self.indicator = FreeCAD.Base.ProgressIndicator()
            self.indicator.start("Tracer: animation", total)
        except Exception:
            self.indicator = None

    def step(self, done, t):
        if done == self.total or done % max(1, self.total // 10) == 0:
            FreeCAD.Console.PrintMessage(f"Tracer: animation frame {done}/{self.total}, t={t:.6g}\n")
        if self.indicator is not None:
            try:
                self.indicator.next(True)
            except Exception:  # Escape (and the confirmation) in the progress bar
                self.indicator.stop()
                self.indicator = None
                return False
        if self.callback is not None and self.callback(done, self.total) is False:
            return False
        return True

    def stop(self):
        if self.indicator is not None:
            self.indicator.stop()
            self.indicator = None


def _loop_counts(track, times):
    """Curves per frame from the stored samples (None when the Track holds none)."""
    arrays = _samples.read_arrays(track)
    if arrays is None or len(arrays["times"]) != len(times):
        return None
    return [int(n) for n in arrays["frame_loops"]]


def render_frames(track, folder, width=640, height=480, background="Current", font_size=None,
                  progress=None, hide_frames=True):
    """Renders every frame of `track` into PNG files in `folder` (frame_00000.png, ...), each
    with 't = ...   curves: N' written on it; `hide_frames` hides the frame sketches and curves
    (the curves at other times) meanwhile. Returns [(path, time, curve count), ...]."""
    from PIL import Image

    guidoc = FreeCADGui.getDocument(track.Document.Name)
    view = guidoc.ActiveView if guidoc is not None else None
    if view is None or not hasattr(view, "saveImage"):
        raise UnsupportedError(f"export_animation: the document of {track.Label} has no 3D view")
    times = _export.frame_times(track)
    counts = _loop_counts(track, times)
    font_size = font_size or max(12, height // 24)
    motions = _Motions(track)
    hidden = _HiddenChildren(track) if hide_frames else None
    old_time = track.Time
    was_touched = "Touched" in track.State
    bar = _Progress(len(times), progress)
    out = []
    try:
        for i, t in enumerate(times):
            track.Time = t
            motions.at(t)
            FreeCADGui.updateGui()
            path = os.path.join(folder, f"frame_{i:05d}.png")
            view.saveImage(path, int(width), int(height), background)
            count = counts[i] if counts is not None else len(track.Shape.Edges)
            with Image.open(path) as image:
                framed = caption(image.convert("RGB"), f"t = {t:.4f}    curves: {count}", font_size)
            framed.save(path)
            out.append((path, t, count))
            if not bar.step(i + 1, t):
                raise CancelledError(f"export_animation cancelled at frame {i + 1} of {len(times)}")
    finally:
        bar.stop()
        motions.restore()
        if hidden is not None:
            hidden.restore()
        track.Time = old_time
        if not was_touched:
            track.purgeTouched()
        FreeCADGui.updateGui()
    return out


def write_gif(pngs, path, fps):
    """An animated GIF of the PNG files, one image per file, looping; Pillow adapts a palette per
    image (so colours stay close) and keeps every image (each has its own caption)."""
    from PIL import Image

    images = []
    for png in pngs:
        with Image.open(png) as image:
            images.append(image.convert("RGB").quantize(colors=255, method=Image.Quantize.MEDIANCUT))
    duration = max(20, int(round(1000.0 / fps)))
    images[0].save(path, save_all=True, append_images=images[1:], duration=duration, loop=0, optimize=False)


def write_mp4(folder, path, fps):
    """An H.264 MP4 of folder/frame_%05d.png through ffmpeg (sizes rounded up to even)."""
    exe = ffmpeg()
    if exe is None:
        raise UnsupportedError("export_animation: MP4 needs ffmpeg (apt-get install ffmpeg); write a .gif instead")
    command = [exe, "-y", "-loglevel", "error", "-framerate", f"{fps:g}", "-i", os.path.join(folder, "frame_%05d.png"),
               "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", path]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise UnsupportedError(f"export_animation: ffmpeg failed: {done.stderr.strip()[-500:]}")


def export_animation(track, path, width=640, height=480, fps=10, background="Current", fit=False,
                     font_size=None, progress=None, hide_frames=True):
    """Renders the 3D view at every frame of `track` (FrameCount images, T0 to T1) into `path`:
    an animated GIF (.gif) or, where ffmpeg is installed, an MP4 (.mp4). `fit` fits the view to
    the scene first (at the Track's current time); else the camera is as the user left it.
    `hide_frames`: the Track's frame sketches and curves are not drawn (only the curves at each
    frame's time). Returns a dict: path, frames, times, curve counts."""
    if not FreeCAD.GuiUp:
        raise UnsupportedError("export_animation renders the 3D view: run it in FreeCAD's GUI "
                               "(or under Xvfb: xvfb-run -a freecad macro.py)")
    from ..features.clash import ClashFeature

    _export._check_track(track, "export_animation", also=(ClashFeature,))
    path = os.fspath(path)
    kind = os.path.splitext(path)[1].lower()
    if kind not in (".gif", ".mp4"):
        raise InvalidInputError(f"export_animation: write a .gif or an .mp4, not {path!r}")
    if kind == ".mp4" and ffmpeg() is None:
        raise UnsupportedError("export_animation: MP4 needs ffmpeg (apt-get install ffmpeg); write a .gif instead")
    if not os.path.isdir(os.path.dirname(os.path.abspath(path))):
        raise InvalidInputError(f"export_animation: no folder {os.path.dirname(os.path.abspath(path))!r}")
    for name, value in (("width", width), ("height", height), ("fps", fps)):
        if not value > 0:
            raise InvalidInputError(f"export_animation: {name} must be positive, got {value!r}")
    if fit:
        FreeCADGui.getDocument(track.Document.Name).ActiveView.fitAll()
    folder = tempfile.mkdtemp(prefix="tracer_animation_")
    partial = os.path.join(folder, "animation" + kind)  # moved to `path` once whole
    try:
        frames = render_frames(track, folder, width, height, background, font_size, progress, hide_frames)
        if kind == ".gif":
            write_gif([p for p, _, _ in frames], partial, fps)
        else:
            write_mp4(folder, partial, fps)
        shutil.move(partial, path)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    FreeCAD.Console.PrintMessage(f"Tracer: wrote {path} ({len(frames)} frames)\n")
    return {"path": path, "frames": len(frames), "times": [t for _, t, _ in frames],
            "curves": [n for _, _, n in frames]}
