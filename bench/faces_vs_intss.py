"""Tracer through the Python API against recomputing at every frame, on every case of issue 13's
table (bench/cases.py: bumpy bicubic tori of 8, 16, 32 poles a side with a sphere through
them, the demo's torus/plane, a random bicubic sheet and an offset face with a sphere, the real
faces of issue 12 with a sphere, issue 12's random sheets with a tilted plane), in one run:

- Tracer: CPU time of Tracker(...) (faces to B-splines, fields) plus tr.run(frames=N) (events,
  frames and the lazy Python result included), minimum of TRACER_BENCH_REPEATS runs (default 3);
  the core's phases from res.stats (transition search, boundary search, seeding, evolution);
- IntSS: Part's Surface.intersectSS (GeomAPI_IntSS) of the faces' own surfaces at every frame
  (the moving one translated to that frame outside the timing), and face.section of the faces
  (at 21 and 101 frames; at 1001 only with TRACER_BENCH_SECTION_1001=1, it is slow);

at 21, 101 and 1001 frames over t in [0, 1], CPU time (process time: TBB runs the search on the
machine's cores, and process time counts every thread), and for Tracer also the wall time a
user waits (IntSS runs on one thread: its CPU time is its wall time). Then the
scaling check: the bumpy torus at 8, 16, 32 and 64 poles a side, 21 frames, cost per patch.
Printed as Markdown tables. Run it in freecadcmd from the source tree:

    HOME=build/freecad-home TRACER_RUN=bench/faces_vs_intss.py freecadcmd scripts/fcrun.py

Environment: TRACER_BENCH_ONLY (a substring of the case names), TRACER_BENCH_FRAMES (e.g.
"21,101"), TRACER_BENCH_REPEATS, TRACER_BENCH_SCALING=0 to leave out the scaling check.
"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import cases as C  # noqa: E402

import Tracer  # noqa: E402

REPEATS = int(os.environ.get("TRACER_BENCH_REPEATS", "3"))
FRAMES = [int(x) for x in os.environ.get("TRACER_BENCH_FRAMES", "21,101,1001").split(",")]
ONLY = os.environ.get("TRACER_BENCH_ONLY", "")
SECTION_1001 = os.environ.get("TRACER_BENCH_SECTION_1001", "0") == "1"
SCALING = os.environ.get("TRACER_BENCH_SCALING", "1") != "0"


def cpu(fn):
    start = time.process_time()
    out = fn()
    return time.process_time() - start, out


def tracer_run(case, frames):
    """(CPU seconds of Tracker(...) + run, wall seconds of the same, the fastest run's result):
    the minimum of each over the runs."""
    best, best_wall, result = float("inf"), float("inf"), None
    for _ in range(REPEATS):
        def go():
            fa, fb = case.fields()
            tr = Tracer.Tracker(case.face_a, case.tool_face, fieldA=fa, fieldB=fb, t0=0.0, t1=1.0, tolerance=1e-7)
            return tr.run(frames=frames)
        start = time.perf_counter()
        seconds, res = cpu(go)
        best_wall = min(best_wall, time.perf_counter() - start)
        if seconds < best:
            best, result = seconds, res
    return best, best_wall, result


def every_frame(case, times, intersect):
    """CPU seconds of intersect(a, b) on the frame's (a, b) at each time (made outside the
    timing): Surface.intersectSS of the surfaces, or face.section of the faces."""
    total = 0.0
    for t in times:
        a, b = case.frame_surfaces(t) if intersect == "intss" else case.frame_faces(t)
        total += cpu(lambda: a.intersectSS(b) if intersect == "intss" else a.section(b))[0]
    return total


def main():
    print(f"Tracer vs IntSS at every frame: CPU seconds (and Tracer's wall), Tracer minimum of {REPEATS} runs, "
          f"tolerance 1e-7")
    rows = []
    for name, build in C.all_cases():
        if ONLY and ONLY not in name:
            continue
        case = build()
        for frames in FRAMES:
            seconds, wall, res = tracer_run(case, frames)
            times = res.times
            ref = every_frame(case, times, "intss")
            sec = every_frame(case, times, "section") if (frames <= 101 or SECTION_1001) else float("nan")
            st = res.stats
            rows.append(dict(name=name, frames=frames, tracer=seconds, wall=wall, core=res.core_cpu_seconds, intss=ref,
                             section=sec,
                             search=st["search_seconds"], boundary=st["boundary_seconds"], seed=st["seed_seconds"],
                             evolve=st["evolve_seconds"], events=len(res.events), fallbacks=st["fallbacks"]))
            r = rows[-1]
            print(f"  {name}, {frames} frames: Tracer {seconds:.3f} s CPU, {wall:.3f} s wall, IntSS {ref:.3f} s, "
                  f"ratio {ref / seconds:.2f} (CPU), {ref / wall:.2f} (wall)", flush=True)
    print()
    print("| case | frames | Tracer (Python API) s CPU | wall | IntSS s | IntSS / Tracer CPU | wall "
          "| section / Tracer CPU | core: search, boundary, seed, evolve s | events |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        sec = "" if r["section"] != r["section"] else f"{r['section'] / r['tracer']:.2f}"
        print(f"| {r['name']} | {r['frames']} | {r['tracer']:.3f} | {r['wall']:.3f} | {r['intss']:.3f} "
              f"| {r['intss'] / r['tracer']:.2f} | {r['intss'] / r['wall']:.2f} "
              f"| {sec} | {r['search']:.3f}, {r['boundary']:.3f}, {r['seed']:.3f}, {r['evolve']:.3f} | {r['events']} |")
    if not SCALING:
        return
    print()
    print("Scaling: bumpy torus, sphere r 0.7 through it, 21 frames")
    print()
    print("| poles a side | patches | Tracer s | transition search s | search per patch ms | IntSS s |")
    print("|---|---|---|---|---|---|")
    for n in (8, 16, 32, 64):
        case = C.bumpy_torus_case(n)
        seconds, _, res = tracer_run(case, 21)
        ref = every_frame(case, res.times, "intss")
        search = res.stats["search_seconds"]
        print(f"| {n} | {n * n} | {seconds:.3f} | {search:.3f} | {1e3 * search / (n * n):.3f} | {ref:.3f} |", flush=True)


main()
