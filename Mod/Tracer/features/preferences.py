"""Tracer's preferences: what Edit -> Preferences -> Tracer sets (Tracer.gui.preferences_page)
and what new Tracks read (makeTrack's defaults, the task panel, the view provider). They live
in FreeCAD's parameters under User parameter:BaseApp/Preferences/Mod/Tracer, so macros can set
them too::

    from Tracer.features import preferences
    preferences.set_value("Frames", 101)
    preferences.get()["Frames"]       # 101; a new Track gets 101 frames unless told otherwise

Values that are missing or out of range read as their defaults; nothing here raises for a
stored value (a hand-edited user.cfg must not break tracking).
"""

import FreeCAD

PATH = "User parameter:BaseApp/Preferences/Mod/Tracer"
EVOLUTIONS = ("zeta", "eta", "chi")
SKETCH_MODES = ("auto", "all", "every", "none")  # auto (below), every frame, every k-th frame, none
AUTO_SKETCHES = 101  # auto: every frame up to this many frames, else every k-th, about this many
TIMELINE_PLACES = ("document", "folder", "none")  # beside the document, in a folder, no plot

# name: (kind, default). Colours are FreeCAD's packed 0xRRGGBBAA (what Gui::PrefColorButton
# stores), so FreeCAD's own parameter editor shows them as it shows its own colours.
DEFAULTS = {
    "Tolerance": ("float", 1e-7),          # largest distance of a sample from either surface
    "Frames": ("int", 21),                 # frames from T0 to T1 inclusive
    "Evolution": ("string", "zeta"),       # evolution vector field
    "CurveColor": ("color", 0xCC1C29FF),   # the Track's curves at its Time (red)
    "FrameCurveColor": ("color", 0x1A66CCFF),  # each frame's 3D curve feature (blue)
    "LineWidth": ("float", 3.0),           # both, in pixels
    "SketchMode": ("string", "auto"),      # which frames get a sketch and a 3D curve feature
    "SketchEvery": ("int", 10),            # k of SketchMode 'every'
    "TimelinePlace": ("string", "document"),  # where the timeline PNG goes
    "TimelineFolder": ("string", ""),      # the folder of TimelinePlace 'folder'
}
_CHOICES = {"Evolution": EVOLUTIONS, "SketchMode": SKETCH_MODES, "TimelinePlace": TIMELINE_PLACES}
_RANGES = {"Tolerance": (1e-14, 1.0), "Frames": (1, 1000000), "LineWidth": (0.5, 20.0),
           "SketchEvery": (1, 1000000)}


def _group():
    return FreeCAD.ParamGet(PATH)


def _valid(name, value):
    if name in _CHOICES:
        return value in _CHOICES[name]
    if name in _RANGES:
        lo, hi = _RANGES[name]
        return lo <= value <= hi
    return True


def value(name):
    """One preference (its default when unset or invalid)."""
    kind, default = DEFAULTS[name]
    g = _group()
    if kind == "float":
        v = g.GetFloat(name, default)
    elif kind == "int":
        v = g.GetInt(name, default)
    elif kind == "color":
        v = g.GetUnsigned(name, default)
    else:
        v = g.GetString(name, default)
    return v if _valid(name, v) else default


def get():
    """Every preference, as a dict name -> value."""
    return {name: value(name) for name in DEFAULTS}


def set_value(name, v):
    """Stores one preference; raises ValueError naming a bad value (the page validates first)."""
    if name not in DEFAULTS:
        raise ValueError(f"Tracer preferences: no preference {name!r}; known: {', '.join(DEFAULTS)}")
    kind, _ = DEFAULTS[name]
    g = _group()
    if kind == "float":
        v = float(v)
    elif kind in ("int", "color"):
        v = int(v)
    else:
        v = str(v)
    if not _valid(name, v):
        allowed = _CHOICES.get(name) or _RANGES.get(name)
        raise ValueError(f"Tracer preferences: {name} = {v!r} is not allowed ({allowed})")
    {"float": g.SetFloat, "int": g.SetInt, "color": g.SetUnsigned, "string": g.SetString}[kind](name, v)


def reset():
    """Removes every stored preference (back to the defaults)."""
    g = _group()
    for name, (kind, _) in DEFAULTS.items():
        {"float": g.RemFloat, "int": g.RemInt, "color": g.RemUnsigned, "string": g.RemString}[kind](name)


def rgb(packed):
    """(r, g, b) in [0, 1] of a packed 0xRRGGBBAA colour (what a view object's LineColor takes)."""
    packed = int(packed)
    return tuple(((packed >> shift) & 0xFF) / 255.0 for shift in (24, 16, 8))


def packed(color):
    """0xRRGGBBAA of an (r, g, b[, a]) colour in [0, 1] (alpha 1 when not given)."""
    r, g, b, *a = (list(color) + [1.0])[:4]
    return sum(int(round(min(max(c, 0.0), 1.0) * 255)) << s for c, s in zip((r, g, b, a[0]), (24, 16, 8, 0)))


def sketch_every():
    """The SketchEvery a new Track gets: -1 (auto), 1 (every frame), k (every k-th) or 0 (none)."""
    mode = value("SketchMode")
    return {"auto": -1, "all": 1, "none": 0}.get(mode, value("SketchEvery"))


def sketched_frames(count, every):
    """Indices of the frames that get a sketch and a 3D curve feature among `count` frames:
    all for every = 1, none for 0, else 0, k, 2k, ... and always the last frame. every = -1
    (auto): all up to AUTO_SKETCHES frames, else k = ceil((count - 1) / (AUTO_SKETCHES - 1)),
    so a 1001-frame Track gets 101 sketches (its Time shows the curves at any time)."""
    if every < 0:
        every = 1 if count <= AUTO_SKETCHES else -(-(count - 1) // (AUTO_SKETCHES - 1))
    if every == 0 or count <= 0:
        return []
    chosen = list(range(0, count, every))
    if chosen[-1] != count - 1:
        chosen.append(count - 1)
    return chosen


def timeline_folder(doc_file_name):
    """Folder of a Track's timeline PNG, or None for no plot: beside the saved document (the
    temporary folder for an unsaved one), or the chosen folder (made if missing)."""
    import os
    import tempfile

    place = value("TimelinePlace")
    if place == "none":
        return None
    if place == "folder":
        folder = os.path.expanduser(value("TimelineFolder"))
        if folder:
            try:
                os.makedirs(folder, exist_ok=True)
                return folder
            except OSError as e:
                FreeCAD.Console.PrintWarning(f"Tracer: timeline folder {folder!r} unusable ({e}); "
                                             f"the plot goes beside the document\n")
    return os.path.dirname(doc_file_name) if doc_file_name else tempfile.gettempdir()
