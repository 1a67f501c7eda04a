"""A Track's samples in one compact file: every frame's loops (their points, closed or not,
their pair of faces) as a few flat NumPy arrays in an uncompressed .npz, held by the Track's
`Samples` property (App::PropertyFileIncluded: the document keeps the file inside the .FCStd
and hands it back, unpacked into its TransientDir, when reopened). A 1001-frame Track holds one
file, not a property (or a document object) per frame::

    frames = Tracer.samples_of(track)      # [(time, [Loop(points, closed, pair), ...]), ...]
    frames[i][1][j].points                 # n x 3 float64, exactly the tracked samples

Layout (all 1-D or n x 3, so the file is a handful of contiguous arrays): `times` (frames),
`frame_loops` (loops per frame), `loop_sizes` (samples per loop), `closed` (per loop, bool),
`pairs` (per loop: 0 for A-B, 1 for A-C, 2 for B-C), `points` (all samples, float64 x 3) and
`version`. Only the points are stored, not each face's (u, v): those cost the core about 4 µs a
sample to locate, and a macro that wants them runs the Track's tracker again.
"""

import collections
import os
import tempfile

from ..api.errors import InvalidInputError

VERSION = 1
PAIRS = (("A", "B"), ("A", "C"), ("B", "C"))
PROPERTY = "Samples"

Loop = collections.namedtuple("Loop", "points closed pair")


def add_property(obj):
    """The Track's Samples property (documents of older versions get it on restore, empty)."""
    if PROPERTY not in obj.PropertiesList:
        obj.addProperty("App::PropertyFileIncluded", PROPERTY, "Results",
                        "Every frame's samples (points of each loop), one .npz file kept in the document")
        obj.setEditorMode(PROPERTY, 1)


def arrays_of(res):
    """The storage arrays of a TrackResult (two- or three-face)."""
    import numpy

    times, frame_loops, sizes, closed, pairs, chunks = [], [], [], [], [], []
    for frame in res.frames:
        times.append(frame.time)
        frame_loops.append(len(frame.loops))
        for loop in frame.loops:
            pts = numpy.asarray(loop.array, dtype=numpy.float64).reshape(-1, 3)
            sizes.append(len(pts))
            closed.append(bool(loop.closed))
            pairs.append(PAIRS.index(tuple(getattr(loop, "pair", ("A", "B")))))
            chunks.append(pts)
    return {
        "version": numpy.array([VERSION], dtype=numpy.int32),
        "times": numpy.array(times, dtype=numpy.float64),
        "frame_loops": numpy.array(frame_loops, dtype=numpy.int32),
        "loop_sizes": numpy.array(sizes, dtype=numpy.int64),
        "closed": numpy.array(closed, dtype=bool),
        "pairs": numpy.array(pairs, dtype=numpy.int8),
        "points": numpy.concatenate(chunks) if chunks else numpy.zeros((0, 3)),
    }


def write(obj, res):
    """Stores the samples of `res` in obj.Samples (the file is copied into the document)."""
    import numpy

    add_property(obj)
    handle, path = tempfile.mkstemp(prefix=f"{obj.Name}_samples_", suffix=".npz")
    os.close(handle)
    try:
        numpy.savez(path, **arrays_of(res))
        obj.Samples = path  # FreeCAD copies the file into the document's transient folder
    finally:
        if os.path.exists(path) and os.path.abspath(getattr(obj, PROPERTY, "") or "") != os.path.abspath(path):
            os.remove(path)


def read_arrays(track):
    """The stored arrays (a dict), or None when the Track holds no samples (a document saved by
    an older version, or a Track not recomputed yet)."""
    import numpy

    path = getattr(track, PROPERTY, "") or ""
    if not path or not os.path.isfile(path):
        return None
    with numpy.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    version = int(arrays.get("version", [0])[0])
    if version != VERSION:
        raise InvalidInputError(f"{track.Label}: samples stored by a newer Tracer (version {version}); recompute the Track")
    return arrays


def frames_of(arrays):
    """[(time, [Loop, ...]), ...] of stored arrays (each Loop's points a view into `points`)."""
    out, loop, start = [], 0, 0
    sizes, closed, pairs, points = arrays["loop_sizes"], arrays["closed"], arrays["pairs"], arrays["points"]
    for time, count in zip(arrays["times"], arrays["frame_loops"]):
        loops = []
        for _ in range(int(count)):
            n = int(sizes[loop])
            loops.append(Loop(points[start:start + n], bool(closed[loop]), PAIRS[int(pairs[loop])]))
            start += n
            loop += 1
        out.append((float(time), loops))
    return out


def samples_of(track):
    """Every frame's samples of a Track: [(time, [Loop(points, closed, pair), ...]), ...] with
    `points` an n x 3 float64 array; raises InvalidInputError when the Track holds none."""
    arrays = read_arrays(track)
    if arrays is None:
        raise InvalidInputError(f"{track.Label} holds no samples (saved by an older Tracer, or not "
                         f"recomputed): recompute it first")
    return frames_of(arrays)
