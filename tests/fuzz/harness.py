"""Differential test harness of Tracer's tracker: the library.

A scenario (families.py) is face A under test, an analytic tool B moving by a Tracer field
(tools.py), a time range and frames, all drawn from random.Random(f"{family}:{seed}"): the
pair (family, seed) reproduces it. The truth (truth.py) counts the curves of the tool's exact
implicit function on a fine (u, v) grid of face A, independently of Tracer, at frames where
that count is stable; the checker (checker.py) runs Tracer.Tracker on the scenario and
compares the curve count of every stable frame and the deviation of every sample.

    from fuzz import harness
    r = harness.run("fillet_face", 3)             # one scenario, a JSON-able dict
    harness.SUBSET                                 # the CI subset: (family, seed) pairs
    harness.summary_table(results)                 # markdown, one row per family

Must run inside freecadcmd (FreeCAD, Part and Tracer are imported by the functions that need
them). Conventions of each part are in its module's docstring.
"""

import re

from . import objects, static_pairs
from .checker import check_scenario  # noqa: F401
from .families import FAMILIES as TRACK_FAMILIES, PROFILES, make_scenario  # noqa: F401
from .truth import FaceGrid, Truth  # noqa: F401

# Every family: the tracking families (families.py), then the static one (static_pairs.py:
# curves.intersect and contact points, no motion).
FAMILIES = list(TRACK_FAMILIES) + [static_pairs.FAMILY]
# The object families (objects.py: two solids, checked by objects_truth.py), apart: their rows
# have their own table (objects_truth.summary_objects_table).
OBJECT_FAMILIES = list(objects.OBJECT_FAMILY_NAMES)
FAMILIES += OBJECT_FAMILIES

# Families too slow to run at every seed of a bulk run: only the seeds divisible by the
# stride run. None at present (the growing sphere's NormalOffset field took 10-60 s a scenario
# while it was fitted; it is exact on a sphere now, under 2 s).
SEED_STRIDE = {}

# The CI subset (tests/freecad/test_fuzz_subset.py): four seeds of every family (two of the
# slow growing sphere; the static family's four seeds are its four kinds), fixed.
# The rigid-motion family: five quick seeds; seed 0 traced one segment twice at t0 after the
# crease work (a grid seed off a chord whose end tangents agree: seed.h's loopCovers now refines
# onto the curve there).
# The morph family: seeds 42 and 49 (a sphere morphing into a sphere; the snapshot's bicubic
# fit missed its tolerance and raised NotConvergedError: now exact) and 43 (a plane morph whose
# grid seed was off a chord of the curve, and traced it twice), all quick.
_SUBSET_SEEDS = {"growing_sphere": (0, 1), "rigid_tool": (0, 1, 3, 4, 6), "morph_tool": (0, 1, 2, 3, 42, 43, 49)}
# Regressions: scenarios of the full runs that once failed, kept in the subset so that their
# fix stays (each under 2 s of tracking at the ci profile, but sweep_face 48: about 10 s).
# bench/fuzz_table.md's "extra curves": a plane over a sheet whose seeding marched one segment
# twice (a seed off the first march's chords by more than their sagitta estimate: seed.h,
# loopCovers); the other two of that class (bspline_sheet 46, revolution_face 30) passed again
# on main before that fix. Its timeouts (over 120 s wall): the growing sphere's NormalOffset
# field, fitted to the tolerance, made the transition search and the seeding's IntSS take
# minutes (the field is now exact on a sphere: offset_field.h), and one sweep face: a tube whose
# path bends tighter than its radius, so the face has a cuspidal edge without a normal, where
# the resampling inserted thousands of samples at one point (loop.cpp's floor; gtest
# TrackTracker.CurveAcrossALineWithoutNormalStaysSparse).
REGRESSIONS = [("bicubic_sheet", 36), ("bspline_sheet", 17), ("rational_sheet", 37), ("bspline_sheet", 46),
               ("revolution_face", 30), ("growing_sphere", 5), ("growing_sphere", 15), ("growing_sphere", 20),
               ("growing_sphere", 25), ("sweep_face", 48),
               # A frame at an arc's pass over a cone's apex (2026-12-24): the at-event picture's
               # disk held the whole arc, which vanished from a verified frame.
               ("cone_apex", 32)]
SUBSET = [(family, seed) for family in FAMILIES for seed in _SUBSET_SEEDS.get(family, range(4))]
SUBSET += [r for r in REGRESSIONS if r not in SUBSET]
SUBSET = [r for r in SUBSET if r[0] not in OBJECT_FAMILIES]
# The objects' CI subset (tests/freecad/test_objects_fuzz_subset.py): the first three seeds
# of every object family that run within 6 s of CPU (tracker and truth) and never timed out
# in the full run of 2026-12-24 (bench/fuzz_table.md: the rounded boxes' timeouts, issue 24's
# findings F2, would take the whole test module down, so obj_revolved_rounded_box 1 and
# obj_fillet_box_rounded_box 1 are not here), and three scenarios of failure classes of that
# run since fixed, kept as regressions (F1, F9 at a knob's pole, F9 beside a turned torus).
_OBJECT_SEEDS = {"obj_revolved_rounded_box": (0, 2, 10), "obj_loft_cone": (0, 1, 3), "obj_fillet_box_rounded_box": (0, 2, 5)}
OBJECT_SUBSET = [(family, seed) for family in OBJECT_FAMILIES for seed in _OBJECT_SEEDS.get(family, range(3))]
OBJECT_SUBSET += [("obj_fillet_box_sphere", 9), ("obj_revolved_sphere", 32), ("obj_fused_block_torus", 44)]


def family_seeds(family, seeds):
    """The seeds of a bulk run that `family` runs (every one, or those divisible by its
    SEED_STRIDE)."""
    stride = SEED_STRIDE.get(family, 1)
    return [s for s in seeds if s % stride == 0]


def scenario_name(family, seed, profile="full"):
    """The scenario's name (family, tool, motion, variant and seed), without running it."""
    if family == static_pairs.FAMILY:
        return static_pairs.make_scenario(seed, profile).name
    if family in OBJECT_FAMILIES:
        return objects.make_object_scenario(family, seed, profile).name
    return make_scenario(family, seed, profile).name


def subset_case(name, subset, problems_of, known_failures, profile, out_stem, table, doc=None):
    """A unittest.TestCase class `name` with one test per (family, seed) of `subset`, named
    test_<scenario name> (the family and seed when the scenario cannot be built: the test then
    reports why). Each runs the scenario and fails with problems_of(result) (a list of strings)
    and the reproduction; those in `known_failures` are marked unittest.expectedFailure. After
    the tests, with TRACER_TEST_OUT set, the results go to <out_stem>.md (table(results,
    title)) and <out_stem>.json there."""
    import json
    import os
    import unittest

    results = []

    def tear_down(cls):
        out = os.environ.get("TRACER_TEST_OUT")
        if out and results:
            os.makedirs(out, exist_ok=True)
            with open(os.path.join(out, out_stem + ".md"), "w") as f:
                f.write(table(results, f"{name} ({profile} profile)"))
            with open(os.path.join(out, out_stem + ".json"), "w") as f:
                json.dump(results, f, indent=1, default=str)

    import sys

    module = sys._getframe(1).f_globals.get("__name__", __name__)  # the test module's, for test ids
    case = type(name, (unittest.TestCase,), {"__doc__": doc, "__module__": module,
                                             "tearDownClass": classmethod(tear_down)})

    def make_test(family, seed):
        def test(self):
            r = run(family, seed, profile)
            results.append(r)
            problems = problems_of(r)
            self.assertFalse(problems, "; ".join(problems) +
                             f" [reproduce: TRACER_FUZZ_ONLY={family}:{seed} TRACER_FUZZ_PROFILE={profile}]")
        return test

    for family, seed in subset:
        test = make_test(family, seed)
        if (family, seed) in known_failures:
            test = unittest.expectedFailure(test)
        try:
            test_name = scenario_name(family, seed, profile)
        except Exception:  # noqa: BLE001 - the test itself reports the construction's failure
            test_name = f"{family}_seed{seed}"
        setattr(case, "test_" + test_name, test)
    return case


def run(family, seed, profile="full"):
    """Builds, tracks and checks one scenario; a failure to build the scenario itself is
    reported as an exception of type 'ScenarioError'."""
    if family == static_pairs.FAMILY:
        return static_pairs.run(seed, profile)
    try:
        if family in OBJECT_FAMILIES:
            sc = objects.make_object_scenario(family, seed, profile)
        else:
            sc = make_scenario(family, seed, profile)
    except Exception as e:  # noqa: BLE001
        return {"name": f"{family}_seed{seed}", "family": family, "seed": seed, "profile": profile,
                "exception": {"type": "ScenarioError", "message": f"{type(e).__name__}: {e}"},
                "passed": False, "n_wrong": 0, "wrong_frames": [], "worst_dev": 0.0, "cpu_tracker": 0.0,
                "cpu_truth": 0.0, "fallbacks": None, "frames": 0, "checked_frames": 0}
    if family in OBJECT_FAMILIES:
        from .objects_truth import check_object_scenario

        return check_object_scenario(sc)
    return check_scenario(sc)


def _fmt(x):
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.2g}" if x else "0"
    return str(x)


def summary_table(results, title=None):
    """Markdown: one row per family (scenarios, exceptions, timeouts, scenarios with wrong
    frames, wrong frames / checked frames, frames the tracker marked unverified (and how many
    of those were wrong: flagged, not silent), worst deviation, CPU (tracker mean and total),
    fallbacks), then a total row."""
    rows = {}
    for r in results:
        rows.setdefault(r["family"], []).append(r)
    head = ("| family | scenarios | passed | exceptions | timeouts | scenarios with wrong frames | "
            "wrong / checked frames | unverified frames (wrong among them) | worst deviation | "
            "CPU tracker mean (s) | CPU total (s) | fallbacks |")
    lines = []
    if title:
        lines += [f"# {title}", ""]
    lines += [head, "|" + "---|" * 12]

    def row(name, rs):
        exc = sum(1 for r in rs if r.get("exception") and r["exception"]["type"] != "Timeout")
        tmo = sum(1 for r in rs if r.get("exception") and r["exception"]["type"] == "Timeout")
        wrong_sc = sum(1 for r in rs if r.get("n_wrong"))
        wrong = sum(r.get("n_wrong", 0) for r in rs)
        checked = sum(r.get("checked_frames", 0) for r in rs)
        dev = max((r.get("worst_dev", 0.0) for r in rs), default=0.0)
        cpu = [r.get("cpu_tracker", 0.0) for r in rs]
        tot = sum(r.get("cpu_tracker", 0.0) + r.get("cpu_truth", 0.0) for r in rs)
        fb = [r["fallbacks"] for r in rs if r.get("fallbacks") is not None]
        passed = sum(1 for r in rs if r.get("passed"))
        unverified = sum(r.get("unverified_frames", 0) for r in rs)
        flagged = sum(len(r.get("flagged_frames", [])) for r in rs)
        return (f"| {name} | {len(rs)} | {passed} | {exc} | {tmo} | {wrong_sc} | {wrong} / {checked} | "
                f"{unverified} ({flagged}) | {_fmt(dev)} | "
                f"{sum(cpu) / max(1, len(cpu)):.2f} | {tot:.0f} | {sum(fb) if fb else '-'} |")

    for fam in sorted(rows, key=lambda f: FAMILIES.index(f) if f in FAMILIES else 99):
        lines.append(row(fam, rows[fam]))
    lines.append(row("**all**", list(results)))
    return "\n".join(lines) + "\n"


def message_class(message):
    """An exception message with its numbers (times, points, errors) replaced by '*', so the
    messages of one failure class compare equal."""
    m = message.split("\n")[0]
    m = re.sub(r"\([^()]*\d[^()]*\)", "(*)", m)
    m = re.sub(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?", "*", m)
    return m[:160]


def failure_classes(results):
    """Failures grouped by class: exception type and message head, or 'wrong count' /
    'deviation' -> list of scenario names."""
    groups = {}
    for r in results:
        if r.get("passed"):
            continue
        if r.get("exception"):
            key = f"{r['exception']['type']}: {message_class(r['exception']['message'])}"
        elif r.get("missed_points"):
            key = "contact point missed (static)"
        elif r.get("spurious_points"):
            key = "spurious contact point (static)"
        elif r.get("n_wrong"):
            w = r["wrong_frames"][0]
            if any(x.get("ends_on_seam") for x in r["wrong_frames"]):
                key = "wrong count: segments end on the seam of a closed face (split there)"
            else:
                key = "wrong count: " + ("curves missing" if sum(w["tracker"]) < sum(w["truth"]) else
                                         "extra curves" if sum(w["tracker"]) > sum(w["truth"]) else
                                         "closed/open mix-up")
        else:
            key = "deviation above tolerance"
        groups.setdefault(key, []).append(r["name"])
    return groups
