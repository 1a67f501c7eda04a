"""A fixed subset of the fuzz harness (tests/fuzz): four seeds of every scenario family, one
test each (test_<family>_<tool>[_<motion>][_<variant>]_seed<N>), at the 'ci' profile (21
frames, 16 000-node truth grids). Each asserts no exception, no wrong curve count at the
frames where the grid truth is stable, and every sample within the tolerance (+1e-9) of face A
and of the tool. A failure names its reproduction:
TRACER_FUZZ_ONLY=family:seed TRACER_FUZZ_PROFILE=ci (tests/fuzz/run_fuzz.py).

TruthOnKnownCounts checks the truth itself on faces whose counts are known by construction
(wraps, poles, trimmed domains, open and closed curves)."""

import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from fuzz import harness  # noqa: E402
from fuzz.families import TOLERANCE  # noqa: E402
from fuzz.truth import FaceGrid  # noqa: E402

PROFILE = "ci"


class TruthOnKnownCounts(unittest.TestCase):
    """The grid truth against counts known by construction."""

    def count(self, face, f, nodes=16000):
        grid = FaceGrid(face, nodes)
        return grid.count(f(grid.P))[:2]

    def test_tilted_torus_through_a_plane(self):
        import FreeCAD
        import Part

        c = math.cos(math.radians(30))
        torus = Part.makeTorus(2, 0.7, FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, -0.5, c)).Faces[0]
        # plane z = h: the torus's critical heights are +-1.7 (extrema) and +-0.3 (saddles)
        for h, expected in ((1.9, (0, 0)), (1.0, (1, 0)), (0.0, (2, 0)), (-1.0, (1, 0)), (-1.9, (0, 0))):
            self.assertEqual(self.count(torus, lambda P: P[..., 2] - h), expected, f"h = {h}")

    def test_rectangle_and_sphere(self):
        import Part

        plate = Part.makePlane(4, 3)

        def sphere(c, r):
            return lambda P: np.linalg.norm(P - np.array(c), axis=-1) - r

        self.assertEqual(self.count(plate, sphere((2, 1.5, 0.5), 1.0)), (1, 0))
        self.assertEqual(self.count(plate, sphere((0, 1.5, 0.5), 1.0)), (0, 1))
        self.assertEqual(self.count(plate, sphere((0, 0, 0.5), 1.0)), (0, 1))
        self.assertEqual(self.count(plate, sphere((2, 1.5, 0.5), 2.0)), (0, 2))  # out across y = 0 and y = 3
        self.assertEqual(self.count(plate, sphere((2, 1.5, 0.5), 2.11)), (0, 4))  # and across x = 0 and x = 4

    def test_plate_with_a_hole(self):
        import FreeCAD
        import Part

        box = Part.makeBox(4, 3, 1).cut(Part.makeCylinder(0.5, 3, FreeCAD.Vector(2, 1.5, -1)))
        top = [f for f in box.Faces if isinstance(f.Surface, Part.Plane) and abs(f.CenterOfMass.z - 1) < 1e-9][0]

        def circle(c, r):  # a cylinder about the vertical through c: a circle on the top face
            return lambda P: np.hypot(P[..., 0] - c[0], P[..., 1] - c[1]) - r

        self.assertEqual(self.count(top, circle((2, 1.5), 1.0)), (1, 0))   # round the hole
        self.assertEqual(self.count(top, circle((2, 1.5), 0.3)), (0, 0))   # inside the hole
        self.assertEqual(self.count(top, circle((2.5, 1.5), 0.3)), (0, 1))  # across the hole's edge
        self.assertEqual(self.count(top, circle((2.6, 1.5), 0.3)), (0, 1))

    def test_line_across_a_trimming_edge_at_a_shallow_angle(self):
        """A plate with a corner cut off (trimmed inside its UV box) and straight lines crossing
        the cut at 4 to 90 degrees: one segment, always. The mask's staircase along the cut
        once cut slivers off the lines at shallow angles (a second segment, 922 of 1600
        positions, the frame of rigid_tool seed 6); now such a count is never trusted, and
        steep crossings still are."""
        import FreeCAD
        import Part

        corners = [(1.7, 0), (4, 0), (4, 3), (0, 3), (0, 0.8), (1.7, 0)]
        face = Part.Face(Part.makePolygon([FreeCAD.Vector(x, y, 0) for x, y in corners]))
        grid = FaceGrid(face, 16000)
        self.assertTrue(grid.trimmed)
        d = np.array([1.7, -0.8]) / np.hypot(1.7, -0.8)  # along the cut, from (0, 0.8)
        for deg in (4, 8, 15, 30, 60, 90):
            a = math.radians(deg)
            n = np.array([-(d[0] * math.sin(a) + d[1] * math.cos(a)), d[0] * math.cos(a) - d[1] * math.sin(a)])
            trusted = 0
            for k in range(60):
                q = np.array([0, 0.8]) + (0.2 + 1.3 * k / 59) * d  # where the line crosses the cut
                closed, n_open, ambiguous = grid.count((grid.P[..., :2] - q) @ n)
                if not ambiguous:
                    trusted += 1
                    self.assertEqual((closed, n_open), (0, 1), f"{deg} degrees, crossing at {q}")
            if deg >= 60:
                self.assertEqual(trusted, 60, f"{deg} degrees")

    def test_sphere_over_its_pole_and_cylinder_across_its_seam(self):
        import FreeCAD
        import Part

        sphere = Part.makeSphere(2).Faces[0]
        for z in (1.9, 1.99, 0.0, -1.99):
            self.assertEqual(self.count(sphere, lambda P: P[..., 2] - z), (1, 0), f"z = {z}")
        # a tilted plane through the pole: one circle through the pole
        n = np.array([0.3, 0.1, 1.0]) / np.linalg.norm([0.3, 0.1, 1.0])
        self.assertEqual(self.count(sphere, lambda P: (P - np.array([0, 0, 2.0])) @ n - 1e-3), (1, 0))
        cyl = [f for f in Part.makeCylinder(1, 4).Faces if isinstance(f.Surface, Part.Cylinder)][0]
        self.assertEqual(self.count(cyl, lambda P: P[..., 2] - 2), (1, 0))      # round the cylinder
        self.assertEqual(self.count(cyl, lambda P: P[..., 0] - 0.5), (0, 2))    # along it, across the seam
        self.assertEqual(self.count(cyl, lambda P: P[..., 1] - 0.5), (0, 2))
        cyl2 = cyl.copy()
        cyl2.Placement = FreeCAD.Placement(FreeCAD.Vector(1, 2, 3), FreeCAD.Rotation(FreeCAD.Vector(1, 1, 0), 40))
        self.assertEqual(self.count(cyl2, lambda P: np.linalg.norm(P - np.array(cyl2.valueAt(0, 2)), axis=-1) - 0.5),
                         (1, 0))  # a small circle round a point of the seam


    def test_tools_lie_on_their_implicit_functions(self):
        """Every tool's face (and a morph's target at t = 1) is the zero set of its f."""
        for family in harness.TRACK_FAMILIES:
            for seed in range(2):
                sc = harness.make_scenario(family, seed, PROFILE)
                # A rigid tool's face is where it is at the run's t0 (the turn starts there).
                faces = [(sc.tool.face, sc.tool.t0 if sc.tool.motion in ("rotation", "screw") else 0.0)]
                if sc.tool.motion == "morph":
                    faces.append((sc.tool.target, 1.0))
                for face, t in faces:
                    u0, u1, v0, v1 = face.ParameterRange
                    P = np.array([tuple(face.valueAt(u0 + (u1 - u0) * a / 6, v0 + (v1 - v0) * b / 6))
                                  for a in range(7) for b in range(7)])
                    err = np.abs(sc.tool.f(P, t)).max()
                    self.assertLess(err, 1e-9 * (1 + np.abs(P).max()), f"{sc.name} at t = {t}")

    def test_counts_between_exact_events(self):
        """The scenarios with exact event times: the truth between consecutive events follows
        the events' kinds from no curve at t = 0."""
        step = {"create": (1, 0), "annihilate": (-1, 0), "split": (1, 0), "merge": (-1, 0),
                "boundary_create": (0, 1), "boundary_annihilate": (0, -1),
                "segment_closes": (1, -1), "loop_opens": (-1, 1)}
        checked = 0
        for seed in range(8):
            sc = harness.make_scenario("event_frame", seed, PROFILE)
            truth = harness.Truth(sc)
            events = sorted(sc.face_info["events"])
            times = [0.0] + [t for t, _ in events] + [1.0]
            expected = (0, 0)
            for k in range(len(times) - 1):
                if k:
                    d = step[events[k - 1][1]]
                    expected = (expected[0] + d[0], expected[1] + d[1])
                counts, stable, why = truth.at(0.5 * (times[k] + times[k + 1]))
                if stable:
                    checked += 1
                    self.assertEqual(counts, expected, f"{sc.name} between t = {times[k]:.6g} and {times[k + 1]:.6g}")
        self.assertGreater(checked, 20)


def _problems(r):
    """What is wrong with a scenario's result (empty: it passed)."""
    problems = []
    if r.get("exception"):
        problems.append(f"{r['exception']['type']}: {r['exception']['message']}")
    if r.get("wrong_frames"):
        w = r["wrong_frames"][0]
        problems.append(f"{r['n_wrong']} wrong frames of {r['checked_frames']} checked; first at t={w['time']:.6g}: "
                        f"tracker {tuple(w['tracker'])} (closed, open) vs truth {tuple(w['truth'])}")
    for what in ("missed_points", "spurious_points"):
        if r.get(what):
            problems.append(f"{len(r[what])} {what.replace('_', ' ')}: {r[what][0]}")
    tol = r.get("tolerance", TOLERANCE) + 1e-9
    if not r.get("exception") and r.get("worst_dev", 0) > tol:
        problems.append(f"deviation {r['worst_dev']:.3g} > {tol:.3g} (face A {r.get('dev_a', 0):.3g}, "
                        f"tool {r.get('dev_f', 0):.3g}, outside the face {r.get('dev_out', 0):.3g})")
    return problems


# Open failure classes of the subset, kept visible: each must still fail (an unexpected
# success fails the run, so a fix removes its line here).
# Scenarios expected to fail, with the reason (none at present: rigid_tool seed 6 was the
# truth's trimming mask, fixed in tests/fuzz/truth.py).
KNOWN_FAILURES = {}

FuzzSubset = harness.subset_case("FuzzSubset", harness.SUBSET, _problems, KNOWN_FAILURES, PROFILE,
                                 "fuzz_subset", harness.summary_table,
                                 doc="One test per scenario of harness.SUBSET.")


if __name__ == "__main__":
    unittest.main()
