"""Benchmark of the Python API on the demo's torus-through-plane scenario, in one run:

- the C++ run (timed inside the binding: res.core_cpu_seconds) and the whole Tracker.run
  through Python (minimum of 5 runs), so the share of making the Python result; and the first
  of those runs alone, whose result's pages are new to the process (a later run reuses those of
  a freed result: the module keeps glibc from giving them back at once, see module.cpp);
- touching every frame's loops afterwards: the points as arrays (loop.array), the (u, v) arrays
  of both faces (loop.uv_a_array, uv_b_array: the core locates each sample on the face's own
  surface), the FreeCAD.Vector and tuple lists made from them, and to_json;
- GeomAPI_IntSS at every frame (Part's Surface.intersectSS on the torus translated to that
  frame, against the plane): on the analytic surfaces (Part.Toroid x Part.Plane, the path OCCT
  has for them), on their B-spline forms (what Tracer tracks; as bench/track_vs_intss does in
  C++), and Part's face.section (the analytic faces, with the BRep built);

at 301 frames over t in [0.1, 0.4] and 1001 frames over [0, 1]. CPU times (process time, every
thread's; Tracker.run's wall time too, the references run on one thread;
NumPy is imported before them, as the first array of a session would), printed as Markdown
tables with the ratios IntSS / tracking per frame. Run it in freecadcmd against the built
workbench, from the source tree:

    HOME=build/freecad-home TRACER_RUN=bench/python_api.py freecadcmd scripts/fcrun.py

Environment: TRACER_BENCH_REPEATS (default 5) runs of Tracker.run per case;
TRACER_BENCH_SECTION=0 leaves out face.section (the slowest reference).
"""

import math
import os
import time

import FreeCAD
import Part

import Tracer

V = FreeCAD.Vector
REPEATS = int(os.environ.get("TRACER_BENCH_REPEATS", "5"))
SECTION = os.environ.get("TRACER_BENCH_SECTION", "1") != "0"
CASES = ((0.10, 0.40, 301), (0.0, 1.0, 1001))
MOTION = V(0, 0, -4)


def cpu(fn):
    start = time.process_time()
    out = fn()
    return time.process_time() - start, out


def every_loop(res):
    return [l for f in res.frames for l in f.loops]


def touch(res, *names):
    """CPU seconds to ask every loop of every frame for the attributes `names`."""

    def run():
        for f in res.frames:
            for loop in f.loops:
                for name in names:
                    getattr(loop, name)

    return cpu(run)[0]


def intss_every_frame(surface_a, surface_b, times):
    """CPU seconds of Surface.intersectSS at each time (the translated copies made outside the
    timing)."""
    seconds = 0.0
    for t in times:
        moved = surface_a.copy()
        moved.translate(MOTION * t)
        seconds += cpu(lambda: moved.intersectSS(surface_b))[0]
    return seconds


def section_every_frame(face_a, face_b, times):
    seconds = 0.0
    for t in times:
        moved = face_a.translated(MOTION * t)
        seconds += cpu(lambda: moved.section(face_b))[0]
    return seconds


def main():
    # The first array of a session imports NumPy (pybind11 does, on first use): once, outside
    # the timings below.
    numpy_import = cpu(lambda: __import__("numpy"))[0]
    torus = Part.makeTorus(2, 0.7, V(0, 0, 2), V(0, -0.5, math.sqrt(3) / 2)).Faces[0]
    plane = Part.makePlane(8, 8, V(-4, -4, 0)).Faces[0]
    torus_nurbs, plane_nurbs = torus.toNurbs().Faces[0], plane.toNurbs().Faces[0]
    print(f"Tracer Python API benchmark: torus through plane, tolerance 1e-7, CPU time, "
          f"Tracker.run minimum of {REPEATS}; FreeCAD {'.'.join(FreeCAD.Version()[:3])}; "
          f"importing NumPy first took {numpy_import * 1e3:.0f} ms")
    rows = []
    for t0, t1, frames in CASES:
        build, tracker = cpu(lambda: Tracer.Tracker(torus, plane, fieldA=Tracer.Translation(MOTION),
                                                    fieldB=Tracer.Static(), t0=t0, t1=t1, tolerance=1e-7))
        run, res, first, wall = float("inf"), None, None, float("inf")
        for _ in range(REPEATS):  # keeps the fastest run's result
            start = time.perf_counter()
            seconds, out = cpu(lambda: tracker.run(frames=frames))
            wall = min(wall, time.perf_counter() - start)
            if first is None:
                first = seconds
            if seconds < run:
                run, res = seconds, out
            del out
        core = res.core_cpu_seconds
        # On the fastest run's result: arrays first, then the lists made from them.
        points_arrays = touch(res, "array")
        uv_arrays = touch(res, "uv_a_array", "uv_b_array")
        lists = touch(res, "points", "uv_a", "uv_b")
        # On an untouched result: every list at once (arrays made on the way), then to_json.
        all_lists = touch(tracker.run(frames=frames), "points", "uv_a", "uv_b")
        out = os.path.join(os.environ.get("TMPDIR", "/tmp"), "tracer_bench_python_api.json")
        untouched = tracker.run(frames=frames)
        to_json = cpu(lambda: untouched.to_json(out))[0]
        loops = every_loop(res)
        samples = sum(len(l) for l in loops)
        times = res.times
        intss = intss_every_frame(torus.Surface, plane.Surface, times)
        intss_nurbs = intss_every_frame(torus_nurbs.Surface, plane_nurbs.Surface, times)
        section = section_every_frame(torus, plane, times) if SECTION else float("nan")
        rows.append(dict(t0=t0, t1=t1, frames=frames, samples=samples, loops=len(loops), build=build, core=core,
                         run=run, first=first, wall=wall, points_arrays=points_arrays, uv_arrays=uv_arrays, lists=lists,
                         all_lists=all_lists, to_json=to_json, intss=intss, intss_nurbs=intss_nurbs,
                         section=section))
        print(f"  [{t0:g}, {t1:g}] {frames} frames done: {len(loops)} loops, {samples} samples")

    ms = 1e3
    print()
    print("| | " + " | ".join(f"{r['frames']} frames [{r['t0']:g}, {r['t1']:g}]" for r in rows) + " |")
    print("|---|" + "---|" * len(rows))

    def line(label, value):
        print(f"| {label} | " + " | ".join(value(r) for r in rows) + " |")

    def total(key):
        return lambda r: f"{r[key] * ms:.1f} ms ({r[key] / r['frames'] * ms:.3f} per frame)"

    line("loops, samples", lambda r: f"{r['loops']}, {r['samples']}")
    line("Tracer.Tracker(...) (faces to B-splines, fields)", lambda r: f"{r['build'] * ms:.1f} ms")
    line("C++ run (`res.core_cpu_seconds`)", total("core"))
    line("`tr.run` through Python", total("run"))
    line("`tr.run`, the tracker's first run (its memory new to the process)", total("first"))
    line("`tr.run`, wall time (minimum)", total("wall"))
    line("of it making the Python result", lambda r: f"{(r['run'] - r['core']) * ms:.2f} ms "
         f"({(r['run'] - r['core']) / r['run']:.1%})")
    line("then every loop's `array`", total("points_arrays"))
    line("then every `uv_a_array`, `uv_b_array` (faces' own (u, v))", total("uv_arrays"))
    line("then every `points`, `uv_a`, `uv_b` (from the arrays)", total("lists"))
    line("every `points`, `uv_a`, `uv_b` on an untouched result", total("all_lists"))
    line("`res.to_json` on an untouched result", total("to_json"))
    line("IntSS, analytic Toroid x Plane", total("intss"))
    line("IntSS, their B-spline forms", total("intss_nurbs"))
    line("`face.section` (analytic faces)", total("section"))
    print()
    print("Ratios, IntSS (or section) per frame / Tracer per frame:")
    print()
    print("| Tracer through Python | reference | " + " | ".join(f"{r['frames']} frames" for r in rows) + " |")
    print("|---|---|" + "---|" * len(rows))
    tracer_sides = (("`tr.run`", lambda r: r["run"]),
                    ("`tr.run`, first run", lambda r: r["first"]),
                    ("`tr.run`, wall", lambda r: r["wall"]),
                    ("`tr.run` + every `array`", lambda r: r["run"] + r["points_arrays"]),
                    ("`tr.run` + every list", lambda r: r["run"] + r["all_lists"]))
    references = (("IntSS analytic", "intss"), ("IntSS B-spline", "intss_nurbs"), ("section", "section"))
    for name, side in tracer_sides:
        for ref, key in references:
            print(f"| {name} | {ref} | " + " | ".join(f"{r[key] / side(r):.0f}" for r in rows) + " |")


main()
