"""Three deforming faces through the macro API: Tracer.Tracker(faceA, faceB, faceC=...).

Three spheres: A (centre 0, radius 1) and B (centre (1.2, 0, 0), radius 1) are static and meet
in the circle x = 0.6 of radius 0.8; C (radius 0.5) moves in the plane x = 0.75 along the line
(0.75, 0, 0) + (-1.6 + 2.4 t) (0, cos 0.5, sin 0.5). Its triple points, the pairs' curve counts
and the times when pairs of triple points appear and vanish follow from the centres (below).
Three planes, one moving: one triple point, on a straight line.
"""

import math
import unittest

import FreeCAD
import Part

import Tracer

V = FreeCAD.Vector
RHO, H0, RC, ALPHA = 0.8, 0.15, 0.5, 0.5
DIRECTION = V(0, math.cos(ALPHA), math.sin(ALPHA))


def centre_c(t):
    return V(0.75, 0, 0) + DIRECTION * (-1.6 + 2.4 * t)


def exact_triple_points(t):
    """The circle A = B (x = 0.6, radius RHO about the x axis) meets sphere C where the
    distance from C's centre is RC: cos(theta - beta) = (H0^2 + RHO^2 + q^2 - RC^2) / (2 RHO q)."""
    c = centre_c(t)
    q, beta = math.hypot(c.y, c.z), math.atan2(c.z, c.y)
    cosine = (H0 * H0 + RHO * RHO + q * q - RC * RC) / (2 * RHO * q)
    if abs(cosine) >= 1:
        return []
    phi = math.acos(cosine)
    return [V(0.6, RHO * math.cos(beta + s * phi), RHO * math.sin(beta + s * phi)) for s in (1, -1)]


def exact_triple_events():
    """Where C's distance from the circle's axis, d = |-1.6 + 2.4 t|, is RHO +- sqrt(RC^2 - H0^2)."""
    w = math.sqrt(RC * RC - H0 * H0)
    return [((1.6 - (RHO + w)) / 2.4, "triple_create"), ((1.6 - (RHO - w)) / 2.4, "triple_annihilate"),
            ((1.6 + (RHO - w)) / 2.4, "triple_create")]


def spheres_meet(c1, r1, c2, r2):
    d = (c1 - c2).Length
    return abs(r1 - r2) < d < r1 + r2


class ThreeSpheres(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        a = Part.makeSphere(1.0, V(0, 0, 0), V(0.1, 0.2, 1)).Faces[0]
        b = Part.makeSphere(1.0, V(1.2, 0, 0), V(0, 0.3, 1)).Faces[0]
        c = Part.makeSphere(RC, centre_c(0.0), V(1, 0, 0)).Faces[0]
        tracker = Tracer.Tracker(a, b, faceC=c, fieldA=Tracer.Static(), fieldB=Tracer.Static(),
                                 fieldC=Tracer.Translation(DIRECTION * 2.4), t0=0.0, t1=1.0, tolerance=1e-7)
        cls.faces = (a, b, c)
        cls.res = tracker.run(frames=21)

    def test_triple_points_every_frame(self):
        events = [t for t, _ in exact_triple_events()]
        for f in self.res.frames:
            if min(abs(f.time - t) for t in events) < 1e-6:
                continue  # the pair is double there
            exact = exact_triple_points(f.time)
            self.assertEqual(len(f.triple_points), len(exact), f.time)
            for p in f.triple_points:
                self.assertLess(min((p.point - q).Length for q in exact), 1e-7, (f.time, p))
                for face, uv in zip(self.faces, (p.uv_a, p.uv_b, p.uv_c)):
                    on = face.Surface.value(*uv)
                    moved = on + (DIRECTION * 2.4 * f.time if face is self.faces[2] else V())
                    self.assertLess((moved - p.point).Length, 1e-6, (f.time, face))

    def test_triple_events_at_their_exact_times(self):
        found = [(e.time, e.kind) for e in self.res.events if e.kind.startswith("triple_")]
        exact = exact_triple_events()
        self.assertEqual([k for _, k in found], [k for _, k in exact])
        for (t, _), (te, _) in zip(found, exact):
            self.assertAlmostEqual(t, te, delta=1e-9)

    def test_the_pairs_curves(self):
        a, b = (V(0, 0, 0), 1.0), (V(1.2, 0, 0), 1.0)
        for f in self.res.frames:
            c = (centre_c(f.time), RC)
            expected = {("A", "B"): 1, ("A", "C"): int(spheres_meet(*a, *c)), ("B", "C"): int(spheres_meet(*b, *c))}
            # Skip frames within a step of a tangency of two spheres (a pair's own event).
            near = any(abs(abs((p - c[0]).Length) - abs(r + s * RC)) < 0.03
                       for p, r in (a, b) for s in (1, -1))
            if near:
                continue
            counts = {pair: sum(1 for l in f.loops if l.pair == pair) for pair in expected}
            self.assertEqual(counts, expected, f.time)
            for loop in f.loops:
                self.assertTrue(loop.closed)
                for p in loop.points[::5]:
                    centres = {"A": a, "B": b, "C": c}
                    for name in loop.pair:
                        centre, r = centres[name]
                        self.assertLess(abs((p - centre).Length - r), 1e-6, (f.time, loop.pair))

    def test_shape_has_the_curves_and_the_triple_points(self):
        i = 5  # t = 0.25: two triple points
        self.assertEqual(len(self.res.frames[i].triple_points), 2)
        shape = self.res.shape(i)
        self.assertGreaterEqual(len(shape.Vertexes), 2)
        # The closed curves are cut at their triple points: one edge between two of them.
        self.assertEqual(len(shape.Edges), sum(max(1, len(l.vertices)) for l in self.res.frames[i].loops))


class ThreePlanes(unittest.TestCase):
    def test_one_triple_point_on_a_straight_path(self):
        # z = 0, x = 0.3 + 0.1 y, and y - z = -1 moving by U = (0, 1, 0.2) t: at time t the
        # third plane is y - z = -1 + 0.8 t, so the triple point is y = -1 + 0.8 t, z = 0,
        # x = 0.3 + 0.1 y: a straight path. Each pair meets in one segment.
        a = Part.makePlane(8, 8, V(-4, -4, 0)).Faces[0]
        b = Part.Plane(V(0.3, 0, 0), V(1, -0.1, 0)).toShape(-4, 4, -4, 4)
        c = Part.Plane(V(0, -1, 0), V(0, 1, -1)).toShape(-4, 4, -4, 4)
        res = Tracer.Tracker(a, b, faceC=c, fieldC=Tracer.Translation(V(0, 1, 0.2)), t0=0.0, t1=1.0).run(frames=11)
        self.assertEqual([e for e in res.events if e.kind.startswith("triple_")], [])
        for f in res.frames:
            y = -1 + 0.8 * f.time
            self.assertEqual(len(f.triple_points), 1, f.time)
            self.assertLess((f.triple_points[0].point - V(0.3 + 0.1 * y, y, 0)).Length, 1e-7, f.time)
            self.assertEqual(sorted(l.pair for l in f.loops), [("A", "B"), ("A", "C"), ("B", "C")], f.time)
            self.assertTrue(all(not l.closed for l in f.loops))


class TriplePointsOnAllThreeSurfaces(unittest.TestCase):
    """Three unit spheres, one moving: every reported triple point (and every pair sample,
    which includes them) lies on all three exact spheres well within the tolerance (the march
    alone left them up to 1.1e-7 away at tolerance 1e-7)."""

    def test_within_a_tenth_of_the_tolerance(self):
        V = FreeCAD.Vector
        centres = [V(0, 0, 0), V(1.2, 0, 0), V(0.6, 1.0, -1.5)]
        a, b, c = [Part.makeSphere(1, q, V(1, 0.2, 0.3)).Faces[0] for q in centres]
        move = V(0, 0, 3)
        res = Tracer.Tracker(a, b, faceC=c, fieldA=Tracer.Static(), fieldB=Tracer.Static(),
                             fieldC=Tracer.Translation(move), t0=0, t1=1, tolerance=1e-7).run(frames=21)
        worst, count = 0.0, 0
        for f in res.frames:
            at = {"A": centres[0], "B": centres[1], "C": centres[2] + move * f.time}
            for p in f.triple_points:
                count += 1
                worst = max(worst, max(abs((p.point - q).Length - 1) for q in at.values()))
            for loop in f.loops:
                for q in loop.points:
                    worst = max(worst, max(abs((q - at[s]).Length - 1) for s in loop.pair))
        self.assertGreater(count, 20)
        self.assertLessEqual(worst, 1e-8)


if __name__ == "__main__":
    unittest.main()
