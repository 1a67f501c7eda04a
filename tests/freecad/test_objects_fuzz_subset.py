"""The object families of the fuzz harness (tests/fuzz/objects.py, objects_truth.py): two
solids moving through each other, three seeds of every family (harness.OBJECT_SUBSET), one test
each (test_<family>_<solid>_<tool>_<motion>[_<variant>]_seed<N>), at the 'ci' profile. Each
asserts no exception, no frame marked verified that is wrong (a curve missed, a sample off a
shape, an open wire, a degenerate piece, a duplicate wire), no sample off a shape at any
frame, res.shape(i) at every frame, and the first contact against the truth's bisection. A
failure names its reproduction: TRACER_FUZZ_ONLY=family:seed TRACER_FUZZ_PROFILE=ci
(tests/fuzz/run_fuzz.py).

ObjectTruthOnKnownAnswers checks the truth itself where the answer is analytic."""

import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from fuzz import harness, objects  # noqa: E402
from fuzz.objects_truth import ObjectTruth, summary_objects_table  # noqa: E402

PROFILE = "ci"


def _scenario(shape_a, shape_b, motion_b, t0=0.0, t1=1.0, div=30):
    sc = objects.ObjectScenario("known", 0, PROFILE)
    sc.shape_a, sc.shape_b, sc.motion_b = shape_a, shape_b, motion_b
    sc.a_kind, sc.b_kind, sc.motion_kind = "known", "known", motion_b.kind
    sc.t0, sc.t1 = t0, t1
    sc.grid_div = div
    return sc


class ObjectTruthOnKnownAnswers(unittest.TestCase):
    """The object truth against analytic answers, independently of Tracer."""

    def test_sphere_through_a_plate(self):
        """A sphere of radius r from below through a plate z in [-h, h] along z: first contact
        at the analytic time; at each time the crossing grid edges lie on the circles of the
        analytic radii in the planes z = +-h (and nowhere else)."""
        import FreeCAD
        import Part

        h, r = 0.25, 0.4
        plate = Part.makeBox(3, 2, 2 * h, FreeCAD.Vector(-1.5, -1, -h))
        sphere = Part.makeSphere(r, FreeCAD.Vector(0.1, -0.2, -1.2))
        v = np.array([0.0, 0.0, 2.4])
        sc = _scenario(plate, sphere, objects.Translation(v))
        truth = ObjectTruth(sc)
        fc = truth.first_contact()
        exact = (-h - r + 1.2) / 2.4
        self.assertTrue(fc["precise"])
        self.assertLess(abs(fc["time"] - exact), 1e-9, fc)
        for t in (0.3, 0.45, 0.5, 0.6):
            zc = -1.2 + 2.4 * t
            Q, inside = truth.classify(t)
            E = truth.grid.edges
            cross = np.nonzero(inside[E[:, 0]] != inside[E[:, 1]])[0]
            expected = [z for z in (-h, h) if abs(zc - z) < r]
            self.assertEqual(bool(len(cross)), bool(expected), t)
            for e in cross:
                m = 0.5 * (Q[E[e, 0]] + Q[E[e, 1]])
                L = truth.grid.length[e]
                # the edge is within its length of one of the analytic circles
                best = min(math.hypot(math.hypot(m[0] - 0.1, m[1] + 0.2) - math.sqrt(r * r - (z - zc) ** 2), m[2] - z)
                           for z in expected)
                self.assertLess(best, L, (t, m))

    def test_missed_curves_on_analytic_circles(self):
        """The 'every curve is found' check on the sphere through a plate at t = 0.5 (two
        circles, in z = +-h): the analytic circles sampled at a spacing of 0.05 miss nothing;
        without one of them, its edges are missed (and confirmed by the distance to A);
        without samples, both are."""
        import FreeCAD
        import Part

        h, r = 0.25, 0.4
        plate = Part.makeBox(3, 2, 2 * h, FreeCAD.Vector(-1.5, -1, -h))
        sphere = Part.makeSphere(r, FreeCAD.Vector(0.1, -0.2, -1.2))
        sc = _scenario(plate, sphere, objects.Translation(np.array([0.0, 0.0, 2.4])))
        truth = ObjectTruth(sc)
        t, zc = 0.5, 0.0
        rho = math.sqrt(r * r - h * h)
        n = int(2 * math.pi * rho / 0.05) + 1
        a = np.linspace(0, 2 * math.pi, n, endpoint=False)
        circles = {z: np.stack([0.1 + rho * np.cos(a), -0.2 + rho * np.sin(a), np.full(n, z)], axis=1) for z in (-h, h)}
        spacing = 2 * rho * math.sin(math.pi / n)
        both = np.concatenate([circles[-h], circles[h]])
        missed, touches, misjudged, n_cross = truth.missed_crossings(t, both, np.full(len(both), spacing))
        self.assertGreater(n_cross, 20)
        self.assertEqual((missed, touches, misjudged), ([], [], 0))
        missed, _, _, _ = truth.missed_crossings(t, circles[h], np.full(n, spacing))
        self.assertTrue(missed)
        for m in missed:
            if m:
                # on the bottom circle (to the chords of the 16-segment arc the distance is taken from)
                self.assertLess(abs(m["point"][2] + h), 1e-5)
                self.assertLess(abs(math.hypot(m["point"][0] - 0.1, m["point"][1] + 0.2) - rho), 1e-5)
        missed, _, _, _ = truth.missed_crossings(t, np.zeros((0, 3)), np.zeros(0))
        self.assertEqual({round(m["point"][2], 4) for m in missed if m}, {-h, h})
        self.assertAlmostEqual(zc, -1.2 + 2.4 * t)

    def test_samples_off_a_shape_are_found(self):
        """The deviation check: points of a drilled plate's top face pass; moved off it by
        1e-6 they do not; on the face's surface but inside its hole (uv outside the domain)
        they are measured to the shell, and fail by the distance to the hole's wall."""
        import FreeCAD
        import Part

        from fuzz.objects_truth import _SurfaceCheck

        plate = Part.makeBox(3, 2, 0.5).cut(Part.makeCylinder(0.3, 2, FreeCAD.Vector(1.5, 1, -1)))
        k, top = [(i, f) for i, f in enumerate(plate.Faces)
                  if isinstance(f.Surface, Part.Plane) and abs(f.CenterOfMass.z - 0.5) < 1e-9][0]
        check = _SurfaceCheck(plate, 1e-7 + 1e-9)
        P = np.array([[0.2 + 0.1 * j, 0.3 + 0.05 * j, 0.5] for j in range(10)])
        uv = np.array([top.Surface.parameter(FreeCAD.Vector(*p)) for p in P])
        dev, over = check.deviation(k, uv, P)
        self.assertLess(dev, 1e-12)
        self.assertEqual(over, 0)
        dev, over = check.deviation(k, uv, P + np.array([0, 0, 1e-6]))
        self.assertEqual(over, 10)
        self.assertAlmostEqual(dev, 1e-6, delta=1e-12)
        Q = np.array([[1.5 + 0.1, 1.0, 0.5]])  # in the hole: 0.2 from its wall
        dev, over = check.deviation(k, np.array([top.Surface.parameter(FreeCAD.Vector(*Q[0]))]), Q)
        self.assertEqual(over, 1)
        self.assertAlmostEqual(dev, 0.2, delta=1e-9)

    def test_revolved_inside_test_agrees_with_isinside(self):
        """The exact inside test of the solids of revolution (their profile region in (r, z))
        against Part's isInside on 400 random points: the same answer wherever the point is
        more than 1e-6 from the shell."""
        import random

        import FreeCAD
        import Part

        from fuzz.objects_truth import _in_polygon

        agreed = 0
        for seed in range(3):
            sc = objects.make_object_scenario("obj_revolved_sphere", seed, PROFILE)
            truth = ObjectTruth(sc)
            rng = random.Random(seed)
            lo, hi = truth.a_lo, truth.a_hi
            P = np.array([[rng.uniform(lo[k], hi[k]) for k in range(3)] for _ in range(400)])
            mine = _in_polygon(np.hypot(P[:, 0], P[:, 1]), P[:, 2], sc.a_region)
            for p, m in zip(P, mine):
                v = FreeCAD.Vector(*p)
                if truth.a_shell.distToShape(Part.Vertex(v))[0] > 1e-6:
                    self.assertEqual(bool(m), sc.shape_a.isInside(v, 1e-9, True), (seed, p))
                    agreed += 1
        self.assertGreater(agreed, 1000)

    def test_sphere_inside_a_box_touches_its_top(self):
        """A sphere inside a box rising to its top face: the first contact is the touch from
        inside, at the analytic time."""
        import FreeCAD
        import Part

        box = Part.makeBox(2, 2, 2, FreeCAD.Vector(-1, -1, -1))
        sphere = Part.makeSphere(0.3, FreeCAD.Vector(0.2, 0.1, -0.2))
        sc = _scenario(box, sphere, objects.Translation(np.array([0.0, 0.0, 1.0])))
        fc = ObjectTruth(sc).first_contact()
        self.assertTrue(fc["precise"])
        self.assertLess(abs(fc["time"] - 0.9), 1e-9, fc)

    def test_rotation_and_keyframes_follow_placements(self):
        """The truth's motions against FreeCAD placements: a Screw's rigid(t) is the rotation
        about the axis plus the advance; Keyframes pass through their placements."""
        import FreeCAD

        m = objects.Screw((1, 0, 0), (0, 0, 1), 90, 0.5, 0.0, 1.0)
        R, o = m.rigid(1.0)
        p = R @ np.array([2.0, 0, 0]) + o
        self.assertLess(np.linalg.norm(p - np.array([1.0, 1.0, 0.5])), 1e-12)
        rig = [(np.eye(3), np.zeros(3)), (objects._rot((0, 0, 1), math.pi / 2), np.array([1.0, 2, 3]))]
        k = objects.Keyframes([0.0, 1.0], rig)
        R1, o1 = k.rigid(1.0)
        self.assertLess(np.abs(R1 - rig[1][0]).max(), 1e-12)
        self.assertLess(np.abs(o1 - rig[1][1]).max(), 1e-12)
        R5, _ = k.rigid(0.5)
        angle = math.degrees(math.acos(max(-1, min(1, (np.trace(R5) - 1) / 2))))
        self.assertAlmostEqual(angle, 45.0, places=9)
        self.assertIsInstance(k.pls[1], FreeCAD.Placement)

    def test_scenarios_reproduce(self):
        """(family, seed) builds the same shapes twice."""
        for family in harness.OBJECT_FAMILIES[:4]:
            a = objects.make_object_scenario(family, 7, PROFILE)
            b = objects.make_object_scenario(family, 7, PROFILE)
            self.assertEqual(a.name, b.name)
            self.assertAlmostEqual(a.shape_a.Volume, b.shape_a.Volume, places=12)
            self.assertEqual(a.times, b.times)


def _problems(r):
    """What is wrong with a scenario's result (empty: it passed)."""
    problems = []
    if r.get("exception"):
        problems.append(f"{r['exception']['type']}: {r['exception']['message']}")
    for w in r.get("wrong_frames", [])[:3]:
        problems.append(f"verified frame t={w['time']:.9g} wrong: {w['problems']}")
    for w in r.get("flagged_frames", []):
        if "off_surface" in w["problems"] or "shape_error" in w["problems"]:
            problems.append(f"unverified frame t={w['time']:.9g}: {w['problems']}")
    fc = r.get("first_contact") or {}
    if fc.get("ok") is False:
        problems.append(f"first contact {fc.get('tracer')} against the truth's {fc.get('time')} "
                        f"(precise {fc.get('precise')})")
    return problems


# Scenarios of the subset that fail on the known tracker bugs of issue 24, each with the bug
# (build/objects_fuzz_findings.md has the reproductions): an unexpected success fails the
# run, so a fix removes its line here.
# Expected failures, each with its bug: none left. (Fixed, and no longer marked: obj_reverse 1, a
# frame at a degenerate edge contact's very time; obj_fillet_box_sphere 9, a frame 1.6e-10 after
# the first creation; obj_revolved_sphere 32; obj_fused_block_torus 44, a segment lying wholly in
# a boundary tangency's surgery disk, lost and its loss called a merge.)
KNOWN_FAILURES = {}

ObjectFuzzSubset = harness.subset_case("ObjectFuzzSubset", harness.OBJECT_SUBSET, _problems, KNOWN_FAILURES, PROFILE,
                                       "objects_fuzz_subset", summary_objects_table,
                                       doc="One test per scenario of harness.OBJECT_SUBSET.")


if __name__ == "__main__":
    unittest.main()
