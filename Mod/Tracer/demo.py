"""The bundled demo: the torus-through-plane scenario, tracked and written to a document.

Scenario (exact answers known): a torus R = 2, r = 0.7, centre (0,0,2), axis tilted 30
degrees about x, translated by (0,0,-4) over t in [0,1] through the static square plane z = 0.
The height of the torus's critical points gives the events at t = 0.075 (create), 0.425
(split), 0.575 (merge) and 0.925 (annihilate).
"""

import math
import os
import time as _time

TORUS_CENTRE = (0.0, 0.0, 2.0)
TORUS_AXIS = (0.0, -0.5, math.sqrt(3) / 2)
TORUS_R, TORUS_r = 2.0, 0.7
MOTION = (0.0, 0.0, -4.0)


def exact_loop_count(t):
    """Loops of the scenario at time t; None at an event's very time, where it is degenerate."""
    if any(abs(t - e) < 1e-9 for e in (0.075, 0.425, 0.575, 0.925)):
        return None
    if t < 0.075 or t > 0.925:
        return 0
    if 0.425 < t < 0.575:
        return 2
    return 1


def torus_distance(p, t):
    """Distance of point p from the exact torus at time t."""
    c = (TORUS_CENTRE[0] + t * MOTION[0], TORUS_CENTRE[1] + t * MOTION[1], TORUS_CENTRE[2] + t * MOTION[2])
    q = (p[0] - c[0], p[1] - c[1], p[2] - c[2])
    h = sum(a * b for a, b in zip(q, TORUS_AXIS))
    rho = math.sqrt(max(0.0, sum(x * x for x in q) - h * h))
    return abs(math.hypot(rho - TORUS_R, h) - TORUS_r)


def plot_timeline(res, path, exact=None):
    """Loop count over time (and the exact count, if given), with the events marked; PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times = res.times
    fig, ax = plt.subplots(figsize=(7, 3), dpi=100)
    ax.step(times, res.loop_counts(), where="post", label="tracked loops", linewidth=2)
    if exact is not None:
        ax.plot(times, [exact(t) if exact(t) is not None else float("nan") for t in times], "k:", label="exact")
    for e in res.events:
        ax.axvline(e.time, color="r", alpha=0.5)
        ax.annotate(e.kind, (e.time, 0.1), rotation=90, fontsize=8, color="r")
    from matplotlib.ticker import MaxNLocator

    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    counts = res.loop_counts()
    ax.set_ylim(-0.3, max(counts or [0]) + 1.0)  # whole loop counts, 0 always in view
    ax.set_xlabel("time t")
    ax.set_ylabel("loops")
    ax.set_title("Tracer: loops over time")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def make_scenario(doc):
    """Adds the torus and the plane to `doc`; returns (torus_obj, plane_obj)."""
    import FreeCAD
    import Part

    torus = doc.addObject("Part::Feature", "Torus")
    torus.Shape = Part.makeTorus(TORUS_R, TORUS_r, FreeCAD.Vector(*TORUS_CENTRE), FreeCAD.Vector(*TORUS_AXIS))
    plane = doc.addObject("Part::Feature", "Plane")
    plane.Shape = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0))
    return torus, plane


EXACT_EVENTS = [(0.075, "create"), (0.425, "split"), (0.575, "merge"), (0.925, "annihilate")]


def run(out_dir, t0=0.0, t1=1.0, frames=41, tolerance=1e-7, log=print):
    """Tracks the scenario: prints the loop count of every frame beside the exact one and the
    event table; writes TracerDemo.FCStd (scenario, Track with its frame sketches, 3D curves and
    event sheet), TracerDemo.json (all samples) and TracerDemo_timeline.png into out_dir.

    Returns (document path, TrackResult)."""
    import shutil

    import FreeCAD
    import Tracer

    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "TracerDemo.FCStd")
    doc = FreeCAD.newDocument("TracerDemo")
    torus, plane = make_scenario(doc)
    doc.saveAs(path)  # first, so that the Track's timeline plot lands beside the document
    motion = Tracer.Translation(FreeCAD.Vector(*MOTION))
    log(f"Tracer demo: torus through plane, t in [{t0:g}, {t1:g}], {frames} frames, tolerance {tolerance:g}")

    # The macro API: samples of every frame, checked against the exact torus and plane.
    tracker = Tracer.Tracker(torus.Shape.Faces[0], plane.Shape.Faces[0], fieldA=motion,
                             fieldB=Tracer.Static(), t0=t0, t1=t1, tolerance=tolerance)
    start = _time.process_time()
    res = tracker.run(frames=frames)
    cpu = _time.process_time() - start
    worst = 0.0
    for f in res.frames:
        dev = max((max(torus_distance(p, f.sample_time), abs(p.z)) for l in f.loops for p in l.points), default=0.0)
        worst = max(worst, dev)
        exact = exact_loop_count(f.time)
        log(f"  t={f.time:.4f}  loops={len(f.loops)}  (exact {exact if exact is not None else 'event: shown just after'})  "
            f"samples={sum(len(l) for l in f.loops)}  max deviation {dev:.2e}")
    log("events (exact times in brackets):")
    for e in res.events:
        exact = min(EXACT_EVENTS, key=lambda x: abs(x[0] - e.time))
        log(f"  {e.kind:<11} t={e.time:.12f}  [{exact[1]} at {exact[0]}]  at ({e.point.x:+.6f}, "
            f"{e.point.y:+.6f}, {e.point.z:+.6f})  uv_a=({e.uv_a[0]:.6f}, {e.uv_a[1]:.6f})")
    log(f"tracking CPU {cpu * 1e3 / len(res.frames):.3f} ms per frame; worst sample deviation {worst:.2e}")
    res.to_json(os.path.join(out_dir, "TracerDemo.json"))

    # The document: the same run as a parametric Track (the workbench's Track command).
    track = Tracer.makeTrack(doc, faces=[(torus, "Face1"), (plane, "Face1")], fields=[motion, Tracer.Static()],
                             t0=t0, t1=t1, frames=frames, tolerance=tolerance)
    doc.save()
    timeline = os.path.join(out_dir, "TracerDemo_timeline.png")
    if track.Timeline and os.path.exists(track.Timeline) and os.path.abspath(track.Timeline) != timeline:
        shutil.copyfile(track.Timeline, timeline)
    log(f"wrote {path} ({len(track.Frames)} frame sketches, event sheet '{track.EventSheet.Label}')")
    log(f"wrote {timeline}")
    return path, res
