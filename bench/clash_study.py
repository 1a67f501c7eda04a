"""Benchmark of the clash study: N copies of the example crank-slider (Tracer/examples/
mechanism.py, 14 parts each, side by side) at 101 frames over t in [0, 1], in one run:

- Tracer.ClashStudy: making the study (faces converted, the parts' swept boxes culled per slab
  by a bounding volume hierarchy, permanent contacts, separation certificates) and run(frames=101)
  (the near pairs tracked in parallel);
- the sampled approach of digital mock-up tools: at each of the 101 frames every pair of parts
  whose bounding boxes meet at that frame checked by `shapeA.section(shapeB)`
  (mechanism.sampled_check);

CPU times (process time, every thread) and wall times, the study's best of TRACER_BENCH_REPEATS
runs (default 3), one sampled run, printed as a Markdown table with the ratio sampled / study,
the study's pair counts (all, near, tracked, permanent, proven apart) to show that its cost
follows the pairs that come near, not N^2, and the contacts the study has that the sampled
check misses (they fall between two of its frames). Run it in freecadcmd against the built
workbench, from the source tree:

    HOME=build/freecad-home TRACER_RUN=bench/clash_study.py freecadcmd scripts/fcrun.py
    TRACER_BENCH_COPIES=5,10 ...   # the copies to run (default 5,10,20,40)
"""

import os
import sys
import time

import Tracer

sys.path.insert(0, os.path.join(os.path.dirname(Tracer.__file__), "examples"))
import mechanism  # noqa: E402

REPEATS = int(os.environ.get("TRACER_BENCH_REPEATS", "3"))
COPIES = [int(c) for c in os.environ.get("TRACER_BENCH_COPIES", "5,10,20,40").split(",")]
FRAMES = 101


def timed(fn):
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return time.process_time() - cpu, time.perf_counter() - wall, out


def study_run(parts):
    study = Tracer.ClashStudy(parts)
    return study.run(frames=FRAMES)


def main():
    times = [i / (FRAMES - 1) for i in range(FRAMES)]
    rows = []
    for n in COPIES:
        parts = mechanism.build(copies=n)
        best = None
        for _ in range(REPEATS):
            cpu, wall, res = timed(lambda: study_run(parts))
            if best is None or cpu < best[0]:
                best = (cpu, wall, res)
        cpu, wall, res = best
        s_cpu, s_wall, hits = timed(lambda: mechanism.sampled_check(parts, times))
        table = {r.parts: r for r in res.clashes}
        missed = [table[p] for p in table if p not in hits]
        extra = [p for p in hits if p not in table]  # the sampled check seeing what the table has not
        rows.append((n, len(parts), res, cpu, wall, s_cpu, s_wall, missed, extra))
        s = res.stats
        print(f"N={n}: {len(parts)} parts, study {cpu:.2f} s CPU ({wall:.2f} s wall), sampled {s_cpu:.2f} s CPU "
              f"({s_wall:.2f} s wall), ratio {s_cpu / cpu:.1f}; near {s['near']}, tracked {s['tracked']}, "
              f"permanent {s['permanent']}, proven {s['proven']}", flush=True)

    print(f"\n| copies | parts | pairs | near | tracked | permanent | proven apart | box tests | "
          f"study CPU s (wall) | sampled CPU s (wall) | sampled / study | clashes | missed by sampled |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n, parts, res, cpu, wall, s_cpu, s_wall, missed, extra in rows:
        s = res.stats
        print(f"| {n} | {parts} | {s['pairs']} | {s['near']} | {s['tracked']} | {s['permanent']} | {s['proven']} | "
              f"{s['box_tests']} | {cpu:.2f} ({wall:.2f}) | {s_cpu:.2f} ({s_wall:.2f}) | {s_cpu / cpu:.1f} | "
              f"{len(res.clashes)} | {len(missed)} |")
    n, parts, res, *_ = rows[0]
    s = res.stats
    print(f"\nphases of the study at N={n} (wall s): boxes {s['box_seconds']:.4f}, culling {s['cull_seconds']:.4f}, "
          f"permanent contacts {s['permanent_seconds']:.3f}, certificates {s['prove_seconds']:.3f} "
          f"({s['distance_checks']} distances), tracking {s['track_seconds']:.3f}; C++ run "
          f"{res.core_cpu_seconds:.3f} s CPU")
    for n, parts, res, cpu, wall, s_cpu, s_wall, missed, extra in rows:
        print(f"\nN={n}: contacts between frames, missed by the sampled check at {FRAMES} frames:")
        for r in missed:
            iv = ", ".join(f"[{b:.9f}, {e:.9f}]" for b, e in r.intervals)
            print(f"  {r.names[0]} / {r.names[1]}: {iv} (length {sum(e - b for b, e in r.intervals):.6f})")
        if extra:
            print(f"  sampled contacts not in the table: {extra}")


main()
