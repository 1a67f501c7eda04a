"""An animation of a Track: the 3D view rendered at every frame time, the part and the curves
at that time, the time and the curve count written on each image, into an animated GIF (or an
MP4 through ffmpeg, where it is installed)::

    Tracer.export_animation(track, "/tmp/sweep.gif")                  # in the GUI
    Tracer.export_animation(track, "/tmp/sweep.mp4", fps=25)          # needs ffmpeg
    # from a macro without a screen: xvfb-run -a freecad macro.py

Each frame sets the Track's Time (its shape becomes the curves at exactly that time, as the
time slider does) and moves the displayed part: a face that translates (field Translation)
has its object's display moved by t v, through the object's Coin transform only, so the
document is not changed and nothing recomputes. Faces that morph or offset along their normals
are shown at rest (limit: their deformed surfaces are not drawn). The images come from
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

from ..api.errors import CancelledError, InvalidInputError, UnsupportedError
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
    """Moves the displays of the Track's translating faces' objects to time t (their Coin
    transforms only) and puts them back."""

    def __init__(self, track):
        self.moves = []  # (transform node, base translation, translation vector per unit time)
        seen = set()
        for side in "ABC":
            link = getattr(track, f"Face{side}", None)
            if not link or link[0] is None or getattr(track, f"Field{side}") != "Translation":
                continue
            obj = link[0]
            if obj.Name in seen or obj.ViewObject is None:
                continue
            seen.add(obj.Name)
            node = self._transform(obj.ViewObject)
            if node is not None:
                base = node.translation.getValue().getValue()
                self.moves.append((node, base, getattr(track, f"Vector{side}")))

    @staticmethod
    def _transform(vobj):
        try:
            root = vobj.RootNode
            node = root.getChild(0) if root.getNumChildren() else None
        except Exception:
            return None
        if node is None or node.getTypeId().getName().getString() != "Transform":
            return None
        return node

    def at(self, t):
        for node, (x, y, z), v in self.moves:
            node.translation.setValue(x + t * v.x, y + t * v.y, z + t * v.z)

    def restore(self):
        for node, base, _ in self.moves:
            node.translation.setValue(*base)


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
                  progress=None):
    """Renders every frame of `track` into PNG files in `folder` (frame_00000.png, ...), each
    with 't = ...   curves: N' written on it. Returns [(path, time, curve count), ...]."""
    from PIL import Image

    guidoc = FreeCADGui.getDocument(track.Document.Name)
    view = guidoc.ActiveView if guidoc is not None else None
    if view is None or not hasattr(view, "saveImage"):
        raise UnsupportedError(f"export_animation: the document of {track.Label} has no 3D view")
    times = _export.frame_times(track)
    counts = _loop_counts(track, times)
    font_size = font_size or max(12, height // 24)
    motions = _Motions(track)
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
                     font_size=None, progress=None):
    """Renders the 3D view at every frame of `track` (FrameCount images, T0 to T1) into `path`:
    an animated GIF (.gif) or, where ffmpeg is installed, an MP4 (.mp4). `fit` fits the view to
    the scene first (at the Track's current time); else the camera is as the user left it.
    Returns a dict: path, frames, times, curve counts."""
    if not FreeCAD.GuiUp:
        raise UnsupportedError("export_animation renders the 3D view: run it in FreeCAD's GUI "
                               "(or under Xvfb: xvfb-run -a freecad macro.py)")
    _export._check_track(track, "export_animation")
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
        frames = render_frames(track, folder, width, height, background, font_size, progress)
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
