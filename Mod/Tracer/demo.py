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
    """Tracks the scenario, prints the loop count per frame, writes the document and JSON.

    Returns (document path, TrackResult)."""
    import FreeCAD
    import Tracer

    os.makedirs(out_dir, exist_ok=True)
    doc = FreeCAD.newDocument("TracerDemo")
    torus, plane = make_scenario(doc)
    tracker = Tracer.Tracker(torus.Shape.Faces[0], plane.Shape.Faces[0],
                             fieldA=Tracer.Translation(FreeCAD.Vector(*MOTION)),
                             fieldB=Tracer.Static(), t0=t0, t1=t1, tolerance=tolerance)
    log(f"Tracer demo: torus through plane, t in [{t0:g}, {t1:g}], {frames} frames, tolerance {tolerance:g}")
    start = _time.process_time()
    res = tracker.run(frames=frames, progress=lambda done, total, t: log(f"  frame {done}/{total}") if done % 10 == 0 else None)
    cpu = _time.process_time() - start
    worst = 0.0
    group = doc.addObject("App::DocumentObjectGroup", "Frames")
    for i, f in enumerate(res.frames):
        dev = max((max(torus_distance(p, f.sample_time), abs(p.z)) for l in f.loops for p in l.points), default=0.0)
        worst = max(worst, dev)
        log(f"  t={f.time:.4f}  loops={len(f.loops)}  (exact {exact_loop_count(f.time) if exact_loop_count(f.time) is not None else 'event: shown just after'})  "
            f"samples={sum(len(l) for l in f.loops)}  max deviation {dev:.2e}")
        if f.loops:
            feature = doc.addObject("Part::Feature", f"Curves{i:03d}")
            feature.Label = f"Curves t={f.time:.4f}"
            feature.Shape = res.shape(i)
            group.addObject(feature)
    path = os.path.join(out_dir, "TracerDemo.FCStd")
    log("events (exact times in brackets):")
    for e in res.events:
        exact = min(EXACT_EVENTS, key=lambda x: abs(x[0] - e.time))
        log(f"  {e.kind:<11} t={e.time:.12f}  [{exact[1]} at {exact[0]}]  at ({e.point.x:+.6f}, "
            f"{e.point.y:+.6f}, {e.point.z:+.6f})  uv_a=({e.uv_a[0]:.6f}, {e.uv_a[1]:.6f})")
    doc.saveAs(path)
    res.to_json(os.path.join(out_dir, "TracerDemo.json"))
    plot = plot_timeline(res, os.path.join(out_dir, "TracerDemo_timeline.png"), exact=exact_loop_count)
    log(f"wrote {plot}")
    log(f"tracking CPU {cpu * 1e3 / len(res.frames):.3f} ms per frame; worst sample deviation {worst:.2e}")
    log(f"wrote {path}")
    return path, res
