"""Open and trimmed faces of real solids: segments with end points on a face's boundary.

A sphere moves across the top face of Part.makeBox (exact event times from the circle of
section) and across the fillet face of a box with one filleted edge (counts of loops and
segments against a brute-force count of sign regions on a (u, v) grid of the face, made here);
the workbench's Track on such faces gives frame sketches that show the segments."""

import math
import unittest

import FreeCAD
import Part

import Tracer

RHO = math.sqrt(0.55)  # the section circle of the sphere r = 0.8 at height 0.3 above the face
BOX_EVENTS = [((1 - RHO) / 4, "boundary_create"), ((1 + RHO) / 4, "segment_closes"),
              ((3 - RHO) / 4, "loop_opens"), ((3 + RHO) / 4, "boundary_annihilate")]


def box_top(shape):
    """The face z = 2 of a 2 x 2 x 2 box, and its name."""
    for i, f in enumerate(shape.Faces):
        if isinstance(f.Surface, Part.Plane) and abs(f.CenterOfMass.z - 2) < 1e-9:
            return f, f"Face{i + 1}"
    raise AssertionError("no top face")


def fillet_face(shape):
    for i, f in enumerate(shape.Faces):
        if not isinstance(f.Surface, Part.Plane):
            return f, f"Face{i + 1}"
    raise AssertionError("no fillet face")


def circle_components(face, centre, radius, normal=FreeCAD.Vector(0, 1, 0), n=7200):
    """(loops, segments) of the circle (centre, radius, in the plane through centre normal to
    `normal`) inside the face, by Part's inside test at n points: one loop if every point is
    inside, else one segment per run of inside points."""
    e1 = normal.cross(FreeCAD.Vector(1, 0, 0) if abs(normal.x) < 0.9 else FreeCAD.Vector(0, 1, 0))
    e1.normalize()
    e2 = normal.cross(e1)
    e2.normalize()
    inside = [face.isInside(centre + e1 * (radius * math.cos(a)) + e2 * (radius * math.sin(a)), 1e-9, True)
              for a in (2 * math.pi * k / n for k in range(n))]
    if all(inside):
        return (1, 0)
    return (0, sum(1 for k in range(n) if inside[k] and not inside[k - 1]))


def grid_count(points, n, centre, radius):
    """(loops, segments) of the sphere's section of a face sampled on an n x n (u, v) grid:
    4-connected sign regions number curves + 1 on a disk-like domain, and the segments are half
    the sign changes round the perimeter. None if the count is ambiguous."""
    inside = [(p - centre).Length < radius for p in points]
    label = [-1] * len(inside)
    regions = 0
    for k in range(len(inside)):
        if label[k] >= 0:
            continue
        label[k] = regions
        stack = [k]
        while stack:
            c = stack.pop()
            i, j = divmod(c, n)
            for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                if 0 <= a < n and 0 <= b < n:
                    d = a * n + b
                    if label[d] < 0 and inside[d] == inside[c]:
                        label[d] = regions
                        stack.append(d)
        regions += 1
    ring = ([inside[j] for j in range(n)] + [inside[i * n + n - 1] for i in range(1, n)] +
            [inside[(n - 1) * n + j] for j in range(n - 2, -1, -1)] + [inside[i * n] for i in range(n - 2, 0, -1)])
    changes = sum(1 for k in range(len(ring)) if ring[k] != ring[(k + 1) % len(ring)])
    if changes % 2:
        return None
    segments = changes // 2
    loops = regions - 1 - segments
    return (loops, segments) if loops >= 0 else None


def face_grid(face, n):
    u0, u1, v0, v1 = face.ParameterRange
    return [face.valueAt(u0 + (u1 - u0) * i / (n - 1), v0 + (v1 - v0) * j / (n - 1))
            for i in range(n) for j in range(n)]


def on_boundary(face, p, tol=1e-6):
    v = Part.Vertex(p)
    return min(e.distToShape(v)[0] for e in face.Edges) <= tol


class BoxFace(unittest.TestCase):
    def setUp(self):
        self.box = Part.makeBox(2, 2, 2)
        self.top, _ = box_top(self.box)
        self.sphere = Part.makeSphere(0.8, FreeCAD.Vector(-1, 1, 2.3)).Faces[0]

    def test_events_segments_and_ends(self):
        tr = Tracer.Tracker(self.top, self.sphere, Tracer.Static(), Tracer.Translation(FreeCAD.Vector(4, 0, 0)))
        res = tr.run(frames=41)
        self.assertEqual([e.kind for e in res.events], [k for _, k in BOX_EVENTS])
        for e, (t, _) in zip(res.events, BOX_EVENTS):
            self.assertAlmostEqual(e.time, t, delta=1e-9)
            self.assertEqual(e.surface, "A")
            self.assertIn(e.boundary, ("u0", "u1", "v0", "v1"))
        segments = 0
        for f in res.frames:
            xc = -1 + 4 * f.time
            if min(abs(f.time - t) for t, _ in BOX_EVENTS) < 1e-9:
                continue
            meets = -RHO < xc < 2 + RHO
            self.assertEqual(len(f.loops), 1 if meets else 0, f"t={f.time}")
            for loop in f.loops:
                self.assertEqual(loop.closed, not (abs(xc) < RHO or abs(xc - 2) < RHO), f"t={f.time}")
                if loop.closed:
                    self.assertEqual(loop.ends, [])
                    continue
                segments += 1
                self.assertEqual(len(loop.ends), 2)
                for (surface, name), p in zip(loop.ends, (loop.points[0], loop.points[-1])):
                    self.assertEqual(surface, "A")
                    self.assertIn(name, ("u0", "u1", "v0", "v1"))
                    self.assertTrue(on_boundary(self.top, p), (f.time, p))
                    self.assertAlmostEqual(p.x, 0.0 if xc < 1 else 2.0, delta=1e-7)
                centre = FreeCAD.Vector(xc, 1, 2.3)
                for p in loop.points:
                    self.assertAlmostEqual((p - centre).Length, 0.8, delta=1e-7)
                    self.assertAlmostEqual(p.z, 2.0, delta=1e-7)
        self.assertGreater(segments, 10)
        # The boundary points found: the four tangencies of the circle with x = 0 and x = 2.
        self.assertEqual([(k, s) for _, k, s, _, _ in res.boundary_points], [("tangency", "A")] * 4)
        d = res.to_dict()
        self.assertIn("ends", d["frames"][5]["loops"][0])
        self.assertEqual(d["events"][0]["boundary"], res.events[0].boundary)

    def test_fillet_end_face_trimmed_by_an_arc(self):
        # The end face y = 0 of the box with the edge x = 0, z = 2 filleted (radius 0.5): a plane
        # face whose wire has an arc, trimmed inside its UV box. The sphere's section circle
        # sweeps across the rounded corner; every frame's curves are counted on the circle with
        # Part's own inside test of the face.
        shape = self.box.makeFillet(0.5, [self.box.Edges[1]])
        face = next(f for f in shape.Faces if isinstance(f.Surface, Part.Plane)
                    and any(isinstance(e.Curve, Part.Circle) for e in f.Edges)
                    and abs(f.CenterOfMass.y) < 1e-9)
        r, y0 = 0.6, 0.3
        c0, v = FreeCAD.Vector(-0.7, y0, 2.2), FreeCAD.Vector(2.0, 0, -1.0)
        sphere = Part.makeSphere(r, c0).Faces[0]
        res = Tracer.Tracker(face, sphere, Tracer.Static(), Tracer.Translation(v)).run(frames=41)
        rho = math.sqrt(r * r - y0 * y0)
        with_segments = 0
        names = {f"edge{i + 1}" for i in range(len(face.Edges))}
        for f in res.frames:
            centre = c0 + v * f.sample_time
            expected = circle_components(face, FreeCAD.Vector(centre.x, 0, centre.z), rho)
            loops = sum(1 for l in f.loops if l.closed)
            segs = sum(1 for l in f.loops if not l.closed)
            self.assertEqual((loops, segs), expected, f"t={f.time}")
            with_segments += segs > 0
            for l in f.loops:
                for p in l.points:
                    self.assertAlmostEqual((p - centre).Length, r, delta=1e-7)
                    self.assertAlmostEqual(p.y, 0.0, delta=1e-7)
                for (surface, name), p in zip(l.ends, (l.points[:1] + l.points[-1:]) if not l.closed else []):
                    self.assertEqual(surface, "A")
                    self.assertIn(name, names)
                    self.assertTrue(on_boundary(face, p), (f.time, p))
                    edge = face.Edges[int(name[4:]) - 1]
                    self.assertLess(edge.distToShape(Part.Vertex(p))[0], 1e-7, (f.time, name))
        self.assertGreaterEqual(with_segments, 10)
        # The arc is met: some end lies on it at some frame, and some event is on it.
        arc = next(i for i, e in enumerate(face.Edges) if isinstance(e.Curve, Part.Circle))
        self.assertTrue(any(e.boundary == f"edge{arc + 1}" for e in res.events), [(e.kind, e.boundary) for e in res.events])

    def test_plate_with_a_hole(self):
        # The top face of a box with a vertical hole: the section circle of a sphere passing
        # beside and over the hole; curves counted against Part's inside test of the face.
        plate = Part.makeBox(2, 2, 0.5).cut(Part.makeCylinder(0.3, 1, FreeCAD.Vector(1, 1, -0.2)))
        top = next(f for f in plate.Faces if isinstance(f.Surface, Part.Plane) and abs(f.CenterOfMass.z - 0.5) < 1e-9)
        self.assertEqual(len(top.Wires), 2)
        r, h = 0.5, 0.3
        c0, v = FreeCAD.Vector(-0.3, 0.75, 0.5 + h), FreeCAD.Vector(2.8, 0.4, 0)
        sphere = Part.makeSphere(r, c0).Faces[0]
        res = Tracer.Tracker(top, sphere, Tracer.Static(), Tracer.Translation(v)).run(frames=41)
        rho = math.sqrt(r * r - h * h)
        kinds = set()
        event_times = [e.time for e in res.events]
        for f in res.frames:
            centre = c0 + v * f.sample_time
            self.assertEqual(f.sample_time, f.time)
            if any(abs(t - f.time) < 1e-12 for t in event_times):
                # The circle touches the hole's edge at this very time: how it splits into
                # segments there is a convention (the touch point an end or not); its points lie
                # on the circle at the frame's own time.
                for l in f.loops:
                    for p in l.points:
                        self.assertAlmostEqual((p - FreeCAD.Vector(centre.x, centre.y, 0.5)).Length, rho, delta=1e-7)
                continue
            expected = circle_components(top, FreeCAD.Vector(centre.x, centre.y, 0.5), rho, normal=FreeCAD.Vector(0, 0, 1))
            got = (sum(1 for l in f.loops if l.closed), sum(1 for l in f.loops if not l.closed))
            self.assertEqual(got, expected, f"t={f.time}")
        kinds = {e.kind for e in res.events}
        self.assertTrue(kinds & {"loop_opens", "boundary_split", "boundary_merge", "segment_closes"}, kinds)

    def test_cylinder_wall_with_holes(self):
        # A cylinder's side face pierced by a slanted cylinder: two holes at different heights.
        # The side face is an analytic surface whose B-spline parameters differ from its own, so
        # the holes' pcurves are carried over; a horizontal plane moving up cuts the wall in a
        # circle of radius 1, counted against Part's inside test.
        axis = FreeCAD.Vector(0, 1, 0.15)  # holes at y = +-1, away from the seam at y = 0, x = 1
        drill = Part.makeCylinder(0.3, 4, FreeCAD.Vector(0, 0, 1) - axis * 2, axis)
        wall = next(f for f in Part.makeCylinder(1, 2).cut(drill).Faces
                    if isinstance(f.Surface, Part.Cylinder) and abs(f.Surface.Radius - 1) < 1e-12)
        self.assertEqual(len(wall.Wires), 3)
        plane = Part.makePlane(4, 4, FreeCAD.Vector(-2, -2, 0.3)).Faces[0]
        res = Tracer.Tracker(wall, plane, Tracer.Static(), Tracer.Translation(FreeCAD.Vector(0, 0, 1.4))).run(frames=29)
        with_segments = 0
        for f in res.frames:
            z = 0.3 + 1.4 * f.sample_time
            expected = circle_components(wall, FreeCAD.Vector(0, 0, z), 1.0, normal=FreeCAD.Vector(0, 0, 1), n=1800)
            got = (sum(1 for l in f.loops if l.closed), sum(1 for l in f.loops if not l.closed))
            self.assertEqual(got, expected, f"t={f.time}")
            with_segments += got[1] > 0
            for l in f.loops:
                for p in l.points:
                    self.assertAlmostEqual(p.z, z, delta=1e-7)
                    self.assertAlmostEqual(math.hypot(p.x, p.y), 1.0, delta=1e-7)
        self.assertGreaterEqual(with_segments, 10)
        # Each hole's lowest and highest points are tangencies of the plane's circle with the
        # hole's edge: four events, at the heights where the count changes.
        self.assertEqual(len([e for e in res.events if e.kind in ("loop_opens", "segment_closes", "boundary_split", "boundary_merge")]), 4,
                         [(e.kind, e.time) for e in res.events])
        for e in res.events:
            z = 0.3 + 1.4 * e.time
            below = circle_components(wall, FreeCAD.Vector(0, 0, z - 1e-3), 1.0, normal=FreeCAD.Vector(0, 0, 1), n=1800)
            above = circle_components(wall, FreeCAD.Vector(0, 0, z + 1e-3), 1.0, normal=FreeCAD.Vector(0, 0, 1), n=1800)
            self.assertNotEqual(below, above, (e.kind, e.time))


class TwoPlanes(unittest.TestCase):
    def test_a_plane_sliding_across_a_square_with_its_line_parallel_to_an_edge(self):
        # z = 0 (the square [-4, 4]^2) and the plane y - z = -1 moving by (0, 1, 0.2) t: the line
        # z = 0, y = -1 + 0.8 t runs parallel to the square's edges y = +-4 at every time (a
        # non-generic configuration for the boundary systems), one segment from x = -4 to 4.
        a = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0)).Faces[0]
        c = Part.Plane(FreeCAD.Vector(0, -1, 0), FreeCAD.Vector(0, 1, -1)).toShape(-6, 6, -6, 6)
        res = Tracer.Tracker(a, c, fieldB=Tracer.Translation(FreeCAD.Vector(0, 1, 0.2)), t0=0.0, t1=1.0).run(frames=6)
        self.assertEqual([e.kind for e in res.events], [])
        for f in res.frames:
            self.assertEqual(len(f.loops), 1, f.time)
            loop = f.loops[0]
            self.assertFalse(loop.closed)
            self.assertEqual(sorted(loop.ends), [("A", "u0"), ("A", "u1")])
            self.assertEqual(sorted(round(p.x, 9) for p in (loop.points[0], loop.points[-1])), [-4.0, 4.0])
            for p in loop.points:
                self.assertLess(abs(p.z), 1e-9)
                self.assertLess(abs(p.y - (-1 + 0.8 * f.time)), 1e-7)


class FilletFace(unittest.TestCase):
    def test_sphere_across_the_fillet_against_a_grid(self):
        box = Part.makeBox(2, 2, 2)
        shape = box.makeFillet(0.5, [box.Edges[1]])  # the edge x = 0, z = 2 along y
        face, _ = fillet_face(shape)
        c0, v, r = FreeCAD.Vector(0.25, -0.8, 1.75), FreeCAD.Vector(0, 3.6, 0), 0.6
        sphere = Part.makeSphere(r, c0).Faces[0]
        tr = Tracer.Tracker(face, sphere, Tracer.Static(), Tracer.Translation(v))
        res = tr.run(frames=21)
        coarse, fine = face_grid(face, 101), face_grid(face, 181)
        compared = with_segments = 0
        for f in res.frames:
            centre = c0 + v * f.sample_time
            a, b = grid_count(coarse, 101, centre, r), grid_count(fine, 181, centre, r)
            loops = sum(1 for l in f.loops if l.closed)
            segs = sum(1 for l in f.loops if not l.closed)
            for l in f.loops:
                for p in l.points:
                    self.assertAlmostEqual((p - centre).Length, r, delta=1e-7)
                if not l.closed:
                    for p in (l.points[0], l.points[-1]):
                        self.assertTrue(on_boundary(face, p), (f.time, p))
            if a is None or a != b:
                continue  # a curve finer than the grid
            compared += 1
            with_segments += segs > 0
            self.assertEqual((loops, segs), b, f"t={f.time}")
        self.assertGreaterEqual(compared, 18)
        self.assertGreaterEqual(with_segments, 5)
        self.assertTrue(any(e.kind.startswith(("boundary", "vertex", "loop", "segment")) for e in res.events),
                        [e.kind for e in res.events])


class TrackOnSolidFaces(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerBoundaryTest")

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def test_sketches_show_segments(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length = box.Width = box.Height = 2
        sphere = self.doc.addObject("Part::Sphere", "Sphere")
        sphere.Radius = 0.8
        sphere.Placement.Base = FreeCAD.Vector(-1, 1, 2.3)
        self.doc.recompute()
        _, name = box_top(box.Shape)
        track = Tracer.makeTrack(self.doc, faces=[(box, name), (sphere, "Face1")],
                                 fields=[Tracer.Static(), Tracer.Translation(FreeCAD.Vector(4, 0, 0))],
                                 t0=0.0, t1=1.0, frames=21, tolerance=1e-7)
        events = Tracer.events_of(track)
        self.assertEqual([e["kind"] for e in events], [k for _, k in BOX_EVENTS])
        # Every one is on the box face's boundary (face A): its x = 0 or x = 2 edge, also in
        # the event sheet.
        for row, e in enumerate(events, start=2):
            self.assertEqual(e["surface"], "A")
            self.assertIn(e["boundary"], ("u0", "u1", "v0", "v1"))
            self.assertAlmostEqual(min(abs(e["point"].x), abs(e["point"].x - 2)), 0.0, delta=1e-9)
            self.assertEqual(track.EventSheet.get(f"J{row}"), "A")
            self.assertEqual(track.EventSheet.get(f"K{row}"), e["boundary"])
        open_seen = 0
        for sketch in track.Frames:
            t = sketch.TracerTime
            xc = -1 + 4 * t
            self.assertEqual(len(sketch.Geometry), 1 if -RHO < xc < 2 + RHO else 0, f"t={t}")
            for g in sketch.Geometry:
                self.assertIsInstance(g, Part.BSplineCurve)
                is_segment = abs(xc) < RHO or abs(xc - 2) < RHO
                self.assertEqual(g.isPeriodic(), not is_segment, f"t={t}")
                if is_segment:
                    open_seen += 1
                    for p in (g.value(g.FirstParameter), g.value(g.LastParameter)):
                        q = sketch.Placement.multVec(p)
                        self.assertAlmostEqual(q.x, 0.0 if xc < 1 else 2.0, delta=1e-7)
                        self.assertAlmostEqual(q.z, 2.0, delta=1e-7)
        self.assertGreater(open_seen, 4)

    def test_fillet_face_sketches_in_uv(self):
        box = self.doc.addObject("Part::Box", "Box")
        box.Length = box.Width = box.Height = 2
        self.doc.recompute()
        filleted = self.doc.addObject("Part::Feature", "Filleted")
        filleted.Shape = box.Shape.makeFillet(0.5, [box.Shape.Edges[1]])
        sphere = self.doc.addObject("Part::Sphere", "Sphere")
        sphere.Radius = 0.6
        sphere.Placement.Base = FreeCAD.Vector(0.25, -0.8, 1.75)
        self.doc.recompute()
        face, name = fillet_face(filleted.Shape)
        track = Tracer.makeTrack(self.doc, faces=[(filleted, name), (sphere, "Face1")],
                                 fields=[Tracer.Static(), Tracer.Translation(FreeCAD.Vector(0, 3.6, 0))],
                                 t0=0.0, t1=1.0, frames=11, tolerance=1e-7)
        u0, u1, v0, v1 = face.ParameterRange
        open_seen = 0
        for sketch in track.Frames:
            for g in sketch.Geometry:
                if g.isPeriodic():
                    continue
                self.assertEqual(sketch.TracerSpace, "uv A")
                open_seen += 1
                for p in (g.value(g.FirstParameter), g.value(g.LastParameter)):
                    gap = min(abs(p.x - u0), abs(p.x - u1), abs(p.y - v0), abs(p.y - v1))
                    self.assertLess(gap, 1e-6, (sketch.TracerTime, p))
        self.assertGreater(open_seen, 2)


if __name__ == "__main__":
    unittest.main()

    def test_track_on_a_plate_with_a_hole(self):
        # A document Track on the top face of a plate with a hole (a face trimmed inside its UV
        # box) against a moving sphere: the frame sketches hold the arcs between the plate's
        # edges and the hole, and the ends lie on the face's edges.
        box = self.doc.addObject("Part::Box", "Plate")
        box.Length, box.Width, box.Height = 2, 2, 0.5
        drill = self.doc.addObject("Part::Cylinder", "Drill")
        drill.Radius, drill.Height = 0.3, 1
        drill.Placement.Base = FreeCAD.Vector(1, 1, -0.2)
        cut = self.doc.addObject("Part::Cut", "Holed")
        cut.Base, cut.Tool = box, drill
        sphere = self.doc.addObject("Part::Sphere", "Sphere")
        sphere.Radius = 0.5
        sphere.Placement.Base = FreeCAD.Vector(-0.3, 0.75, 0.8)
        self.doc.recompute()
        index = next(i for i, f in enumerate(cut.Shape.Faces)
                     if isinstance(f.Surface, Part.Plane) and abs(f.CenterOfMass.z - 0.5) < 1e-9)
        top = cut.Shape.Faces[index]
        v = FreeCAD.Vector(2.8, 0.4, 0)
        track = Tracer.makeTrack(self.doc, faces=[(cut, f"Face{index + 1}"), (sphere, "Face1")],
                                 fields=[Tracer.Static(), Tracer.Translation(v)],
                                 t0=0.0, t1=1.0, frames=11, tolerance=1e-7)
        rho = math.sqrt(0.25 - 0.09)
        hole_ends = 0
        for sketch in track.Frames:
            t = sketch.TracerTime
            centre = FreeCAD.Vector(-0.3, 0.75, 0.5) + v * t
            loops, segments = circle_components(top, centre, rho, normal=FreeCAD.Vector(0, 0, 1))
            self.assertEqual(len(sketch.Geometry), loops + segments, f"t={t}")
            for g in sketch.Geometry:
                self.assertIsInstance(g, Part.BSplineCurve)
                if g.isPeriodic():
                    continue
                for p in (g.value(g.FirstParameter), g.value(g.LastParameter)):
                    q = sketch.Placement.multVec(p)
                    self.assertTrue(on_boundary(top, q), (t, q))
                    hole_ends += abs(math.hypot(q.x - 1, q.y - 1) - 0.3) < 1e-6
        self.assertGreater(hole_ends, 2)
        self.assertTrue(any(e["boundary"].startswith("edge") for e in Tracer.events_of(track)))
