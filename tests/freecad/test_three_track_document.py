"""Document tests of a three-face Track (Tracer.makeTrack with three faces): the curves of each
pair in the frame sketches and 3D curves, the triple points as common vertices of the pairs'
curves and as point features, the event sheet, save and reopen, undo, and failure.

Three planes, one moving (most checks: fast): A is z = 0, B is x = 0.3 + 0.1 y, C is
y - z = -1 moving by U = (0, 1, 0.2) t, so at time t C is y - z = -1 + 0.8 t. Each pair meets
in a straight line and the three in the triple point (0.3 + 0.1 y, y, 0), y = -1 + 0.8 t.
Three spheres (one Track for the module: the triple event search takes 20 to 45 s): the
scenario of test_three_surfaces.py, whose closed forms give the triple points and the times
of the triple events.
"""

import math
import os
import tempfile
import unittest

import FreeCAD
import Part

import Tracer
from test_three_surfaces import DIRECTION, RC, centre_c, exact_triple_events, exact_triple_points, spheres_meet

V = FreeCAD.Vector
PLANES = {"A": (V(0, 0, 0), V(0, 0, 1)), "B": (V(0.3, 0, 0), V(1, -0.1, 0)), "C": (V(0, -1, 0), V(0, 1, -1))}
MOTION_C = V(0, 1, 0.2)
SPHERES = {"A": (V(0, 0, 0), 1.0), "B": (V(1.2, 0, 0), 1.0)}


def plane_distance(name, p, t):
    """Distance of p from plane `name` at time t (C moved by t MOTION_C)."""
    origin, normal = PLANES[name]
    if name == "C":
        origin = origin + MOTION_C * t
    return abs((p - origin).dot(normal)) / normal.Length


def planes_triple_point(t):
    y = -1 + 0.8 * t
    return V(0.3 + 0.1 * y, y, 0)


def sphere_distance(name, p, t):
    centre, r = (centre_c(t), RC) if name == "C" else SPHERES[name]
    return abs((p - centre).Length - r)


def edge_points(edge, n=25):
    a, b = edge.FirstParameter, edge.LastParameter
    return [edge.valueAt(a + (b - a) * k / (n - 1)) for k in range(n)]


def touching(shape, point, tol=1e-9):
    """(edges of `shape` with an end within tol of point, those end vertices)."""
    edges, vertices = [], []
    for e in shape.Edges:
        ends = [v for v in e.Vertexes if (v.Point - point).Length < tol]
        if ends:
            edges.append(e)
            vertices += ends
    return edges, vertices


class Checks:
    def check_shared_vertex(self, shape, point, edges_expected, tol=1e-9):
        """Every pair's edges through a triple point end on one vertex there."""
        edges, vertices = touching(shape, point, tol)
        self.assertEqual(len(edges), edges_expected, point)
        self.assertTrue(all(v.isSame(vertices[0]) for v in vertices), "the pairs' edges share the vertex")


class ThreePlanesTrack(unittest.TestCase, Checks):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerThreeTrackTest")
        self.doc.UndoMode = 1
        self.faces = {}
        for name, (origin, normal) in PLANES.items():
            obj = self.doc.addObject("Part::Feature", f"Plane{name}")
            obj.Shape = Part.Plane(origin, normal).toShape(-4, 4, -4, 4)
            self.faces[name] = obj
        self.doc.recompute()

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def make(self, frames=6, **kw):
        return Tracer.makeTrack(self.doc, faces=[(self.faces[k], "Face1") for k in "ABC"],
                                fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(MOTION_C)],
                                t0=0.0, t1=1.0, frames=frames, tolerance=1e-7, **kw)

    def check_track(self, track):
        self.assertEqual(len(track.Frames), track.FrameCount)
        self.assertEqual(len(track.Curves), track.FrameCount)
        self.assertEqual(len(track.TriplePoints), track.FrameCount)
        face_a = self.faces["A"].Shape.Faces[0]
        for i, (sketch, curves, points) in enumerate(zip(track.Frames, track.Curves, track.TriplePoints)):
            t = i / (track.FrameCount - 1)
            exact = planes_triple_point(t)
            self.assertTrue(points.Label.startswith(f"{track.Label} triple points t={t:.3f}"), points.Label)
            # The triple point feature: one vertex at the exact point.
            self.assertEqual(len(points.Shape.Vertexes), 1, t)
            self.assertLess((points.Shape.Vertexes[0].Point - exact).Length, 1e-7, t)
            # Every pair's line runs through the triple point: two edges per pair, on both planes.
            pairs = list(curves.TracerPairs)
            self.assertEqual(sorted(pairs), ["A-B", "A-B", "A-C", "A-C", "B-C", "B-C"], t)
            for name, edge in zip(pairs, curves.Shape.Edges):
                for p in edge_points(edge):
                    for face in name.split("-"):
                        self.assertLess(plane_distance(face, p, t), 1e-7, (t, name, face))
            # ... and the six edges meet in one vertex, the triple point of the point feature.
            self.check_shared_vertex(curves.Shape, points.Shape.Vertexes[0].Point, 6)
            # The sketch: in face A's (u, v) plane, with the curves on A (A-B, A-C) and the
            # triple point as a construction point.
            self.assertEqual(sketch.TracerSpace, "uv A")
            self.assertIn("(uv of A)", sketch.Label)
            self.assertEqual(sorted(sketch.TracerPairs), ["A-B", "A-B", "A-C", "A-C", "triple"], t)
            for name, g in zip(sketch.TracerPairs, sketch.Geometry):
                if name == "triple":
                    self.assertIsInstance(g, Part.Point)
                    self.assertLess((face_a.valueAt(g.X, g.Y) - exact).Length, 1e-7, t)
                    continue
                for k in range(20):
                    uv = g.value(g.FirstParameter + (g.LastParameter - g.FirstParameter) * k / 19)
                    self.assertLess(plane_distance(name[-1], face_a.valueAt(uv.x, uv.y), t), 1e-7, (t, name))
            triple = sketch.TracerPairs.index("triple")
            self.assertTrue(sketch.getConstruction(triple))
            ends = [g.value(g.FirstParameter) for n, g in zip(sketch.TracerPairs, sketch.Geometry) if n != "triple"]
            ends += [g.value(g.LastParameter) for n, g in zip(sketch.TracerPairs, sketch.Geometry) if n != "triple"]
            uv = V(sketch.Geometry[triple].X, sketch.Geometry[triple].Y, 0)
            self.assertEqual(sum(1 for e in ends if (e - uv).Length < 1e-9), 4, "the sketch's curves meet there")

    def test_api_loops_share_the_triple_point(self):
        faces = {k: o.Shape.Faces[0] for k, o in self.faces.items()}
        res = Tracer.Tracker(faces["A"], faces["B"], faceC=faces["C"], fieldC=Tracer.Translation(MOTION_C),
                             t0=0.0, t1=1.0).run(frames=3)
        for f in res.frames:
            (tp,) = f.triple_points
            for loop in f.loops:
                self.assertEqual(len(loop.vertices), 1, loop)
                k, ident = loop.vertices[0]
                self.assertEqual(ident, tp.id)
                self.assertLess((loop.points[k] - tp.point).Length, 1e-9)
                self.assertTrue(0 < k < len(loop.points) - 1, "inside the segment, between its samples")
                # Sample order along the line: the triple point lies between its neighbours.
                before, after = loop.points[k - 1] - tp.point, loop.points[k + 1] - tp.point
                self.assertLess(before.dot(after), 0)
                for name, uv in zip(loop.pair, (loop.uv_a[k], loop.uv_b[k])):
                    on = faces[name].valueAt(*uv) + (MOTION_C * f.time if name == "C" else V())
                    self.assertLess((on - tp.point).Length, 1e-7, (f.time, name))
            self.assertLess((tp.point - planes_triple_point(f.time)).Length, 1e-7)
            i = res.frames.index(f)
            self.check_shared_vertex(res.shape(i), tp.point, 6)

    def test_frames_curves_and_triple_points(self):
        track = self.make()
        self.assertEqual(track.FieldC, "Translation")
        self.assertEqual(track.VectorC, MOTION_C)
        self.check_track(track)
        # Pair events only (none here: the lines stay inside the faces); no triple event.
        self.assertFalse(any(e["kind"].startswith("triple") for e in Tracer.events_of(track)))
        self.assertEqual(track.EventSheet.get("L1"), "Pair")

    def test_time_shows_all_pairs_and_the_triple_point(self):
        track = self.make(frames=3)
        track.Time = 0.35
        exact = planes_triple_point(0.35)
        self.assertEqual(len(track.Shape.Edges), 6)
        for edge in track.Shape.Edges:
            p = edge.valueAt(0.5 * (edge.FirstParameter + edge.LastParameter))
            self.assertEqual(sum(plane_distance(k, p, 0.35) < 1e-7 for k in "ABC"), 2, "on two of the planes")
        vertex = min(track.Shape.Vertexes, key=lambda v: (v.Point - exact).Length)
        self.assertLess((vertex.Point - exact).Length, 1e-7)
        self.check_shared_vertex(track.Shape, vertex.Point, 6)

    def test_save_close_reopen(self):
        track = self.make(frames=5)
        path = os.path.join(os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir()), "three_track_reopen.FCStd")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        labels = [s.Label for s in track.Frames] + [p.Label for p in track.TriplePoints]
        events = list(track.Events)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        self.faces = {k: self.doc.getObject(f"Plane{k}") for k in "ABC"}
        track = self.doc.getObject("Track")
        self.assertEqual([s.Label for s in track.Frames] + [p.Label for p in track.TriplePoints], labels)
        self.assertEqual(list(track.Events), events)
        self.assertEqual(track.FaceC[0].Name, "PlaneC")
        self.assertEqual((track.FieldC, track.VectorC), ("Translation", MOTION_C))
        self.check_track(track)
        track.touch()
        self.doc.recompute()
        self.assertTrue(track.isValid())
        self.assertEqual(len(self.doc.Objects), 3 + 1 + 3 * 5 + 1)  # faces, Track, per frame 3, sheet
        self.check_track(track)

    def test_a_two_face_document_of_an_older_version_loads(self):
        # A Track saved before the third face: none of the C properties, nor TriplePoints.
        track = Tracer.makeTrack(self.doc, faces=[(self.faces["A"], "Face1"), (self.faces["B"], "Face1")],
                                 fields=[Tracer.Static(), Tracer.Translation(V(1, 0, 0))], frames=3)
        for name in ("FaceC", "FieldC", "VectorC", "TargetC", "DistanceC", "TriplePoints"):
            track.removeProperty(name)
        path = os.path.join(os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir()), "two_face_old.FCStd")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        track = self.doc.getObject("Track")
        for name in ("FaceC", "FieldC", "TriplePoints"):
            self.assertIn(name, track.PropertiesList)
        self.assertEqual((track.FieldC, list(track.TriplePoints)), ("Static", []))
        track.touch()
        self.doc.recompute()
        self.assertTrue(track.isValid())
        for i, curves in enumerate(track.Curves):  # the line z = 0, x = 0.3 + 0.1 y + t
            (edge,) = curves.Shape.Edges
            for p in edge_points(edge):
                self.assertAlmostEqual(p.z, 0.0, delta=1e-7)
                self.assertAlmostEqual(p.x, 0.3 + 0.1 * p.y + i / 2, delta=1e-7)
        self.assertEqual(track.EventSheet.get("K1"), "Boundary")
        self.assertEqual(track.EventSheet.getContents("L1"), "")  # a two-face sheet has no Pair column

    def test_dropping_the_third_face_makes_a_two_face_track(self):
        track = self.make(frames=3)
        points = [p.Name for p in track.TriplePoints]
        track.FaceC = None
        track.FieldB, track.VectorB = "Translation", V(1, 0, 0)  # something must move
        self.doc.recompute()
        self.assertTrue(track.isValid())
        self.assertEqual(list(track.TriplePoints), [])
        self.assertTrue(all(self.doc.getObject(n) is None for n in points))
        for i, curves in enumerate(track.Curves):  # the line A-B alone, uncut: z = 0, x = 0.3 + 0.1 y + t
            (edge,) = curves.Shape.Edges
            for p in edge_points(edge):
                self.assertAlmostEqual(p.z, 0.0, delta=1e-7)
                self.assertAlmostEqual(p.x, 0.3 + 0.1 * p.y + i / 2, delta=1e-7)
        self.assertEqual(track.EventSheet.getContents("L1"), "")

    def test_undo_restores_the_document(self):
        before = sorted(o.Name for o in self.doc.Objects)
        self.make(frames=3)
        self.assertEqual(len(self.doc.Objects), len(before) + 1 + 3 * 3 + 1)
        self.doc.undo()
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), before)

    def test_failure_leaves_the_document_unchanged(self):
        before = sorted(o.Name for o in self.doc.Objects)
        faces = [(self.faces[k], "Face1") for k in "ABC"]
        with self.assertRaisesRegex(Tracer.InvalidInputError, "static"):
            Tracer.makeTrack(self.doc, faces=faces, fields=[Tracer.Static()] * 3)
        with self.assertRaisesRegex(Tracer.InvalidInputError, "one field per face"):
            Tracer.makeTrack(self.doc, faces=faces, fields=[Tracer.Static(), Tracer.Translation(MOTION_C)])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "Face9"):
            Tracer.makeTrack(self.doc, faces=faces[:2] + [(self.faces["C"], "Face9")],
                             fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(MOTION_C)])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "given twice"):
            Tracer.makeTrack(self.doc, faces=faces[:2] + faces[:1],
                             fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(MOTION_C)])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "three different faces"):
            a = self.faces["A"].Shape.Faces[0]
            Tracer.Tracker(a, self.faces["B"].Shape.Faces[0], faceC=self.faces["A"].Shape.Faces[0],
                           fieldC=Tracer.Translation(MOTION_C))
        with self.assertRaisesRegex(Tracer.InvalidInputError, "two or three faces"):
            Tracer.makeTrack(self.doc, faces=faces + faces[:1], fields=[Tracer.Static()] * 4)
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), before)


class ThreeSpheresTrack(unittest.TestCase, Checks):
    """One Track of the three spheres for the whole class (the triple event search is slow):
    the document is made in setUpClass and closed in tearDownClass."""

    T0, T1, FRAMES = 0.1, 0.6, 6  # the first triple_create (0.135) and the triple_annihilate (0.532)

    @classmethod
    def setUpClass(cls):
        cls.doc = FreeCAD.newDocument("TracerThreeSpheresTest")
        shapes = {"A": Part.makeSphere(1.0, V(0, 0, 0), V(0.1, 0.2, 1)),
                  "B": Part.makeSphere(1.0, V(1.2, 0, 0), V(0, 0.3, 1)),
                  "C": Part.makeSphere(RC, centre_c(0.0), V(1, 0, 0))}
        faces = []
        for name, shape in shapes.items():
            obj = cls.doc.addObject("Part::Feature", f"Sphere{name}")
            obj.Shape = shape
            faces.append((obj, "Face1"))
        cls.doc.recompute()
        cls.track = Tracer.makeTrack(cls.doc, faces=faces,
                                     fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(DIRECTION * 2.4)],
                                     t0=cls.T0, t1=cls.T1, frames=cls.FRAMES, tolerance=1e-7)

    @classmethod
    def tearDownClass(cls):
        FreeCAD.closeDocument(cls.doc.Name)

    def times(self):
        return [self.T0 + (self.T1 - self.T0) * k / (self.FRAMES - 1) for k in range(self.FRAMES)]

    def test_triple_points_on_all_three_spheres(self):
        seen = 0
        for t, points, curves in zip(self.times(), self.track.TriplePoints, self.track.Curves):
            exact = exact_triple_points(t)
            found = [v.Point for v in points.Shape.Vertexes]
            self.assertEqual(len(found), len(exact), t)
            for p in found:
                self.assertLess(min((p - q).Length for q in exact), 1e-7, t)
                for name in "ABC":
                    self.assertLess(sphere_distance(name, p, t), 1e-7, (t, name))
                # Each pair's circle is cut there: two arcs of each pair end on one vertex.
                self.check_shared_vertex(curves.Shape, p, 6)
            seen += len(found)
        self.assertGreater(seen, 0)

    def test_each_pairs_curves_lie_on_its_spheres(self):
        for t, curves in zip(self.times(), self.track.Curves):
            pairs = list(curves.TracerPairs)
            self.assertEqual(len(pairs), len(curves.Shape.Edges))
            c = (centre_c(t), RC)
            near = any(abs((centre - c[0]).Length - (r + k * RC)) < 0.03 for centre, r in SPHERES.values() for k in (1, -1))
            if not near:  # the pairs that meet (A and B always: the circle x = 0.6)
                expected = {"A-B"} | {f"{k}-C" for k in "AB" if spheres_meet(*SPHERES[k], *c)}
                self.assertEqual(set(pairs), expected, t)
            for name, edge in zip(pairs, curves.Shape.Edges):
                for p in edge_points(edge, 12):
                    for face in name.split("-"):
                        self.assertLess(sphere_distance(face, p, t), 1e-7, (t, name, face))

    def test_triple_events_in_the_sheet(self):
        exact = [(te, k) for te, k in exact_triple_events() if self.T0 < te < self.T1]
        self.assertEqual(len(exact), 2)
        events = [e for e in Tracer.events_of(self.track) if e["kind"].startswith("triple_")]
        self.assertEqual([e["kind"] for e in events], [k for _, k in exact])
        sheet = self.track.EventSheet
        self.assertEqual([sheet.get(f"{c}1") for c in "LMN"], ["Pair", "uC", "vC"])
        rows = [r for r in range(2, 2 + len(self.track.Events)) if sheet.get(f"B{r}").startswith("triple_")]
        self.assertEqual(len(rows), 2)
        for row, e, (te, kind) in zip(rows, events, exact):
            self.assertEqual(sheet.get(f"B{row}"), kind)
            self.assertAlmostEqual(float(sheet.get(f"A{row}")), te, delta=1e-9)
            self.assertEqual(sheet.get(f"L{row}"), "A-B-C")
            p = V(*(float(sheet.get(f"{c}{row}")) for c in "CDE"))
            for name in "ABC":
                self.assertLess(sphere_distance(name, p, te), 1e-6, (kind, name))
            self.assertEqual(e["pair"], "A-B-C")
            self.assertFalse(any(math.isnan(x) for x in e["uv_a"] + e["uv_b"] + e["uv_c"]))

    def test_pair_events_name_their_faces(self):
        # C first touches A at |centre_c(t)| = 1 + RC (the A-C circle is born): an event of
        # the pair A-C whose (u, v) are in A's and C's columns, B's empty.
        events = [e for e in Tracer.events_of(self.track) if e["pair"] == "A-C"]
        created = [e for e in events if e["kind"] == "create"]
        self.assertEqual(len(created), 1, [(e["kind"], e["time"]) for e in events])
        e = created[0]
        # |(0.75, 0, 0) + DIRECTION s| = 1.5 with s = -1.6 + 2.4 t, s < 0.
        s = -math.sqrt(1.5 ** 2 - 0.75 ** 2)
        self.assertAlmostEqual(e["time"], (s + 1.6) / 2.4, delta=1e-7)
        faces = {k: self.doc.getObject(f"Sphere{k}").Shape.Faces[0] for k in "ABC"}
        self.assertLess((faces["A"].valueAt(*e["uv_a"]) - e["point"]).Length, 1e-6)
        moved = faces["C"].valueAt(*e["uv_c"]) + DIRECTION * 2.4 * e["time"]
        self.assertLess((moved - e["point"]).Length, 1e-6)
        self.assertTrue(all(math.isnan(x) for x in e["uv_b"]))
        sheet = self.track.EventSheet
        row = next(r for r in range(2, 2 + len(self.track.Events))
                   if sheet.get(f"L{r}") == "A-C" and sheet.get(f"B{r}") == "create")
        self.assertEqual([sheet.getContents(f"{c}{row}") for c in "HI"], ["", ""])
        self.assertAlmostEqual(float(sheet.get(f"F{row}")), e["uv_a"][0], places=12)
        self.assertAlmostEqual(float(sheet.get(f"M{row}")), e["uv_c"][0], places=12)


if __name__ == "__main__":
    unittest.main()
