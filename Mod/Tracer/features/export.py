"""Exports of a Track for other tools: the curves of every frame to STEP, the events to CSV.

    Tracer.export_step(track, "/tmp/curves.step")             # one compound per frame, named
                                                             # 'Track t=0.250' (its time)
    Tracer.export_step(track, "/tmp/frames", per_frame=True)   # one file per frame
    Tracer.export_events_csv(track, "/tmp/events.csv")        # a header, then one row per event

STEP is written by OpenCASCADE's STEP writer through FreeCAD (Import.export for the named
compounds of one file, Shape.exportStep per frame); the curves are the Track's own frame curve
features when every frame has one, else the Track's tracker runs again over its frames (a Track
that keeps a sketch for every k-th frame only) and each frame's curves are fitted within the
Track's tolerance, as the frame curve features are.
"""

import csv
import os

import FreeCAD

from ..api.errors import InvalidInputError
from . import samples
from .track import EVENT_COLUMNS, THREE_EVENT_COLUMNS, TrackFeature, _time_decimals, is_three

CSV_COLUMNS = ["kind", "time", "x", "y", "z", "uA", "vA", "uB", "vB", "surface", "boundary"]
THREE_CSV_COLUMNS = CSV_COLUMNS + ["pair", "uC", "vC"]
assert len(CSV_COLUMNS) == len(EVENT_COLUMNS) and len(THREE_CSV_COLUMNS) == len(THREE_EVENT_COLUMNS)


def _check_track(track, what, also=()):
    """A Track (or one of the feature classes `also`: the animation takes a Clash study) that is
    up to date."""
    if not isinstance(getattr(track, "Proxy", None), (TrackFeature, *also)):
        raise InvalidInputError(f"{what}: expected a Tracer Track, got {getattr(track, 'Label', track)!r}")
    if not track.isValid() or "Touched" in track.State:
        raise InvalidInputError(f"{what}: {track.Label} is not up to date; recompute it first")


def frame_times(track):
    """The Track's frame times (T0 to T1, FrameCount of them): those of its samples file, else
    as its tracker spaces them (a document saved before the samples file existed)."""
    arrays = samples.read_arrays(track)
    if arrays is not None and len(arrays["times"]) == track.FrameCount:
        return [float(t) for t in arrays["times"]]
    tracker = track.Proxy.tracker(track)
    if hasattr(tracker, "times"):
        return list(tracker.times(track.FrameCount))
    n = track.FrameCount  # a three-face tracker spaces them so (Tracer.api.three.ThreeTracker.run)
    return [track.T0 + (track.T1 - track.T0) * k / max(n - 1, 1) for k in range(n)]


def frame_shapes(track, progress=None):
    """[(time, compound of the frame's curves), ...] for every frame of the Track. The frame
    curve features when there is one per frame, else one run of the Track's tracker and a fit
    per frame. progress(done, total) after each frame; returning False cancels (CancelledError)."""
    import Part

    from ..api.errors import CancelledError

    times = frame_times(track)
    curves = list(track.Curves)
    if len(curves) == len(times) and all(c is not None for c in curves):
        shapes = [(t, c.Shape.copy()) for t, c in zip(times, curves)]
        if progress is not None and progress(len(times), len(times)) is False:
            raise CancelledError("export cancelled")
        return shapes
    res = track.Proxy.tracker(track).run(frames=track.FrameCount)
    out = []
    for i, frame in enumerate(res.frames):
        if not frame.loops:
            shape = Part.Compound([])
        elif is_three(track):
            shape = Part.makeCompound([e for _, e in res.edges(i)])
        else:
            shape = res.shape(i)
        out.append((frame.time, shape))
        if progress is not None and progress(i + 1, len(res.frames)) is False:
            raise CancelledError("export cancelled")
    return out


def frame_name(track, time):
    """'Track t=0.250': the Track's label and the frame's time, as its frame sketches are named."""
    decimals = _time_decimals(track.T0, track.T1, track.FrameCount)
    return f"{track.Label} t={time:.{decimals}f}"


def export_step(track, path, per_frame=False, progress=None):
    """Writes the curves of every frame of `track` to STEP. One file (`path`) holding one
    compound per frame, named by the frame's time ('Track t=0.250'; a frame without curves is an
    empty compound); or with per_frame=True one file per frame in the folder `path` (made if
    missing), named 'Track_t=0.250.step'. Returns the list of files written."""
    import Part  # noqa: F401  (loads Part's STEP writer)

    _check_track(track, "export_step")
    path = os.fspath(path)
    shapes = frame_shapes(track, progress)
    if per_frame:
        os.makedirs(path, exist_ok=True)
        written = []
        for time, shape in shapes:
            name = frame_name(track, time).replace(" ", "_") + ".step"
            out = os.path.join(path, name)
            shape.exportStep(out)
            written.append(out)
        return written
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InvalidInputError(f"export_step: no folder {folder!r}")
    _export_named(track, shapes, path)
    return [path]


def _export_named(track, shapes, path):
    """One STEP file with a named compound per frame: the names go through XCAF, so the
    compounds are put into a hidden temporary document and exported with Import.export."""
    import Import

    active = FreeCAD.ActiveDocument
    doc = FreeCAD.newDocument("TracerStepExport", hidden=True)
    try:
        objects = []
        for k, (time, shape) in enumerate(shapes):
            obj = doc.addObject("Part::Feature", f"Frame{k}")
            obj.Label = frame_name(track, time)
            obj.Shape = shape
            objects.append(obj)
        Import.export(objects, path)
    finally:
        FreeCAD.closeDocument(doc.Name)
        if active is not None and active.Name in FreeCAD.listDocuments():
            FreeCAD.setActiveDocument(active.Name)
    if not os.path.isfile(path):
        raise InvalidInputError(f"export_step: the STEP writer wrote nothing to {path!r}")


def event_rows(track):
    """The Track's events as CSV rows (strings, numbers as Python writes them back exactly)."""
    three = is_three(track)
    width = len(THREE_CSV_COLUMNS if three else CSV_COLUMNS)
    rows = []
    for line in track.Events:
        fields = line.split(";")
        rows.append((fields + [""] * width)[:width])  # documents of older versions lack the last
    return rows


def export_events_csv(track, path):
    """Writes the Track's events to a CSV file: a header (kind, time, x, y, z, uA, vA, uB, vB,
    surface, boundary; for three faces also pair, uC, vC), then one row per event in time
    order, numbers with all their digits. Returns the number of events written."""
    _check_track(track, "export_events_csv")
    columns = THREE_CSV_COLUMNS if is_three(track) else CSV_COLUMNS
    rows = event_rows(track)
    with open(os.fspath(path), "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(columns)
        writer.writerows(rows)
    return len(rows)
