"""Degenerate transitions through the macro API, with Part faces, against exact answers: a torus
lowered flat onto a plane (a contact along its top circle at t = 0.25; two circles of radii
R -+ sqrt(r^2 - h^2) after it) and a monkey saddle z = x^3 - 3xy^2 (an exact bicubic Bezier face)
against a plane moving through z = 0 (three curves either side, six branches at the event)."""

import math
import unittest

import FreeCAD
import Part

import Tracer

R, r, Z0 = 2.0, 0.7, 0.95  # torus centre (0, 0, Z0 - t)
CONTACT = Z0 - r


def monkey(x, y):
    return x ** 3 - 3 * x * y * y


def monkey_face(a=1.0):
    """z = x^3 - 3xy^2 on [-a, a]^2 exactly: poles are the blossoms of x, y and z at degree 3."""
    y2 = [a * a, -a * a / 3, -a * a / 3, a * a]
    s = Part.BezierSurface()
    s.increase(3, 3)
    for i in range(4):
        for j in range(4):
            x, y = a * (2 * i - 3) / 3, a * (2 * j - 3) / 3
            x3 = (-1) ** (3 - i) * a ** 3
            s.setPole(i + 1, j + 1, FreeCAD.Vector(x, y, x3 - 3 * x * y2[j]))
    return s.toShape()


def grid_segments(c, a=1.0, n=401):
    """Brute force: curves of monkey(x, y) = c on [-a, a]^2 from the sign pattern on an n x n
    grid: (sign regions - 1) curves in all, half the perimeter's sign changes of them segments."""
    sign = [[monkey(-a + 2 * a * i / (n - 1), -a + 2 * a * j / (n - 1)) < c for j in range(n)] for i in range(n)]
    label = [[-1] * n for _ in range(n)]
    regions = 0
    for i0 in range(n):
        for j0 in range(n):
            if label[i0][j0] >= 0:
                continue
            label[i0][j0] = regions
            stack = [(i0, j0)]
            while stack:
                i, j = stack.pop()
                for p, q in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                    if 0 <= p < n and 0 <= q < n and label[p][q] < 0 and sign[p][q] == sign[i][j]:
                        label[p][q] = regions
                        stack.append((p, q))
            regions += 1
    ring = [sign[0][j] for j in range(n)] + [sign[i][n - 1] for i in range(1, n)]
    ring += [sign[n - 1][j] for j in range(n - 2, -1, -1)] + [sign[i][0] for i in range(n - 2, 0, -1)]
    changes = sum(ring[k] != ring[(k + 1) % len(ring)] for k in range(len(ring)))
    segments = changes // 2
    return regions - 1 - segments, segments  # loops, segments


class TorusFlatOnPlane(unittest.TestCase):
    def test_two_circles_born_at_the_contact(self):
        torus = Part.makeTorus(R, r, FreeCAD.Vector(0, 0, Z0), FreeCAD.Vector(0, 0, 1))
        plane = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0))
        tr = Tracer.Tracker(torus.Faces[0], plane.Faces[0], fieldA=Tracer.Translation(FreeCAD.Vector(0, 0, -1)),
                            fieldB=Tracer.Static(), t0=0.0, t1=0.5, tolerance=1e-7)
        res = tr.run(times=[0.0, 0.2, 0.3, 0.4, 0.5])
        self.assertEqual(len(res.events), 1)
        e = res.events[0]
        self.assertEqual(e.kind, "degenerate")
        self.assertEqual(e.detail, "contact_curve")
        self.assertEqual(e.dimension, 1)
        self.assertAlmostEqual(e.time, CONTACT, delta=1e-9)
        self.assertAlmostEqual(math.hypot(e.point.x, e.point.y), R, delta=1e-7)
        self.assertEqual((e.curves_before, e.curves_after), (0, 2))
        self.assertIn("degenerate", repr(e))
        for f in res.frames:
            if f.sample_time < CONTACT:
                self.assertEqual(len(f.loops), 0)
                continue
            self.assertEqual(len(f.loops), 2)
            h = Z0 - f.sample_time
            w = math.sqrt(r * r - h * h)
            inner, outer = sorted(f.loops, key=lambda l: math.hypot(l.points[0].x, l.points[0].y))
            for loop, want in ((inner, R - w), (outer, R + w)):
                self.assertTrue(loop.closed)
                worst = max(abs(math.hypot(p.x, p.y) - want) / want for p in loop.points)
                self.assertLess(worst, 1e-7)
        self.assertEqual(res.to_dict()["events"][0]["detail"], "contact_curve")

    def test_track_event_sheet_shows_the_degenerate_event(self):
        doc = FreeCAD.newDocument("TracerDegenerateTest")
        try:
            torus = doc.addObject("Part::Feature", "Torus")
            torus.Shape = Part.makeTorus(R, r, FreeCAD.Vector(0, 0, Z0), FreeCAD.Vector(0, 0, 1))
            plane = doc.addObject("Part::Feature", "Plane")
            plane.Shape = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0))
            doc.recompute()
            track = Tracer.makeTrack(doc, faces=[(torus, "Face1"), (plane, "Face1")],
                                     fields=[Tracer.Translation(FreeCAD.Vector(0, 0, -1)), Tracer.Static()],
                                     t0=0.0, t1=0.5, frames=6, tolerance=1e-7)
            events = Tracer.events_of(track)
            self.assertEqual([e["kind"] for e in events], ["degenerate"])
            self.assertAlmostEqual(events[0]["time"], CONTACT, delta=1e-9)
            sheet = track.EventSheet
            self.assertEqual(sheet.get("B2"), "degenerate")
            self.assertAlmostEqual(float(sheet.get("A2")), CONTACT, delta=1e-9)
            self.assertAlmostEqual(float(sheet.get("E2")), 0.0, delta=1e-9)  # on the plane
            # Frames after the contact hold the two circles.
            for sketch in track.Frames:
                t = float(sketch.Label.split("t=")[1].split()[0])
                self.assertEqual(len(sketch.Geometry), 0 if t < CONTACT else 2, sketch.Label)
        finally:
            FreeCAD.closeDocument(doc.Name)


class MonkeySaddleThroughPlane(unittest.TestCase):
    def test_three_curves_either_side(self):
        saddle = monkey_face()
        # The face is the exact polynomial.
        s = saddle.Faces[0].Surface
        for u in (0.0, 0.3, 0.5, 0.9):
            for v in (0.1, 0.5, 1.0):
                p = s.value(u, v)
                self.assertAlmostEqual(p.z, monkey(p.x, p.y), delta=1e-14)
        plane = Part.makePlane(4, 4, FreeCAD.Vector(-2, -2, 0))
        tr = Tracer.Tracker(saddle.Faces[0], plane.Faces[0], fieldA=Tracer.Static(),
                            fieldB=Tracer.Translation(FreeCAD.Vector(0, 0, 0.5)), t0=-1.0, t1=1.0, tolerance=1e-7)
        res = tr.run(times=[-1.0, -0.2, 0.2, 1.0])
        self.assertEqual([e.kind for e in res.events], ["degenerate"])
        e = res.events[0]
        self.assertEqual(e.detail, "monkey_saddle")
        self.assertEqual(e.branches, 6)
        self.assertLess(abs(e.time), 1e-12)
        self.assertLess(e.point.Length, 1e-6)
        self.assertEqual((e.curves_before, e.curves_after), (3, 3))
        for f in res.frames:
            c = 0.5 * f.sample_time
            loops, segments = grid_segments(c)
            self.assertEqual(sum(1 for l in f.loops if l.closed), loops)
            self.assertEqual(sum(1 for l in f.loops if not l.closed), segments)
            self.assertEqual(segments, 3)
            for l in f.loops:
                for p in l.points:
                    self.assertLess(abs(p.z - monkey(p.x, p.y)), 1e-7)
                    self.assertLess(abs(p.z - c), 1e-7)


if __name__ == "__main__":
    unittest.main()
