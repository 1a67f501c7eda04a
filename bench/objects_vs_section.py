"""Benchmark of whole objects: a filleted box (26 faces: 6 planes, 12 cylinders, 8 sphere
corners) against a sphere moving through it on a diagonal, 101 frames over t in [0, 1], in one
run:

- Tracer through the Python API: making the tracker (every face converted, culling), tr.run
  (the C++ run, all pairs: res.core_cpu_seconds), and the frames' wires (every wire's points
  array) afterwards;
- Part's shape.section (the box against the sphere moved to that frame, BRepAlgoAPI_Section)
  at every frame, with its wires sorted by Part.sortEdges;

CPU times (process time, every thread) and wall times, minimum of TRACER_BENCH_REPEATS runs
(default 3) for Tracer, printed as a Markdown table with the ratio section / Tracer, and the
frames whose wire count differs (with whether the section's wires are closed there). Run it in
freecadcmd against the built workbench, from the source tree:

    HOME=build/freecad-home TRACER_RUN=bench/objects_vs_section.py freecadcmd scripts/fcrun.py
"""

import os
import time

import FreeCAD
import Part

import Tracer

V = FreeCAD.Vector
REPEATS = int(os.environ.get("TRACER_BENCH_REPEATS", "3"))
FRAMES = 101
START, MOTION, RADIUS = V(-0.9, -0.6, -0.5), V(3.6, 3.3, 3.1), 0.8


def timed(fn):
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return time.process_time() - cpu, time.perf_counter() - wall, out


def main():
    box = Part.makeBox(2, 2, 2)
    fbox = box.makeFillet(0.3, box.Edges)
    sphere = Part.makeSphere(RADIUS, START, V(0.3, -0.5, 0.8))
    print(f"filleted box: {len(fbox.Faces)} faces; sphere radius {RADIUS} from {tuple(START)} by {tuple(MOTION)}")

    best = None
    for _ in range(REPEATS):
        make_cpu, make_wall, tr = timed(lambda: Tracer.Tracker(
            sphere, fbox, fieldA=Tracer.Translation(MOTION), t0=0.0, t1=1.0, tolerance=1e-7))
        run_cpu, run_wall, res = timed(lambda: tr.run(frames=FRAMES))
        wires_cpu, wires_wall, _ = timed(lambda: [w.array for f in res.frames for w in f.wires])
        row = (make_cpu + run_cpu + wires_cpu, make_wall + run_wall + wires_wall, make_cpu, run_cpu,
               res.core_cpu_seconds, wires_cpu, res)
        if best is None or row[0] < best[0]:
            best = row
    total_cpu, total_wall, make_cpu, run_cpu, core_cpu, wires_cpu, res = best

    sec_cpu = sec_wall = 0.0
    differ = []
    for f in res.frames:
        moved = sphere.translated(MOTION * f.time)
        c, w, sec = timed(lambda: moved.section(fbox))
        c2, w2, groups = timed(lambda: Part.sortEdges(sec.Edges) if sec.Edges else [])
        sec_cpu += c + c2
        sec_wall += w + w2
        if len(groups) != f.wire_count:
            closed = []
            for g in groups:
                try:
                    closed.append(Part.Wire(g).isClosed())
                except Part.OCCError:
                    closed.append(False)
            differ.append((round(f.time, 3), f.wire_count, len(groups), closed))

    print(f"\n{len(res.pairs)} of {res.stats['pairs']} face pairs tracked; first contact "
          f"t = {res.first_contact:.12g}; contact intervals {[(round(c.begin, 9), round(c.end, 9)) for c in res.contact_intervals]}")
    print(f"unverified frames {res.stats['unverified_frames']}, pair fallbacks {res.stats['fallbacks']}\n")
    print(f"| {FRAMES} frames | CPU s | wall s | per frame (CPU ms) |")
    print("|---|---|---|---|")
    print(f"| Tracer: make the tracker (faces converted, culling) | {make_cpu:.3f} | | |")
    print(f"| Tracer: `tr.run` (C++ run {core_cpu:.3f} s CPU) | {run_cpu:.3f} | | |")
    print(f"| Tracer: every wire's points array | {wires_cpu:.3f} | | |")
    print(f"| Tracer, whole | {total_cpu:.3f} | {total_wall:.3f} | {1e3 * total_cpu / FRAMES:.2f} |")
    print(f"| `shape.section` + `Part.sortEdges` at every frame | {sec_cpu:.3f} | {sec_wall:.3f} | "
          f"{1e3 * sec_cpu / FRAMES:.2f} |")
    print(f"\nratio section / Tracer: CPU {sec_cpu / total_cpu:.2f}, wall {sec_wall / total_wall:.2f}")
    print(f"frames whose wire counts differ (time, Tracer, section, section wires closed): {len(differ)}")
    for d in differ:
        print("  ", d)


main()
