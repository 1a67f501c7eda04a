"""Document tests of the Track feature (Tracer.makeTrack): frame sketches, 3D curves, the
event sheet, recompute on a changed source, save and reopen, undo, and failure."""

import math
import os
import tempfile
import unittest

import FreeCAD
import Part

import Tracer

R, r = 2.0, 0.7
AXIS = FreeCAD.Vector(0, -math.sin(math.radians(30)), math.cos(math.radians(30)))
EXACT = [(0.075, "create"), (0.425, "split"), (0.575, "merge"), (0.925, "annihilate")]


def torus_distance(p, t):
    q = p - FreeCAD.Vector(0, 0, 2 - 4 * t)
    h = q.dot(AXIS)
    return abs(math.hypot((q - AXIS * h).Length - R, h) - r)


def exact_loops(t, lift=0.0):
    """Loops of the scenario with the plane raised by `lift` (events move by -lift / 4)."""
    s = t + lift / 4
    if s < 0.075 or s > 0.925:
        return 0
    return 2 if 0.425 < s < 0.575 else 1


class TrackDocument(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerTrackTest")
        self.doc.UndoMode = 1
        self.torus = self.doc.addObject("Part::Torus", "Torus")
        self.torus.Radius1, self.torus.Radius2 = R, r
        self.torus.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 2), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), AXIS))
        self.plane = self.doc.addObject("Part::Plane", "Plane")
        self.plane.Length = self.plane.Width = 8
        self.plane.Placement.Base = FreeCAD.Vector(-4, -4, 0)
        self.doc.recompute()

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def make(self, frames=21, **kw):
        return Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1"), (self.plane, "Face1")],
                                fields=[Tracer.Translation(FreeCAD.Vector(0, 0, -4)), Tracer.Static()],
                                t0=0.0, t1=1.0, frames=frames, tolerance=1e-7, **kw)

    def check_frames(self, track, lift=0.0):
        self.assertEqual(len(track.Frames), track.FrameCount)
        for i, sketch in enumerate(track.Frames):
            t = i / (track.FrameCount - 1)
            self.assertTrue(sketch.Label.startswith(f"{track.Label} t={t:.3f}"), sketch.Label)
            self.assertAlmostEqual(sketch.TracerTime, t, places=12)
            if min(abs(t + lift / 4 - e) for e, _ in EXACT) < 1e-9:
                continue  # the curves at an event's time are degenerate
            self.assertEqual(len(sketch.Geometry), exact_loops(t, lift), f"t={t}")
            if not sketch.Geometry:
                continue
            # Plane sections: the sketch lies in the plane z = lift.
            self.assertEqual(sketch.TracerSpace, "3D")
            normal = sketch.Placement.Rotation.multVec(FreeCAD.Vector(0, 0, 1))
            self.assertAlmostEqual(abs(normal.z), 1.0, places=9)
            self.assertAlmostEqual(sketch.Placement.Base.z, lift, places=7)
            for g in sketch.Geometry:
                self.assertIsInstance(g, Part.BSplineCurve)
                a, b = g.FirstParameter, g.LastParameter
                for k in range(60):
                    p = sketch.Placement.multVec(g.value(a + (b - a) * (k + 0.5) / 60))
                    self.assertLessEqual(torus_distance(p, t), 1e-7, f"t={t}")
                    self.assertAlmostEqual(p.z, lift, delta=1e-7)
        for i, curves in enumerate(track.Curves):
            # (a frame at a creation's very time holds the contact point: a sketch point, no edge)
            self.assertEqual(len(curves.Shape.Edges), len([g for g in track.Frames[i].Geometry if not isinstance(g, Part.Point)]))

    def test_frames_events_and_sheet(self):
        track = self.make()
        self.check_frames(track)
        events = Tracer.events_of(track)
        self.assertEqual([e["kind"] for e in events], [k for _, k in EXACT])
        for e, (t, _) in zip(events, EXACT):
            self.assertAlmostEqual(e["time"], t, delta=1e-9)
        sheet = track.EventSheet
        self.assertEqual(sheet.get("A1"), "Time")
        for row, (t, kind) in enumerate(EXACT, start=2):
            self.assertAlmostEqual(float(sheet.get(f"A{row}")), t, delta=1e-9)
            self.assertEqual(sheet.get(f"B{row}"), kind)
            self.assertAlmostEqual(float(sheet.get(f"E{row}")), 0.0, delta=1e-9)  # on the plane
        self.assertTrue(os.path.exists(track.Timeline), track.Timeline)  # matplotlib ships with FreeCAD

    def test_every_frame_vouched_for(self):
        track = self.make()
        self.assertEqual(list(track.UnverifiedTimes), [])
        self.assertEqual(track.Fallbacks, 0)
        self.assertFalse(any("(unverified)" in f.Label for f in track.Frames))

    def test_unverified_frames_are_marked(self):
        # A sphere whose surface passes through a cone's apex at t = 0.4 (a frame time) while
        # the cone grows by a normal offset (its apex opens into a circle, where no apex event
        # is found: README, limits): the seeding cannot march the curve there, and the Track
        # says so. (A static cone's apex is an event now, and those frames are verified.)
        cone = self.doc.addObject("Part::Feature", "Cone")
        cone.Shape = Part.makeCone(0, 1, 2)
        ball = self.doc.addObject("Part::Feature", "Ball")
        d = FreeCAD.Vector(-1, -0.3, 0.2).normalize()
        L = cone.Shape.Faces[0].BoundBox.DiagonalLength
        r = 0.25 * L
        start = d * (L + r)
        ball.Shape = Part.makeSphere(r, start)
        self.doc.recompute()
        track = Tracer.makeTrack(self.doc, faces=[(cone, "Face1"), (ball, "Face1")],
                                 fields=[Tracer.NormalOffset(0.05), Tracer.Translation(start * -2)], frames=41)
        res = Tracer.Tracker(cone.Shape.Faces[0], ball.Shape.Faces[0], fieldA=Tracer.NormalOffset(0.05),
                             fieldB=Tracer.Translation(start * -2)).run(frames=41)
        unverified = [f.time for f in res.frames if not f.verified]
        self.assertTrue(unverified)
        self.assertEqual(list(track.UnverifiedTimes), unverified)
        marked = [f.TracerTime for f in track.Frames if f.Label.endswith("(unverified)")]
        self.assertEqual(marked, unverified)
        self.assertGreater(track.Fallbacks, 0)

    def test_time_shows_the_curves_at_that_time(self):
        track = self.make(frames=5)
        track.Time = 0.5
        self.assertEqual(len(track.Shape.Edges), 2)
        for edge in track.Shape.Edges:
            for k in range(50):
                p = edge.valueAt(edge.FirstParameter + (edge.LastParameter - edge.FirstParameter) * k / 50)
                self.assertLessEqual(torus_distance(p, 0.5), 1e-7)
        track.Time = 0.3
        self.assertEqual(len(track.Shape.Edges), 1)

    def test_changing_a_source_face_recomputes(self):
        track = self.make(frames=11)
        self.plane.Placement.Base = FreeCAD.Vector(-4, -4, 0.1)
        self.doc.recompute()
        self.check_frames(track, lift=0.1)
        events = Tracer.events_of(track)
        self.assertAlmostEqual(events[0]["time"], 0.075 - 0.1 / 4, delta=1e-9)

    def test_save_close_reopen(self):
        track = self.make(frames=11)
        path = os.path.join(os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir()), "track_reopen.FCStd")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        labels = [s.Label for s in track.Frames]
        events = list(track.Events)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        track = self.doc.getObject("Track")
        self.assertEqual([s.Label for s in track.Frames], labels)
        self.assertEqual(list(track.Events), events)
        self.assertEqual(track.FieldA, "Translation")
        self.assertEqual(track.VectorA, FreeCAD.Vector(0, 0, -4))
        self.assertEqual(track.FaceA[0].Name, "Torus")
        self.torus, self.plane = self.doc.getObject("Torus"), self.doc.getObject("Plane")
        track.touch()
        self.doc.recompute()
        self.assertTrue(track.isValid())
        self.check_frames(track)

    def test_non_planar_loops_go_into_the_uv_plane_of_face_a(self):
        # A sphere of radius 0.8 sinks onto the static torus's top: the loops are not planar.
        # (Its axis is horizontal; the first contact, at the frame t = 0.1, is a sketch holding
        # the contact point only, in 3D.)
        sphere = self.doc.addObject("Part::Sphere", "Sphere")
        sphere.Radius = 0.8
        torus = self.doc.addObject("Part::Torus", "Flat")
        torus.Radius1, torus.Radius2 = R, r
        sphere.Placement = FreeCAD.Placement(FreeCAD.Vector(R, 0, 1.6), FreeCAD.Rotation(FreeCAD.Vector(0, 1, 0), 90))
        self.doc.recompute()
        track = Tracer.makeTrack(self.doc, faces=[(torus, "Face1"), (sphere, "Face1")],
                                 fields=[Tracer.Static(), Tracer.Translation(FreeCAD.Vector(0, 0, -1))],
                                 t0=0.0, t1=0.5, frames=6, tolerance=1e-7)
        face = torus.Shape.Faces[0]
        seen = 0
        for sketch in track.Frames:
            if not sketch.Geometry or all(isinstance(g, Part.Point) for g in sketch.Geometry):
                continue
            seen += 1
            self.assertEqual(sketch.TracerSpace, "uv A")
            self.assertIn("(uv of A)", sketch.Label)
            centre = FreeCAD.Vector(R, 0, 1.6 - sketch.TracerTime)
            for g in sketch.Geometry:
                for k in range(40):
                    uv = g.value(g.FirstParameter + (g.LastParameter - g.FirstParameter) * k / 40)
                    # Between samples the uv interpolant is only close to the true curve.
                    self.assertAlmostEqual((face.valueAt(uv.x, uv.y) - centre).Length, 0.8, delta=5e-3)
        self.assertGreater(seen, 2)
        # The first contact, at t = 0.1 (sphere bottom 1.6 - 0.8 - t = torus top 0.7), creates a loop.
        events = Tracer.events_of(track)
        self.assertEqual(events[0]["kind"], "create")
        self.assertAlmostEqual(events[0]["time"], 0.1, delta=1e-9)

    def test_undo_restores_the_document(self):
        before = sorted(o.Name for o in self.doc.Objects)
        self.make(frames=5)
        self.assertGreater(len(self.doc.Objects), len(before))
        self.doc.undo()
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), before)

    def test_failure_leaves_the_document_unchanged(self):
        before = sorted(o.Name for o in self.doc.Objects)
        with self.assertRaises(Tracer.DegenerateGeometryError):
            Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1"), (self.plane, "Face1")],
                             fields=[Tracer.Static(), Tracer.Translation(FreeCAD.Vector(1, 0, 0))])
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), before)
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1")], fields=[Tracer.Static()])
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.makeTrack(self.doc, faces=[(self.torus, "Face9"), (self.plane, "Face1")],
                             fields=[Tracer.Static(), Tracer.Static()])
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), before)


if __name__ == "__main__":
    unittest.main()
