"""What a 1001-frame demo Track costs in a document: making it, the .FCStd's size (and what
inside it takes the room), and reopening it, for a sketch and 3D curve feature at every frame,
every 10th, every 100th and none. In freecadcmd:
    HOME=build/freecad-home TRACER_RUN=bench/large_document.py freecadcmd scripts/fcrun.py
TRACER_BENCH_FRAMES (default 1001) and TRACER_BENCH_EVERY (default '1,10,100,0') change the runs."""

import os
import tempfile
import time
import zipfile

import FreeCAD

import Tracer
from Tracer import demo

FRAMES = int(os.environ.get("TRACER_BENCH_FRAMES", "1001"))
EVERY = [int(k) for k in os.environ.get("TRACER_BENCH_EVERY", "1,10,100,0").split(",")]
OUT = tempfile.mkdtemp(prefix="tracer_large_")


def entry_sizes(path):
    """Bytes (compressed in the zip) by kind of entry: Document.xml, the samples file, shapes, rest."""
    sizes = {"Document.xml": 0, "samples": 0, "shapes": 0, "other": 0}
    with zipfile.ZipFile(path) as z:
        for info in z.infolist():
            name = info.filename
            kind = ("Document.xml" if name == "Document.xml" else "samples" if name.endswith(".npz")
                    else "shapes" if name.endswith((".brp", ".brep")) else "other")
            sizes[kind] += info.compress_size
    return sizes


print(f"{'every':>6} {'children':>8} {'make s':>7} {'save s':>7} {'MB':>7} {'xml MB':>7} {'samples MB':>10} "
      f"{'shapes MB':>9} {'reopen s':>8} {'Time s':>7}")
for every in EVERY:
    doc = FreeCAD.newDocument("TracerLarge")
    torus, plane = demo.make_scenario(doc)
    doc.recompute()
    start = time.perf_counter()
    track = Tracer.makeTrack(doc, faces=[(torus, "Face1"), (plane, "Face1")],
                             fields=[Tracer.Translation(FreeCAD.Vector(*demo.MOTION)), Tracer.Static()],
                             t0=0.0, t1=1.0, frames=FRAMES, tolerance=1e-7, sketch_every=every)
    made = time.perf_counter() - start
    children = len(track.Frames) + len(track.Curves)
    path = os.path.join(OUT, f"large_{every}.FCStd")
    start = time.perf_counter()
    doc.saveAs(path)
    saved = time.perf_counter() - start
    FreeCAD.closeDocument(doc.Name)
    size = os.path.getsize(path)
    parts = entry_sizes(path)
    start = time.perf_counter()
    doc = FreeCAD.openDocument(path)
    reopened = time.perf_counter() - start
    track = doc.getObject("Track")
    samples = Tracer.samples_of(track)
    assert len(samples) == FRAMES, len(samples)
    start = time.perf_counter()
    track.Time = 0.5  # any time without a sketch: evolved on demand
    shown = time.perf_counter() - start
    assert len(track.Shape.Edges) == 2
    FreeCAD.closeDocument(doc.Name)
    mb = 1e-6
    print(f"{every:>6} {children:>8} {made:>7.1f} {saved:>7.2f} {size * mb:>7.2f} {parts['Document.xml'] * mb:>7.2f} "
          f"{parts['samples'] * mb:>10.2f} {parts['shapes'] * mb:>9.2f} {reopened:>8.2f} {shown:>7.2f}", flush=True)
