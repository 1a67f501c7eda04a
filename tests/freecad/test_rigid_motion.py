"""Rigid motions in the macro API and in a Track document: a plate turning against a sphere
(events at the analytic angles), a sphere following keyframed placements through a plane, a
Rotation Track that survives save and reopen, and the refusals."""

import math
import os
import unittest

import FreeCAD
import Part

import Tracer

C, RS = FreeCAD.Vector(1.2, 0, 0.3), 0.5
# Plate x = 0, y, z in [0, 2], turning once about z over [0, 1] (theta = 2 pi t): the plane
# touches the sphere inside the plate where 1.2 |cos theta| = 0.5 with theta in (pi, 2 pi);
# the circle reaches the plate's edge z = 0 where |cos theta| = 1/3 (see the gtest
# RigidTrack.PlateRotatingAgainstASphere).
EXACT = [("create", (math.pi + math.acos(5 / 12)) / (2 * math.pi)),
         ("loop_opens", (math.pi + math.acos(1 / 3)) / (2 * math.pi)),
         ("segment_closes", (2 * math.pi - math.acos(1 / 3)) / (2 * math.pi)),
         ("annihilate", (2 * math.pi - math.acos(5 / 12)) / (2 * math.pi))]
TURN = FreeCAD.Rotation(FreeCAD.Vector(0, 1, 0), -90)  # makePlane(2, 2) turned to face x


def plate_shape():
    plate = Part.makePlane(2, 2)
    plate.Placement = FreeCAD.Placement(FreeCAD.Vector(), TURN)
    return plate


class RigidMotionApi(unittest.TestCase):
    def test_plate_rotating_against_a_sphere(self):
        tr = Tracer.Tracker(plate_shape().Faces[0], Part.makeSphere(RS, C).Faces[0],
                            fieldA=Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 360),
                            t0=0, t1=1, tolerance=1e-8)
        res = tr.run(frames=25)
        self.assertEqual([e.kind for e in res.events], [k for k, _ in EXACT])
        for e, (_, t) in zip(res.events, EXACT):
            self.assertAlmostEqual(e.time, t, delta=1e-9)
        for f in res.frames:
            th = 2 * math.pi * f.sample_time
            n = FreeCAD.Vector(math.cos(th), math.sin(th), 0)
            d = C.dot(n)
            for loop in f.loops:
                rho, centre = math.sqrt(RS * RS - d * d), C - n * d
                for p in loop.points:
                    self.assertLess(abs((p - centre).Length - rho), 1e-7)
                    self.assertLess(abs(p.dot(n)), 1e-7)

    def test_keyframed_sphere_through_a_plane(self):
        # A sphere on the z axis, descending through z = 0 while turning about z: each Chasles
        # screw is about the z axis, so the centre's height is piecewise linear in t.
        times, heights, turns = [0, 0.4, 0.7, 1], [1.5, 0.6, -0.2, -1.5], [0, 50, 120, 200]
        # (Tilted by 40 degrees about x, so that the sphere touches the plane away from its
        # poles: the keyframed chain's times are what this checks; poles first are
        # test_objects' and pole_test's.)
        tilt = FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 40)
        keys = [FreeCAD.Placement(FreeCAD.Vector(0, 0, z), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), a).multiply(tilt))
                for z, a in zip(heights, turns)]
        sphere = Part.makeSphere(0.5)
        sphere.Placement = keys[0]
        plane = Part.makePlane(4, 4, FreeCAD.Vector(-2, -2, 0))
        tr = Tracer.Tracker(sphere.Faces[0], plane.Faces[0], fieldA=Tracer.Placements(times, keys))
        res = tr.run(frames=21)

        def height(t):
            for j in range(3):
                if t <= times[j + 1]:
                    return heights[j] + (heights[j + 1] - heights[j]) * (t - times[j]) / (times[j + 1] - times[j])
            return heights[-1]

        self.assertEqual([e.kind for e in res.events], ["create", "annihilate"])
        self.assertAlmostEqual(res.events[0].time, 0.4 + 0.3 * 0.1 / 0.8, delta=1e-9)
        self.assertAlmostEqual(res.events[1].time, 0.7 + 0.3 * 0.3 / 1.3, delta=1e-9)
        for f in res.frames:
            z = height(f.sample_time)
            self.assertEqual(len(f.loops), 1 if abs(z) < 0.5 else 0, f.time)
            for loop in f.loops:
                for p in loop.points:
                    self.assertLess(abs(math.hypot(p.x, p.y) - math.sqrt(0.25 - z * z)), 1e-7)

    def test_refusals(self):
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(), 30)
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 0)
        with self.assertRaises(Tracer.InvalidInputError) as cm:
            Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 30,
                            deformation=Tracer.Translation(FreeCAD.Vector(1, 0, 0)))
        self.assertIn("Screw", str(cm.exception))
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Placements([0], [FreeCAD.Placement()])
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Placements([0, 1], [FreeCAD.Placement(), "not a placement"])
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Placements([0, 0], [FreeCAD.Placement(), FreeCAD.Placement()])
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.Screw(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 0, 0)
        # A plane turning about its own normal slides in itself.
        with self.assertRaises(Tracer.DegenerateGeometryError):
            Tracer.Tracker(Part.makePlane(2, 2).Faces[0], Part.makeSphere(1).Faces[0],
                           fieldA=Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 90))


class RotationTrackDocument(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerRigidTest")
        self.plate = self.doc.addObject("Part::Plane", "Plate")
        self.plate.Length, self.plate.Width = 2, 2
        self.plate.Placement = FreeCAD.Placement(FreeCAD.Vector(), TURN)
        self.sphere = self.doc.addObject("Part::Sphere", "Sphere")
        self.sphere.Radius = RS
        self.sphere.Placement.Base = C
        self.doc.recompute()

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def test_rotation_track_survives_save_and_reopen(self):
        track = Tracer.makeTrack(self.doc, faces=[(self.plate, "Face1"), (self.sphere, "Face1")],
                                 fields=[Tracer.Rotation(FreeCAD.Vector(), FreeCAD.Vector(0, 0, 1), 360),
                                         Tracer.Static()], frames=13, tolerance=1e-8)
        self.assertTrue(track.isValid())
        self.assertEqual(track.FieldA, "Rotation")
        events = Tracer.events_of(track)
        self.assertEqual([e["kind"] for e in events], [k for k, _ in EXACT])
        for e, (_, t) in zip(events, EXACT):
            self.assertAlmostEqual(e["time"], t, delta=1e-9)
        track.Time = 0.7  # the curve at exactly that time, the plate turned by 252 degrees
        self.doc.recompute()
        th = 2 * math.pi * 0.7
        n = FreeCAD.Vector(math.cos(th), math.sin(th), 0)
        for v in track.Shape.Vertexes:
            self.assertLess(abs(v.Point.dot(n)), 1e-6)
        out = os.environ.get("TRACER_TEST_OUT", "/tmp")
        os.makedirs(out, exist_ok=True)
        path = os.path.join(out, "rigid_rotation_track.FCStd")
        saved = list(track.Events)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        track = self.doc.getObject("Track")
        self.assertEqual(track.FieldA, "Rotation")
        self.assertEqual(track.AngleA, 360)
        self.assertEqual(track.AxisA, FreeCAD.Vector(0, 0, 1))
        self.assertEqual(list(track.Events), saved)
        track.touch()
        self.doc.recompute()
        self.assertTrue(track.isValid())
        self.assertEqual(len(track.Events), len(saved))
        for a, b in zip(Tracer.events_of(track), events):
            self.assertEqual(a["kind"], b["kind"])
            self.assertAlmostEqual(a["time"], b["time"], delta=1e-9)

    def test_placements_track_keeps_its_keyframes(self):
        # Three turns of 120 degrees about z: each keyframe's screw is the third of the Rotation.
        keys = [FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), a)).multiply(
            self.plate.Placement) for a in (0, 120, 240, 360)]
        times = [0, 1 / 3, 2 / 3, 1]
        track = Tracer.makeTrack(self.doc, faces=[(self.plate, "Face1"), (self.sphere, "Face1")],
                                 fields=[Tracer.Placements(times, keys), Tracer.Static()], frames=5,
                                 tolerance=1e-8)
        self.assertTrue(track.isValid())
        self.assertEqual(list(track.KeyTimesA), times)
        self.assertEqual(len(track.KeyPlacementsA), 4)
        # The same motion as the Rotation: the same events.
        self.assertEqual([e["kind"] for e in Tracer.events_of(track)], [k for k, _ in EXACT])
        for e, (_, t) in zip(Tracer.events_of(track), EXACT):
            self.assertAlmostEqual(e["time"], t, delta=1e-9)


if __name__ == "__main__":
    unittest.main()
