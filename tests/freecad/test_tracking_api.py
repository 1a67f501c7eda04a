"""Document tests of the macro API: the torus-through-plane scenario built from FreeCAD
primitives, tracked with Tracer.Tracker, checked against the exact surfaces."""

import json
import math
import os
import unittest

import FreeCAD
import Part

import Tracer

R, r = 2.0, 0.7
AXIS = FreeCAD.Vector(0, -math.sin(math.radians(30)), math.cos(math.radians(30)))


def torus_distance(p, t):
    """Distance from p to the exact torus at time t (centre (0, 0, 2 - 4t))."""
    q = p - FreeCAD.Vector(0, 0, 2 - 4 * t)
    h = q.dot(AXIS)
    rho = (q - AXIS * h).Length
    return abs(math.hypot(rho - R, h) - r)


class TorusThroughPlane(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerApiTest")
        self.torus = self.doc.addObject("Part::Torus", "Torus")
        self.torus.Radius1, self.torus.Radius2 = R, r
        self.torus.Placement = FreeCAD.Placement(
            FreeCAD.Vector(0, 0, 2), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), AXIS))
        self.plane = self.doc.addObject("Part::Plane", "Plane")
        self.plane.Length = self.plane.Width = 8
        self.plane.Placement.Base = FreeCAD.Vector(-4, -4, 0)
        self.doc.recompute()
        self.faceA = self.torus.Shape.Faces[0]
        self.faceB = self.plane.Shape.Faces[0]

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def tracker(self, t0=0.10, t1=0.40, **kw):
        return Tracer.Tracker(self.faceA, self.faceB, fieldA=Tracer.Translation(FreeCAD.Vector(0, 0, -4)),
                              fieldB=Tracer.Static(), t0=t0, t1=t1, tolerance=1e-7, **kw)

    def test_samples_lie_on_both_exact_surfaces(self):
        res = self.tracker(max_spacing=0.3).run(frames=301)
        self.assertEqual(len(res.frames), 301)
        self.assertAlmostEqual(res.frames[0].time, 0.10)
        self.assertAlmostEqual(res.frames[-1].time, 0.40)
        worst = 0.0
        for f in res.frames:
            self.assertEqual(len(f.loops), 1, f"t={f.time}")
            loop = f.loops[0]
            self.assertTrue(loop.closed)
            self.assertEqual(len(loop.points), len(loop.uv_a))
            self.assertEqual(len(loop.points), len(loop.uv_b))
            for p in loop.points:
                worst = max(worst, torus_distance(p, f.time), abs(p.z))
            pts = loop.points + loop.points[:1]
            gaps = [(b - a).Length for a, b in zip(pts, pts[1:])]
            self.assertLessEqual(max(gaps), 0.3 + 1e-12)
            # uv_a are the torus face's own parameters: the face maps them to the point before
            # the deformation, X(s, t) = x(s) + t U with U = (0, 0, -4).
            for p, (u, v) in list(zip(loop.points, loop.uv_a))[::7]:
                moved = self.faceA.valueAt(u, v) + FreeCAD.Vector(0, 0, -4 * f.time)
                self.assertLessEqual((moved - p).Length, 1e-7)
            # uv on the plane face maps to the point itself: x = u - 4, y = v - 4.
            for p, (u, v) in zip(loop.points, loop.uv_b):
                self.assertAlmostEqual(p.x, u - 4, delta=1e-7)
                self.assertAlmostEqual(p.y, v - 4, delta=1e-7)
        self.assertLessEqual(worst, 1e-7)
        self.assertEqual(res.events, [])

    def test_events_over_the_whole_run(self):
        # Exact events from the torus's critical heights -1.7, -0.3, 0.3, 1.7: t = (2 + h) / 4.
        res = self.tracker(t0=0.0, t1=1.0).run(frames=201)
        kinds = [e.kind for e in res.events]
        self.assertEqual(kinds, ["create", "split", "merge", "annihilate"])
        for e, h in zip(res.events, (-1.7, -0.3, 0.3, 1.7)):
            self.assertAlmostEqual(e.time, (2 + h) / 4, delta=1e-9)
            self.assertLessEqual(torus_distance(e.point, e.time), 1e-9)
            self.assertAlmostEqual(e.point.z, 0.0, delta=1e-9)
        for f in res.frames:
            t = f.time
            if min(abs(t - e.time) for e in res.events) < 1e-9:
                continue
            expected = 0 if t < 0.075 or t > 0.925 else (2 if 0.425 < t < 0.575 else 1)
            self.assertEqual(len(f.loops), expected, f"t={t}")
            for loop in f.loops:
                for p in loop.points:
                    self.assertLessEqual(torus_distance(p, f.sample_time), 1e-7)
        # The same run backwards reports the mirror events.
        back = self.tracker(t0=1.0, t1=0.0).run(frames=101)
        self.assertEqual([e.kind for e in back.events], ["create", "split", "merge", "annihilate"])
        self.assertAlmostEqual(back.events[0].time, 0.925, delta=1e-9)

    def test_loop_grows_as_the_torus_sinks(self):
        # The section of the tilted torus lengthens monotonically on [0.1, 0.4].
        res = self.tracker().run(times=[0.1, 0.2, 0.3, 0.4])
        lengths = [f.loops[0].length() for f in res.frames]
        self.assertEqual(lengths, sorted(lengths))

    def test_shape_edges_are_within_tolerance(self):
        res = self.tracker().run(frames=4)
        for i, f in enumerate(res.frames):
            shape = res.shape(i)
            self.assertEqual(len(shape.Edges), len(f.loops))
            for edge in shape.Edges:
                self.assertIsInstance(edge.Curve, Part.BSplineCurve)
                self.assertTrue(edge.isClosed())
                a, b = edge.ParameterRange
                for k in range(400):
                    p = edge.valueAt(a + (b - a) * (k + 0.5) / 400)
                    self.assertLessEqual(torus_distance(p, f.time), 1e-7)
                    self.assertLessEqual(abs(p.z), 1e-7)

    def test_backwards_in_time(self):
        res = self.tracker(t0=0.4, t1=0.1).run(frames=11)
        self.assertAlmostEqual(res.frames[0].time, 0.4)
        self.assertAlmostEqual(res.frames[-1].time, 0.1)
        for f in res.frames:
            self.assertEqual(len(f.loops), 1)
            for p in f.loops[0].points:
                self.assertLessEqual(torus_distance(p, f.time), 1e-7)

    def test_json_and_progress(self):
        calls = []
        res = self.tracker().run(frames=5, progress=lambda done, total, t: calls.append((done, total)))
        self.assertEqual(calls, [(i, 5) for i in range(1, 6)])
        out = os.path.join(os.environ.get("TRACER_TEST_OUT", "/tmp"), "api_test.json")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        res.to_json(out)
        with open(out) as f:
            data = json.load(f)
        self.assertEqual(len(data["frames"]), 5)
        self.assertEqual(len(data["frames"][2]["loops"][0]["points"]), len(res.frames[2].loops[0].points))
        with self.assertRaises(Tracer.CancelledError):
            self.tracker().run(frames=5, progress=lambda done, total, t: done < 2)
        self.assertIn("5 frames", repr(res))

    def test_other_fields(self):
        # A morph of the plane into a copy 1 higher is the same motion, seen from the plane:
        # the torus meets the rising plane z = t as it meets z = 0 at the torus's time.
        higher = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 1)).Faces[0]
        tr = Tracer.Tracker(self.faceA, self.faceB, fieldA=Tracer.Static(), fieldB=Tracer.Morph(higher),
                            t0=0.4, t1=1.0, tolerance=1e-7)
        res = tr.run(times=[0.4, 0.8, 1.0])
        # The plane z = t cuts the static torus (centre z = 2) at relative height t - 2: the
        # scenario's section at time s = t / 4, lifted by t.
        for f in res.frames:
            self.assertEqual(len(f.loops), 1)
            for p in f.loops[0].points:
                self.assertAlmostEqual(p.z, f.time, delta=1e-7)
                q = FreeCAD.Vector(p.x, p.y, p.z - f.time)
                self.assertLessEqual(torus_distance(q, f.time / 4), 1e-7)


class BadInput(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerBadInput")
        self.torus = Part.makeTorus(R, r, FreeCAD.Vector(0, 0, 2), AXIS).Faces[0]
        self.plane = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0)).Faces[0]
        self.down = Tracer.Translation(FreeCAD.Vector(0, 0, -4))

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def assertRaisesNamed(self, exc, words, fn):
        with self.assertRaises(exc) as ctx:
            fn()
        for w in words:
            self.assertIn(w, str(ctx.exception))

    def test_messages_name_the_problem(self):
        self.assertRaisesNamed(Tracer.InvalidInputError, ["expected one face", "edge"],
                               lambda: Tracer.Tracker(self.torus.Edges[0], self.plane, fieldA=self.down))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["Part.Face"],
                               lambda: Tracer.Tracker("torus", self.plane, fieldA=self.down))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["nothing given"],
                               lambda: Tracer.Tracker(None, self.plane, fieldA=self.down))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["zero"],
                               lambda: Tracer.Translation(FreeCAD.Vector(0, 0, 0)))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["NaN"],
                               lambda: Tracer.Translation(FreeCAD.Vector(float("nan"), 0, 0)))
        self.assertRaisesNamed(Tracer.DegenerateGeometryError, ["tangent"],
                               lambda: Tracer.Tracker(self.torus, self.plane, fieldB=Tracer.Translation((1, 0, 0))))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["t1 == t0"],
                               lambda: Tracer.Tracker(self.torus, self.plane, fieldA=self.down, t0=0.5, t1=0.5))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["NaN"],
                               lambda: Tracer.Tracker(self.torus, self.plane, fieldA=self.down, t1=float("nan")))
        # Two static faces are a valid input: the same curves (here none) at every time.
        still = Tracer.Tracker(self.torus, self.plane).run(frames=3)
        self.assertEqual([len(f.loops) for f in still.frames], [0, 0, 0])
        self.assertTrue(all(f.verified for f in still.frames))
        tr = Tracer.Tracker(self.torus, self.plane, fieldA=self.down, t0=0.1, t1=0.4)
        self.assertRaisesNamed(Tracer.InvalidInputError, ["at least 1"], lambda: tr.run(frames=0))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["outside"], lambda: tr.run(times=[0.05]))
        self.assertRaisesNamed(Tracer.InvalidInputError, ["either"], lambda: tr.run())
        self.assertRaisesNamed(Tracer.InvalidInputError, ["unknown option"],
                               lambda: Tracer.Tracker(self.torus, self.plane, fieldA=self.down, speed=3))
        # Invalid input is also a ValueError, for callers that catch the standard classes.
        self.assertTrue(issubclass(Tracer.InvalidInputError, ValueError))

    def test_degenerate_face(self):
        # A B-spline patch whose poles all coincide has no normal anywhere.
        s = Part.BSplineSurface()
        pts = [[FreeCAD.Vector(1, 2, 3)] * 2] * 2
        s.buildFromPolesMultsKnots(pts, [2, 2], [2, 2], [0, 1], [0, 1], False, False, 1, 1)
        face = Part.Face(s)
        self.assertRaisesNamed(Tracer.DegenerateGeometryError, ["degenerate"],
                               lambda: Tracer.Tracker(face, self.plane, fieldA=self.down))


if __name__ == "__main__":
    unittest.main()
