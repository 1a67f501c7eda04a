"""Runs many fuzz scenarios and writes the summary table; run inside freecadcmd:

    HOME=build/freecad-home TRACER_RUN=tests/fuzz/run_fuzz.py \\
    TRACER_FUZZ_SEEDS=50 TRACER_FUZZ_OUT=bench/fuzz_table.md freecadcmd scripts/fcrun.py

Environment:
  TRACER_FUZZ_SEEDS     N (seeds 0..N-1 of every family) or A:B (seeds A..B-1); default 5
                        (the slow growing_sphere family runs every 5th seed: SEED_STRIDE)
  TRACER_FUZZ_FAMILIES  comma-separated families (default: all; see families.FAMILIES)
  TRACER_FUZZ_PROFILE   'full' (41 frames, default) or 'ci'
  TRACER_FUZZ_OUT       the markdown summary (default fuzz_table.md); the per-scenario results
                        go beside it as <name>.json (failed scenarios in full: exception,
                        wrong frames, deviations, stats, the scenario's parameters; passed ones
                        in short)
  TRACER_FUZZ_TIMEOUT   wall seconds allowed to one scenario (default 180): a worker stuck
                        longer is stopped and the scenario recorded as a 'Timeout'
  TRACER_FUZZ_JOBS      worker processes (default 1; the machine has 2 cores)
  TRACER_FUZZ_TASKS     a file of 'family seed' lines to run instead of SEEDS x FAMILIES
  TRACER_FUZZ_ONLY      family:seed -- run that one scenario here and print its result (JSON)
  TRACER_FUZZ_REPORT    path of a results JSON written by a run: rewrite its markdown
                        (TRACER_FUZZ_OUT) from it, without running anything

Scenarios run in worker freecadcmd processes (this file again, with TRACER_FUZZ_WORKER set),
so a crash or a hang in the C++ core costs one scenario, not the run: a crashed worker's
scenario is recorded as a 'Crash' (with the exit status) and a new worker goes on with the
next one.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from fuzz import harness  # noqa: E402


def _seeds():
    s = os.environ.get("TRACER_FUZZ_SEEDS", "5")
    if ":" in s:
        a, b = s.split(":")
        return list(range(int(a), int(b)))
    return list(range(int(s)))


def _families():
    f = os.environ.get("TRACER_FUZZ_FAMILIES", "").strip()
    if not f:
        return list(harness.FAMILIES)
    fams = [x.strip() for x in f.split(",") if x.strip()]
    unknown = [x for x in fams if x not in harness.FAMILIES]
    if unknown:
        sys.exit(f"unknown families: {', '.join(unknown)}; known: {', '.join(harness.FAMILIES)}")
    return fams


def worker(task_path, out_path, profile):
    """Runs the tasks (one 'family seed' a line) and appends to out_path, per scenario, a
    'begin' line and then the result as one JSON line."""
    with open(task_path) as f:
        tasks = [line.split() for line in f if line.strip()]
    with open(out_path, "a") as out:
        for family, seed in tasks:
            out.write(json.dumps({"begin": [family, int(seed)], "wall": time.time()}) + "\n")
            out.flush()
            r = harness.run(family, int(seed), profile)
            out.write(json.dumps(r) + "\n")
            out.flush()


def _freecadcmd():
    return shutil.which("freecadcmd") or "freecadcmd"


def _failure_record(family, seed, profile, kind, message):
    return {"name": f"{family}_seed{seed}", "family": family, "seed": seed, "profile": profile,
            "objects": family in harness.OBJECT_FAMILIES,
            "exception": {"type": kind, "message": message}, "passed": False, "n_wrong": 0,
            "wrong_frames": [], "worst_dev": 0.0, "cpu_tracker": 0.0, "cpu_truth": 0.0,
            "fallbacks": None, "frames": 0, "checked_frames": 0}


class Worker:
    def __init__(self, tasks, profile, tmp, index):
        self.tasks = list(tasks)
        self.profile = profile
        self.tmp = tmp
        self.spawns = 0
        self.read = 0
        self.current = None
        self.begin = None
        self.results = []
        self.proc = None
        self.index = index
        self._spawn()

    def _spawn(self):
        # A fresh task and output file per process, so what a stopped worker wrote stays on disk.
        self.spawns += 1
        self.task_path = os.path.join(self.tmp, f"tasks{self.index}_{self.spawns}.txt")
        self.out_path = os.path.join(self.tmp, f"out{self.index}_{self.spawns}.jsonl")
        with open(self.task_path, "w") as f:
            f.write("".join(f"{fam} {seed}\n" for fam, seed in self.tasks))
        open(self.out_path, "w").close()
        self.read = 0
        env = dict(os.environ, TRACER_RUN=os.path.abspath(__file__), TRACER_FUZZ_WORKER=self.task_path,
                   TRACER_FUZZ_WORKER_OUT=self.out_path)
        env.pop("TRACER_FUZZ_ONLY", None)
        self.log = open(self.out_path + ".log", "a")
        fcrun = os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts", "fcrun.py")
        self.proc = subprocess.Popen([_freecadcmd(), fcrun], env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self.begin = time.time()
        self.current = None

    def poll(self, timeout):
        """Reads new results; handles a finished, crashed or stuck worker. True when done."""
        with open(self.out_path) as f:
            lines = f.read().splitlines()
        complete = lines[self.read:]
        # keep a possibly half-written last line for later
        for line in complete:
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                break
            self.read += 1
            if "begin" in rec:
                self.current = tuple(rec["begin"])
                self.begin = time.time()
            else:
                self.results.append(rec)
                self.tasks.pop(0)
                self.current = None
                print(f"[{len(self.results)}] {rec['name']}: {'pass' if rec.get('passed') else 'FAIL'} "
                      f"cpu {rec.get('cpu_tracker', 0):.2f}s", flush=True)
        code = self.proc.poll()
        stuck = self.current is not None and time.time() - self.begin > timeout
        if code is None and not stuck:
            return False
        if code is None and stuck:
            os.killpg(self.proc.pid, 9)
            self.proc.wait()
        if self.tasks:
            fam, seed = self.tasks.pop(0)
            if stuck:
                rec = _failure_record(fam, seed, self.profile, "Timeout", f"no result within {timeout:.0f} s (wall)")
            else:
                rec = _failure_record(fam, seed, self.profile, "Crash", f"worker exited with status {code}")
            self.results.append(rec)
            print(f"[{len(self.results)}] {fam}_seed{seed}: {rec['exception']['type']}", flush=True)
            if self.tasks:
                self._spawn()
                return False
        return True


def supervise():
    profile = os.environ.get("TRACER_FUZZ_PROFILE", "full")
    out_md = os.environ.get("TRACER_FUZZ_OUT", "fuzz_table.md")
    timeout = float(os.environ.get("TRACER_FUZZ_TIMEOUT", "180"))
    jobs = max(1, int(os.environ.get("TRACER_FUZZ_JOBS", "1")))
    seeds, families = _seeds(), _families()
    # every family early on; slow families at a stride of the seeds (harness.SEED_STRIDE)
    tasks = [(fam, seed) for seed in seeds for fam in families if seed in harness.family_seeds(fam, [seed])]
    if os.environ.get("TRACER_FUZZ_TASKS"):  # an explicit list instead: 'family seed' a line
        with open(os.environ["TRACER_FUZZ_TASKS"]) as f:
            tasks = [(a, int(b)) for a, b in (line.split() for line in f if line.strip())]
    t_start = time.time()
    tmp = tempfile.mkdtemp(prefix="tracer_fuzz_")
    chunks = [tasks[k::jobs] for k in range(jobs)]
    every = [Worker(c, profile, tmp, k) for k, c in enumerate(chunks) if c]
    workers = list(every)
    written, last = 0, time.time()

    def collected():
        return sorted((r for w in every for r in w.results),
                      key=lambda r: (harness.FAMILIES.index(r["family"]), r["seed"]))

    while workers:
        time.sleep(0.5)
        workers = [w for w in workers if not w.poll(timeout)]
        n = sum(len(w.results) for w in every)
        if workers and n > written and time.time() - last > 120:  # an interim table now and then
            write_outputs(collected(), out_md, profile, seeds, families, time.time() - t_start, quiet=True)
            written, last = n, time.time()
    write_outputs(collected(), out_md, profile, seeds, families, time.time() - t_start)
    shutil.rmtree(tmp, ignore_errors=True)


def write_outputs(results, out_md, profile, seeds, families, wall, write_json=True, quiet=False):
    n = len(results)
    title = f"Tracer fuzz table: {n} scenarios, profile '{profile}'"
    from fuzz.objects_truth import object_failure_classes, summary_objects_table

    object_results = [r for r in results if r.get("objects")]
    results_faces = [r for r in results if not r.get("objects")]
    md = []
    if results_faces:
        md.append(harness.summary_table(results_faces, title))
    if object_results:
        md.append(summary_objects_table(object_results, None if results_faces else title))
    cpu = sum(r.get("cpu_tracker", 0) for r in results)
    cpu_truth = sum(r.get("cpu_truth", 0) for r in results)
    md.append(f"\nSeeds {seeds[0]}..{seeds[-1]} of {len(families)} families; wall {wall:.0f} s; CPU tracker "
              f"{cpu:.0f} s ({cpu / max(1, n):.2f} s per scenario), truth {cpu_truth:.0f} s. "
              "Wrong frames are counted only where the grid truth is stable (see tests/fuzz/truth.py); "
              "worst deviation is the largest distance of a sample from face A or from the tool.\n")
    groups = harness.failure_classes(results_faces)
    groups.update(object_failure_classes(object_results))
    if groups:
        md.append("\n## Failures by class\n")
        for key, names in sorted(groups.items(), key=lambda kv: -len(kv[1])):
            shown = ", ".join(names[:12]) + (f", ... ({len(names)} in all)" if len(names) > 12 else "")
            md.append(f"- **{key}** ({len(names)}): {shown}")
        md.append("\nReproduce one: `TRACER_FUZZ_ONLY=family:seed` (names end in `_seedN`; the family is the "
                  "name's first words), see tests/fuzz/run_fuzz.py.\n")
    with open(out_md, "w") as f:
        f.write("\n".join(md) + "\n")
    base = os.path.splitext(out_md)[0]
    failures = [r for r in results if not r.get("passed")]
    compact = ("name", "family", "seed", "profile", "passed", "variant", "tool", "motion", "tolerance", "frames",
               "checked_frames", "unstable_frames", "worst_dev", "cpu_tracker", "cpu_truth", "fallbacks", "stats",
               "objects", "unverified_frames", "first_contact", "touch_frames", "solid")
    passed = [{k: r.get(k) for k in compact} for r in results if r.get("passed")]
    if not write_json:
        print(f"wrote {out_md}")
        return
    with open(base + ".json", "w") as f:
        json.dump({"profile": profile, "seeds": [seeds[0], seeds[-1]], "families": families, "wall": wall,
                   "failures": [[r["family"], r["seed"], r["name"]] for r in failures],
                   "failed_scenarios": failures, "passed_scenarios": passed}, f, indent=1, default=str)
    if not quiet:
        print("".join(md[:1]))
        print(f"wrote {out_md} and {base}.json")


def main():
    if os.environ.get("TRACER_FUZZ_WORKER"):
        worker(os.environ["TRACER_FUZZ_WORKER"], os.environ["TRACER_FUZZ_WORKER_OUT"],
               os.environ.get("TRACER_FUZZ_PROFILE", "full"))
        return
    report = os.environ.get("TRACER_FUZZ_REPORT")
    if report:
        with open(report) as f:
            data = json.load(f)
        results = data["failed_scenarios"] + [dict(r, passed=True) for r in data["passed_scenarios"]]
        results.sort(key=lambda r: (harness.FAMILIES.index(r["family"]), r["seed"]))
        seeds = list(range(data["seeds"][0], data["seeds"][1] + 1))
        wall = float(os.environ.get("TRACER_FUZZ_WALL", data.get("wall", 0)))
        write_outputs(results, os.environ.get("TRACER_FUZZ_OUT", "fuzz_table.md"), data["profile"], seeds,
                      data["families"], wall, write_json=False)
        return
    only = os.environ.get("TRACER_FUZZ_ONLY")
    if only:
        family, seed = only.rsplit(":", 1)
        r = harness.run(family, int(seed), os.environ.get("TRACER_FUZZ_PROFILE", "full"))
        print(json.dumps(r, indent=1, default=str))
        return
    supervise()


if __name__ == "__main__":
    main()
