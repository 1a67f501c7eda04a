"""Document tests of sharing a Track (issue 17): the STEP and CSV exports read back, the
compact samples file (save and reopen, documents without it), frame sketches for every k-th
frame or none, and the preferences reaching a new Track. The scenario is the demo's torus
through a plane, whose curves and event times are known exactly."""

import csv
import math
import os
import re
import shutil
import tempfile
import unittest

import FreeCAD
import Part

import Tracer
from Tracer import demo
from Tracer.features import preferences

OUT = os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir())
MOTION = FreeCAD.Vector(*demo.MOTION)
TOL = 1e-7


def off_surfaces(p, t):
    """Distance of p from the exact intersection's two surfaces (torus at t, plane z = 0)."""
    return max(demo.torus_distance(p, t), abs(p[2]))


class Share(unittest.TestCase):
    def setUp(self):
        preferences.reset()
        self.doc = FreeCAD.newDocument("TracerShareTest")
        self.torus, self.plane = demo.make_scenario(self.doc)
        self.doc.recompute()
        self.tmp = tempfile.mkdtemp(prefix="tracer_share_", dir=OUT if os.path.isdir(OUT) else None)

    def tearDown(self):
        preferences.reset()
        FreeCAD.closeDocument(self.doc.Name)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def make(self, frames=11, **kw):
        kw.setdefault("tolerance", TOL)
        return Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1"), (self.plane, "Face1")],
                                fields=[Tracer.Translation(MOTION), Tracer.Static()],
                                t0=0.0, t1=1.0, frames=frames, **kw)

    def exact_times(self, n):
        return [k / (n - 1) for k in range(n)]

    # --- STEP ------------------------------------------------------------------------------
    def check_step_compounds(self, track, compounds):
        """Each STEP compound against its frame: the same loop count as the stored samples,
        every stored sample within the tolerance of the STEP curves, and points along the STEP
        curves on the exact torus and plane (an independent truth)."""
        frames = Tracer.samples_of(track)
        self.assertEqual(len(compounds), len(frames))
        for (t, loops), compound in zip(frames, compounds):
            self.assertEqual(len(compound.Edges), len(loops), f"t={t}")
            for loop in loops:
                for p in loop.points[::7]:
                    d = Part.Vertex(FreeCAD.Vector(*p)).distToShape(compound)[0]
                    self.assertLessEqual(d, 1.01 * TOL, f"t={t}: sample {p} is {d} from the STEP curves")
            for edge in compound.Edges:
                for q in edge.discretize(40):
                    self.assertLessEqual(off_surfaces(q, t), 1.01 * TOL, f"t={t}")

    def test_step_one_file_one_named_compound_per_frame(self):
        track = self.make()
        path = os.path.join(self.tmp, "curves.step")
        self.assertEqual(Tracer.export_step(track, path), [path])
        shape = Part.read(path)
        compounds = [c for c in shape.childShapes()]
        self.check_step_compounds(track, compounds)
        with open(path) as f:
            names = re.findall(r"PRODUCT\('([^']*)'", f.read())
        self.assertEqual(names[1:], [f"Track t={t:.3f}" for t in self.exact_times(11)])

    def test_step_one_file_per_frame_without_frame_features(self):
        # No sketches nor curve features (sketch_every=0): the export runs the tracker again.
        track = self.make(sketch_every=0)
        self.assertEqual(list(track.Frames), [])
        self.assertEqual(list(track.Curves), [])
        folder = os.path.join(self.tmp, "frames")
        files = Tracer.export_step(track, folder, per_frame=True)
        self.assertEqual([os.path.basename(f) for f in files],
                         [f"Track_t={t:.3f}.step" for t in self.exact_times(11)])
        self.check_step_compounds(track, [Part.read(f) for f in files])

    def test_export_refuses_what_is_not_an_up_to_date_track(self):
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.export_step(self.torus, os.path.join(self.tmp, "x.step"))
        track = self.make(frames=3)
        track.touch()
        with self.assertRaisesRegex(Tracer.InvalidInputError, "recompute"):
            Tracer.export_events_csv(track, os.path.join(self.tmp, "x.csv"))

    def test_three_faces_step_and_csv(self):
        # Three planes, the third sliding: the pairs' lines meet at one triple point. The STEP
        # export of a Track without frame features runs the three-face tracker again; the CSV
        # has the pair and face C's columns.
        V = FreeCAD.Vector
        planes = {"A": (V(0, 0, 0), V(0, 0, 1)), "B": (V(0.3, 0, 0), V(1, -0.1, 0)), "C": (V(0, -1, 0), V(0, 1, -1))}
        objs = {}
        for name, (origin, normal) in planes.items():
            objs[name] = self.doc.addObject("Part::Feature", f"Plane{name}")
            objs[name].Shape = Part.Plane(origin, normal).toShape(-4, 4, -4, 4)
        self.doc.recompute()
        motion = V(0, 1, 0.2)
        track = Tracer.makeTrack(self.doc, faces=[(objs[k], "Face1") for k in "ABC"],
                                 fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(motion)],
                                 t0=0.0, t1=1.0, frames=3, tolerance=TOL, sketch_every=0)
        files = Tracer.export_step(track, os.path.join(self.tmp, "three"), per_frame=True)
        for (t, loops), f in zip(Tracer.samples_of(track), files):
            compound = Part.read(f)
            self.assertEqual({l.pair for l in loops}, {("A", "B"), ("A", "C"), ("B", "C")})
            self.assertGreaterEqual(len(compound.Edges), 3)
            for loop in loops:
                for p in loop.points[::9]:
                    d = Part.Vertex(FreeCAD.Vector(*p)).distToShape(compound)[0]
                    self.assertLessEqual(d, 1.01 * TOL, f"t={t}")
            # the triple point (an independent answer) is a vertex of the exported curves
            y = -1 + 0.8 * t
            exact = V(0.3 + 0.1 * y, y, 0)
            self.assertLessEqual(min((v.Point - exact).Length for v in compound.Vertexes), 1e-7)
        path = os.path.join(self.tmp, "three.csv")
        Tracer.export_events_csv(track, path)
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0][-3:], ["pair", "uC", "vC"])
        self.assertEqual([r[:2] for r in rows[1:]], [line.split(";")[:2] for line in track.Events])

    # --- CSV -------------------------------------------------------------------------------
    def test_csv_rows_are_the_events(self):
        track = self.make()
        path = os.path.join(self.tmp, "events.csv")
        self.assertEqual(Tracer.export_events_csv(track, path), 4)
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        self.assertEqual(rows[0], ["kind", "time", "x", "y", "z", "uA", "vA", "uB", "vB", "surface", "boundary"])
        events = Tracer.events_of(track)
        self.assertEqual(len(rows) - 1, len(events))
        for row, e, (t_exact, kind) in zip(rows[1:], events, demo.EXACT_EVENTS):
            self.assertEqual(row[0], e["kind"])
            self.assertEqual(row[0], kind)
            self.assertEqual(float(row[1]), e["time"])  # every digit written
            self.assertAlmostEqual(float(row[1]), t_exact, delta=1e-9)
            self.assertEqual([float(v) for v in row[2:5]], [e["point"].x, e["point"].y, e["point"].z])
            self.assertEqual((float(row[5]), float(row[6])), e["uv_a"])
            self.assertEqual((float(row[7]), float(row[8])), e["uv_b"])
            self.assertAlmostEqual(float(row[4]), 0.0, delta=1e-9)  # on the plane
            self.assertLessEqual(demo.torus_distance([float(v) for v in row[2:5]], float(row[1])), 1e-7)

    # --- the samples file ----------------------------------------------------------------------
    def test_samples_are_the_tracked_samples_and_survive_reopening(self):
        track = self.make(frames=21)
        res = Tracer.Tracker(self.torus.Shape.Faces[0], self.plane.Shape.Faces[0], fieldA=Tracer.Translation(MOTION),
                             fieldB=Tracer.Static(), t0=0.0, t1=1.0, tolerance=TOL).run(frames=21)
        stored = Tracer.samples_of(track)
        self.assertEqual([t for t, _ in stored], res.times)
        for (t, loops), frame in zip(stored, res.frames):
            self.assertEqual(len(loops), len(frame.loops))
            for got, want in zip(loops, frame.loops):
                self.assertEqual(got.closed, want.closed)
                self.assertEqual(got.pair, ("A", "B"))
                self.assertEqual(got.points.shape, want.array.shape)
                self.assertLessEqual(abs(got.points - want.array).max(), 1e-12)
                self.assertLessEqual(max(off_surfaces(p, frame.sample_time) for p in got.points), TOL)
        path = os.path.join(self.tmp, "samples.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        track = self.doc.getObject("Track")
        self.assertTrue(track.Samples.startswith(self.doc.TransientDir), (track.Samples, self.doc.TransientDir))
        again = Tracer.samples_of(track)
        self.assertEqual([t for t, _ in again], res.times)
        self.assertEqual(sum(len(l.points) for _, ls in again for l in ls),
                         sum(len(l) for f in res.frames for l in f.loops))

    def test_a_document_without_samples_opens_and_recomputes(self):
        # A Track saved before the samples file existed: no Samples property.
        track = self.make(frames=5)
        track.removeProperty("Samples")
        track.removeProperty("SketchEvery")
        path = os.path.join(self.tmp, "old.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        track = self.doc.getObject("Track")
        self.assertEqual(track.SketchEvery, 1)
        self.assertEqual(len(track.Frames), 5)
        with self.assertRaisesRegex(Tracer.InvalidInputError, "no samples"):
            Tracer.samples_of(track)
        track.Time = 0.5  # still shows any time
        self.assertEqual(len(track.Shape.Edges), 2)
        track.touch()
        self.doc.recompute()
        self.assertEqual(len(Tracer.samples_of(track)), 5)

    # --- frame sketches for every k-th frame --------------------------------------------------
    def test_every_kth_frame_gets_a_sketch(self):
        track = self.make(frames=11, sketch_every=4)
        want = [0.0, 0.4, 0.8, 1.0]  # frames 0, 4, 8 and the last
        self.assertEqual(len(track.Frames), 4)
        self.assertEqual(len(track.Curves), 4)
        for sketch, curves, t in zip(track.Frames, track.Curves, want):
            self.assertAlmostEqual(sketch.TracerTime, t, places=12)
            self.assertTrue(curves.Label.endswith(f"t={t:.3f}"), curves.Label)
            self.assertEqual(len(curves.Shape.Edges), demo.exact_loop_count(t))
        self.assertEqual(len(Tracer.samples_of(track)), 11)  # every frame's samples all the same
        track.SketchEvery = 0
        self.doc.recompute()
        self.assertEqual((len(track.Frames), len(track.Curves)), (0, 0))
        track.Time = 0.5
        self.assertEqual(len(track.Shape.Edges), 2)
        for q in track.Shape.Edges[0].discretize(30):
            self.assertLessEqual(off_surfaces(q, 0.5), 1.01 * TOL)
        with self.assertRaises(Tracer.InvalidInputError):
            self.make(frames=3, sketch_every=-2)

    def test_a_sketch_at_the_creation_time(self):
        # 1001 frames put one at t = 0.075 exactly, the torus's first touch of the plane: the
        # curve there is the contact point itself (issue 24), so the sketch holds that point
        # (on the plane, at the torus's lowest point), and the frame's curves no edge.
        track = self.make(frames=1001, sketch_every=75)
        self.assertEqual(len(track.Frames), 15)  # frames 0, 75, ..., 975 and 1000
        sketch, curves = track.Frames[1], track.Curves[1]
        self.assertAlmostEqual(sketch.TracerTime, 0.075, places=12)
        self.assertFalse(curves.Shape.Edges)
        self.assertEqual(len(sketch.Geometry), 1)
        self.assertIsInstance(sketch.Geometry[0], Part.Point)
        q = sketch.Placement.multVec(FreeCAD.Vector(sketch.Geometry[0].X, sketch.Geometry[0].Y, sketch.Geometry[0].Z))
        self.assertAlmostEqual(q.z, 0.0, delta=1e-9)
        self.assertLessEqual(off_surfaces((q.x, q.y, q.z), 0.075), 1e-7)

    # --- preferences ---------------------------------------------------------------------------
    def test_preferences_reach_a_new_track(self):
        folder = os.path.join(self.tmp, "timelines")
        for name, value in (("Frames", 7), ("Tolerance", 1e-6), ("Evolution", "eta"), ("SketchMode", "every"),
                            ("SketchEvery", 3), ("TimelinePlace", "folder"), ("TimelineFolder", folder)):
            preferences.set_value(name, value)
        track = Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1"), (self.plane, "Face1")],
                                 fields=[Tracer.Translation(MOTION), Tracer.Static()])
        self.assertEqual((track.FrameCount, track.Tolerance, track.Evolution, track.SketchEvery),
                         (7, 1e-6, "eta", 3))
        self.assertEqual([round(s.TracerTime, 12) for s in track.Frames], [0.0, 0.5, 1.0])
        self.assertEqual(os.path.dirname(track.Timeline), folder)
        self.assertTrue(os.path.isfile(track.Timeline))
        preferences.set_value("TimelinePlace", "none")
        preferences.set_value("SketchMode", "none")
        other = Tracer.makeTrack(self.doc, faces=[(self.torus, "Face1"), (self.plane, "Face1")],
                                 fields=[Tracer.Translation(MOTION), Tracer.Static()], frames=3, tolerance=TOL)
        self.assertEqual((other.Timeline, other.SketchEvery, len(other.Frames)), ("", 0, 0))

    def test_bad_stored_preferences_read_as_defaults(self):
        group = FreeCAD.ParamGet(preferences.PATH)
        group.SetInt("Frames", 0)
        group.SetString("Evolution", "nonsense")
        group.SetFloat("Tolerance", -1.0)
        self.assertEqual((preferences.value("Frames"), preferences.value("Evolution"), preferences.value("Tolerance")),
                         (21, "zeta", 1e-7))
        with self.assertRaisesRegex(ValueError, "Frames"):
            preferences.set_value("Frames", 0)
        self.assertEqual(preferences.rgb(preferences.packed((0.2, 0.4, 0.6))), (0.2, 0.4, 0.6))
        self.assertEqual(preferences.sketched_frames(10, 3), [0, 3, 6, 9])
        self.assertEqual(preferences.sketched_frames(11, 3), [0, 3, 6, 9, 10])
        self.assertEqual(preferences.sketched_frames(5, 0), [])
        self.assertEqual(preferences.sketched_frames(101, -1), list(range(101)))  # auto
        self.assertEqual(preferences.sketched_frames(1001, -1), list(range(0, 1001, 10)))
        self.assertEqual(len(preferences.sketched_frames(1002, -1)), 92)  # k = 11: 0, 11, ..., 1001 (the last)


if __name__ == "__main__":
    unittest.main()
