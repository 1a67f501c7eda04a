"""Whole objects: two solids from Part operations, one translating through the other, tracked
with Tracer.Tracker(shapeA, shapeB) over 101 frames, checked against FreeCAD itself:

- every frame's wires against `shapeA.section(shapeB)` sorted by `Part.sortEdges`, wherever that
  section is valid (its wires closed: the boundaries of two solids meet in closed curves; its
  edges on both shapes);
- where the section is not valid, the tracer's wires are shown right independently: they are
  closed, every section point lies on one of them, and their own points lie on both shapes;
- every point of every wire within the tolerance of both shapes (distToShape on the two faces
  its piece lies on);
- the first contact against a bisection on BRepExtrema's distance of the two shapes.
"""

import math
import unittest

import FreeCAD
import Part

import Tracer

V = FreeCAD.Vector
TOL = 1e-7


def filleted_box():
    box = Part.makeBox(2, 2, 2)
    return box.makeFillet(0.3, box.Edges)


def holed_cylinder():
    """A tube (a cylinder with a coaxial hole) on an axis oblique to every face of the box."""
    tube = Part.makeCylinder(0.6, 3, V(0, 0, 0), V(0, 0, 1)).cut(Part.makeCylinder(0.25, 3, V(0, 0, 0), V(0, 0, 1)))
    tube.rotate(V(0, 0, 0), V(1, 1, 0), 35)
    tube.translate(V(-1.5, 1.1, 0.2))
    return tube


def loft():
    circles = [Part.Wire(Part.makeCircle(r, c)) for r, c in ((1.0, V(0, 0, 0)), (0.6, V(0.2, 0, 1.5)),
                                                              (0.9, V(0, 0.1, 3)))]
    return Part.makeLoft(circles, True)


def revolved():
    """A stepped part of revolution (planes, cylinders, a cone) on a tilted axis."""
    pts = [V(0, 0, 0), V(1.0, 0, 0), V(1.0, 0, 0.4), V(0.6, 0, 0.8), V(0.6, 0, 1.6), V(0, 0, 1.6), V(0, 0, 0)]
    part = Part.Face(Part.makePolygon(pts)).revolve(V(0, 0, 0), V(0, 0, 1), 360)
    part.rotate(V(0, 0, 0), V(1, 0.3, 0), 25)
    part.translate(V(-3.2, 0.1, 0.4))
    return part


def wire_closed(edges):
    """True if the edges (one group of Part.sortEdges) make a closed wire; False where OCCT
    cannot make them a wire at all."""
    try:
        return Part.Wire(edges).isClosed()
    except Part.OCCError:
        return False


def surface_distance(face, p):
    """Distance from p to the face's (untrimmed) surface, by OCCT's projection."""
    u, v = face.Surface.parameter(p)
    return (face.Surface.value(u, v) - p).Length


def polygon_distance(wires, q):
    """Distance from q to the nearest of the closed sample polygons of `wires`."""
    import numpy

    best = float("inf")
    x = numpy.array([q.x, q.y, q.z])
    for w in wires:
        a = w.array
        b = numpy.roll(a, -1, axis=0)
        d = b - a
        tau = numpy.clip(((x - a) * d).sum(1) / numpy.maximum((d * d).sum(1), 1e-300), 0, 1)
        best = min(best, float(numpy.sqrt((((a + tau[:, None] * d) - x) ** 2).sum(1)).min()))
    return best


def first_contact_by_bisection(a, b, v, t_apart, t_touching, steps=40):
    """The time a.translated(v t) first touches b, by bisection on OCCT's distance."""
    lo, hi = t_apart, t_touching
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if a.translated(v * mid).distToShape(b)[0] > 1e-9:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


class ObjectsThroughEachOther(unittest.TestCase):
    def check(self, a, b, v, frames=101):
        self.assertGreater(len(a.Faces), 1)
        self.assertGreater(len(b.Faces), 1)
        tr = Tracer.Tracker(a, b, fieldA=Tracer.Translation(v), t0=0.0, t1=1.0, tolerance=TOL)
        res = tr.run(frames=frames)
        self.assertEqual(len(res.frames), frames)
        compared = decided = nonempty = points = 0
        for i, f in enumerate(res.frames):
            moved = a.translated(v * f.time)
            self.assertTrue(f.verified, f"t={f.time}")
            for w in f.wires:
                # The boundaries of two solids in general position meet in closed curves.
                self.assertTrue(w.closed, f"t={f.time}: {w}")
                for piece in w.pieces:
                    faces = (moved.Faces[piece.faces[0]], b.Faces[piece.faces[1]])
                    for p in piece.points:
                        # On both faces' surfaces (OCCT's projection), and every fourth frame
                        # within both faces (distToShape: their trimmed regions).
                        for face in faces:
                            self.assertLessEqual(surface_distance(face, p), 2 * TOL, f"t={f.time}")
                            if i % 4 == 0:
                                self.assertLessEqual(face.distToShape(Part.Vertex(p))[0], 2 * TOL, f"t={f.time}")
                        points += 1
            nonempty += bool(f.wires)
            sec = moved.section(b)
            groups = Part.sortEdges(sec.Edges) if sec.Edges else []
            section_closed = [wire_closed(g) for g in groups]
            # Valid within its own tolerance: every edge's middle on both shapes.
            mids = [(Part.Vertex(e.valueAt(0.5 * (e.FirstParameter + e.LastParameter))), max(2 * e.Tolerance, 1e-6))
                    for g in groups for e in g]
            on_both = all(moved.distToShape(m)[0] <= tol and b.distToShape(m)[0] <= tol for m, tol in mids)
            if all(section_closed) and on_both:
                self.assertEqual(len(f.wires), len(groups), f"t={f.time}")
                compared += 1
                continue
            # The section is not valid (an open wire: a piece missing). The tracer's wires are
            # closed and on both shapes (checked above); every section point lies on one.
            decided += 1
            for g in groups:
                for e in g:
                    for k in range(5):
                        q = e.valueAt(e.FirstParameter + (e.LastParameter - e.FirstParameter) * k / 4)
                        # Within the sample polygon's chord error of a tracer wire.
                        self.assertLess(polygon_distance(f.wires, q), 5e-3, f"t={f.time}")
        self.assertGreater(nonempty, frames // 3)
        self.assertGreater(compared, frames // 3)
        # First contact: the tracer's exact time against bisection on OCCT's distance.
        self.assertIsNotNone(res.first_contact)
        t1 = res.first_contact
        self.assertGreater(a.translated(v * max(t1 - 1e-4, 0)).distToShape(b)[0], 0)
        exact = first_contact_by_bisection(a, b, v, max(t1 - 0.02, 0.0), min(t1 + 0.02, 1.0))
        self.assertAlmostEqual(t1, exact, delta=1e-6)
        self.assertEqual(res.contact_events[0].kind, "contact_begin")
        self.assertAlmostEqual(res.contact_intervals[0].begin, t1, delta=1e-12)
        return res, compared, decided, points

    def test_filleted_box_and_holed_cylinder(self):
        res, compared, decided, points = self.check(holed_cylinder(), filleted_box(), V(4.5, 0.4, 0.3))
        # The tube passes through: contact ends before t = 1 (it has left the box).
        self.assertFalse(res.contact_intervals[-1].to_end)
        print(f"\nfilleted box x tube: {compared} frames compared with section, {decided} decided "
              f"independently, {points} points checked, {len(res.pairs)} of {res.stats['pairs']} pairs tracked, "
              f"{res.core_seconds:.2f} s")

    def test_loft_and_revolved_part(self):
        res, compared, decided, points = self.check(revolved(), loft(), V(6.0, -0.3, 0.5))
        print(f"\nloft x revolved: {compared} frames compared with section, {decided} decided independently, "
              f"{points} points checked, {len(res.pairs)} of {res.stats['pairs']} pairs tracked, {res.core_seconds:.2f} s")


def wire_length(w):
    """The length of a wire's sample polygon (closed ones round)."""
    import numpy

    a = numpy.asarray(w.array)
    d = float(numpy.linalg.norm(numpy.diff(a, axis=0), axis=1).sum())
    return d + (float(numpy.linalg.norm(a[0] - a[-1])) if w.closed else 0.0)


class PoleContacts(unittest.TestCase):
    """Issue 24, case 1: a ball in FreeCAD's default orientation (poles on z) touches the
    horizontal faces of a drilled plate with its poles. The times are closed form: the north
    pole z_c + r reaches the bottom face z = -0.25 at t = (1.6 - 0.395 - 0.25) / 2.45, and the
    circle it cuts there has radius sqrt(r^2 - d^2), d the centre's distance to the face. Before
    the pole search the first contact came out 0.4538 (the hole's edge) and the frames between
    held no wire, each marked verified."""

    def test_ball_rising_into_a_drilled_plate(self):
        plate = Part.makeBox(3, 2, 0.5, V(-1.5, -1, -0.25)).cut(Part.makeCylinder(0.24, 2, V(-0.25, -0.31, -1)))
        r, c0, v = 0.395, V(1.8, 1.35, -1.6), V(-3.59, -2.86, 2.45)
        sph = Part.makeSphere(r, c0)
        for t0, t1 in ((0.0, 1.0), (1.0, 0.0)):
            res = Tracer.Tracker(plate, sph, fieldB=Tracer.Translation(v), t0=t0, t1=t1, tolerance=TOL).run(frames=41)
            touch = (1.6 - r - 0.25) / 2.45
            if t1 > t0:
                self.assertAlmostEqual(res.first_contact, touch, delta=1e-9)
            ends = [x for iv in res.contact_intervals for x in iv[:2]]
            self.assertTrue(any(abs(x - touch) < 1e-9 for x in ends), (touch, res.contact_intervals))
            self.assertEqual(res.stats["unverified_frames"], 0)
            kind = "create" if t1 > t0 else "annihilate"
            self.assertEqual(len([e for e in res.events if e.kind == kind and abs(e.time - touch) < 1e-9]), 1)
            for k, f in enumerate(res.frames):
                res.shape(k)  # never raises
                c = c0 + v * f.time
                d = abs(c.z + 0.25)
                if not (touch < f.time < 0.44):
                    continue  # only the bottom face is cut before t = 0.44
                self.assertEqual(len(f.wires), 1, f.time)
                self.assertTrue(f.wires[0].closed)
                radius = math.sqrt(r * r - d * d)
                for p in f.wires[0].points:
                    self.assertAlmostEqual(p.z, -0.25, delta=1e-7)
                    self.assertAlmostEqual(math.hypot(p.x - c.x, p.y - c.y), radius, delta=1e-7)
                self.assertAlmostEqual(wire_length(f.wires[0]), 2 * math.pi * radius, delta=4e-3 * 2 * math.pi * radius)  # the polygon's chords
            # Everywhere else: the wires' lengths against FreeCAD's section (valid here: planes,
            # a cylinder and a sphere), every frame.
            for k, f in enumerate(res.frames):
                s = sph.translated(v * f.time)
                sec = plate.section(s).Length
                self.assertAlmostEqual(sum(wire_length(w) for w in f.wires), sec, delta=5e-3 * max(sec, 1e-3), msg=f.time)


class FramesAtEventTimes(unittest.TestCase):
    """Issue 24, case 3: the filleted box and a ball (radius 0.35 from (-1.2, 2.6, 1.9) moving by
    (3.4, -3, -1.6)) touching the face y = 0 from inside at t = 0.75 exactly (the centre's y is
    then the radius). The frame at 0.75 held a loop 0.15 long, 9e-4 off the ball at 0.75, and
    said verified. Now the curve there is the contact point (1.35, 0, 0.7), in frame.points, and
    the frame has no wire; run backwards, the same."""

    def test_ball_touching_a_face_at_a_frame_time(self):
        box = Part.makeBox(2, 2, 2)
        fb = box.makeFillet(0.3, box.Edges)
        r, c0, v = 0.35, V(-1.2, 2.6, 1.9), V(3.4, -3, -1.6)
        sph = Part.makeSphere(r, c0)
        for t0, t1 in ((0.0, 1.0), (1.0, 0.0)):
            res = Tracer.Tracker(fb, sph, fieldB=Tracer.Translation(v), t0=t0, t1=t1, tolerance=TOL).run(frames=21)
            self.assertEqual(res.stats["unverified_frames"], 0)
            for k, f in enumerate(res.frames):
                res.shape(k)
                c = c0 + v * f.time
                for w in f.wires:
                    for p in w.points:
                        self.assertLess(abs((p - c).Length - r), 1e-7, f.time)
                if abs(f.time - 0.75) < 1e-12:
                    self.assertEqual(len(f.wires), 0)
                    self.assertEqual(len(f.points), 1)
                    self.assertLess((f.points[0] - V(1.35, 0, 0.7)).Length, 1e-9)
                else:
                    self.assertEqual(f.points, [])


    def test_first_contact_with_a_frame_at_its_time(self):
        """The objects harness's first finding: a drilled plate and a ball dropped onto it, with
        a frame at the exact time te its pole touches the top face. The frame's touch (no wire,
        its point) was read as no contact, and first_contact moved to the next event."""
        w, d, h = 2.7625958153842074, 2.941540343117787, 0.33714988153749775
        plate = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
        for x, y, r in [(-0.6956839651588018, 0.9656358623201722, 0.18565574145067662),
                        (0.4998264181172031, -0.5776737155444771, 0.37732998138028795)]:
            plate = plate.cut(Part.makeCylinder(r, 3 * h, V(x, y, -1.5 * h)))
        r, c0, speed = 0.32756148126803086, V(-0.43933315651988114, 0.8303481480893591, 2.715271147033978), 5.1539603153484075
        sph = Part.makeSphere(r, c0)
        te = (c0.z - r - h / 2) / speed
        tr = Tracer.Tracker(plate, sph, fieldB=Tracer.Translation(V(0, 0, -speed)), t0=0, t1=1, tolerance=TOL)
        res = tr.run(times=sorted(set([k / 20 for k in range(21)] + [te])))
        self.assertAlmostEqual(res.first_contact, te, delta=1e-9)
        f = [f for f in res.frames if f.time == te][0]
        self.assertEqual(len(f.wires), 0)
        self.assertEqual(len(f.points), 1)
        self.assertLess((f.points[0] - V(c0.x, c0.y, h / 2)).Length, 1e-9)


class EdgeOnFace(unittest.TestCase):
    """The objects harness's finding F3: a pin in FreeCAD's default orientation (axis z) moved
    along its axis through a box: its rims lie in the box's top and bottom faces at one instant
    each (no generic event: the tangency system holds along the whole rim), and every frame
    came out empty and verified. The contact intervals are closed form: the pin (length L,
    shorter than the box) is cut by the top face while its bottom is below it and its top
    above, then by the bottom face."""

    def test_pin_along_its_axis_through_a_box(self):
        w, d, h = 3.682398977183669, 2.1452656083881174, 1.9183127939176403
        r, L, zc, speed = 0.2455610797593353, 1.747185625652509, 4.360070, 8.247946016882667
        for name, box in (("box", Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))),
                          ("chamfered", Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2)))):
            if name == "chamfered":
                box = box.makeChamfer(0.1967, box.Edges)
            pin = Part.makeCylinder(r, L, V(-0.159027, -0.628629, zc - L / 2))
            v = V(0, 0, -speed)
            res = Tracer.Tracker(box, pin, fieldB=Tracer.Translation(v), t0=0, t1=1, tolerance=TOL).run(frames=21)
            exact = [((zc - L / 2 - h / 2) / speed, (zc + L / 2 - h / 2) / speed),
                     ((zc - L / 2 + h / 2) / speed, (zc + L / 2 + h / 2) / speed)]
            self.assertEqual(len(res.contact_intervals), 2, (name, res.contact_intervals))
            for got, want in zip(res.contact_intervals, exact):
                self.assertAlmostEqual(got[0], want[0], delta=1e-9, msg=name)
                self.assertAlmostEqual(got[1], want[1], delta=1e-9, msg=name)
            self.assertEqual(res.stats["unverified_frames"], 0, name)
            for k, f in enumerate(res.frames):
                inside = any(a < f.time < b for a, b in exact)
                self.assertEqual(len(f.wires), 1 if inside else 0, (name, f.time))
                if inside:
                    self.assertAlmostEqual(sum(e.Length for e in res.shape(k).Edges), 2 * math.pi * r, delta=1e-6)


class CornerOctants(unittest.TestCase):
    """The objects harness's finding F2: a revolved knob through a box rounded with small
    fillets ran for minutes without finishing. Its corner faces are sphere octants whose row
    v0 collapses to one point (a boundary of no length, not a pole: u is not periodic); an
    end point moving there drove the steps towards a transition time they were not to cross,
    halving for ever. The evolution now stops at the smallest time step and the curves are
    seeded afresh at its target (counted). Checked: the run ends, and every wire point lies on
    both shells."""

    def test_knob_through_a_rounded_box_finishes(self):
        import time

        pts = [V(0.6909254977668308, 0, -0.36949853419366274), V(1.145213678776308, 0, 0.39334177267104575)]
        z0, z1 = -1.1323388410583712, 1.1561820795357542
        curve = Part.BSplineCurve()
        curve.interpolate([V(0, 0, z0)] + pts + [V(0, 0, z1)], InitialTangent=V(1, 0, 0), FinalTangent=V(-1, 0, 0))
        face = Part.Face(Part.Wire([Part.Edge(curve), Part.LineSegment(V(0, 0, z1), V(0, 0, z0)).toShape()]))
        knob = face.revolve(V(0, 0, 0), V(0, 0, 1), 360)
        w, d, h, r = 0.700483755843002, 0.6035963193760405, 0.3264004329689968, 0.04864165654569835
        box = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
        rb = box.makeFillet(r, box.Edges)
        rb.translate(V(1.1747488466111111, -1.1172364644313406, 2.3796064915323525))
        v = V(-1.609956537836218, 1.3613814492716093, -5.352938093756052)
        start = time.process_time()
        res = Tracer.Tracker(knob, rb, fieldB=Tracer.Translation(v), t0=0, t1=1, tolerance=TOL).run(frames=21)
        self.assertLess(time.process_time() - start, 120)
        for k, f in enumerate(res.frames):
            res.shape(k)
            moved = rb.translated(v * f.time)
            for wire in f.wires:
                for p in wire.points[::4]:
                    vp = Part.Vertex(p)
                    self.assertLess(vp.distToShape(knob)[0], 1e-6, f.time)
                    self.assertLess(vp.distToShape(moved)[0], 1e-6, f.time)


class ObjectInput(unittest.TestCase):
    def test_list_of_faces_and_one_face(self):
        box = Part.makeBox(2, 2, 2)
        sphere = Part.makeSphere(0.5, V(3, 1, 1))
        v = V(-2, 0, 0)
        # A list of faces: the box's faces, which share its edges.
        res = Tracer.Tracker(sphere, list(box.Faces), fieldA=Tracer.Translation(v), t0=0, t1=1).run(frames=11)
        self.assertAlmostEqual(res.first_contact, 0.25, delta=1e-9)
        self.assertEqual(res.wire_counts()[4], 1)  # t = 0.4: one circle on the face x = 2
        self.assertTrue(res.frames[4].wires[0].closed)
        # One face on each side keeps the two-face tracker and its result.
        one = Tracer.Tracker(sphere.Faces[0], box.Faces[1], fieldA=Tracer.Translation(v), t0=0, t1=1)
        self.assertIsInstance(one, Tracer.Tracker)
        self.assertIsInstance(one.run(frames=3), Tracer.TrackResult)

    def test_solids_of_one_face_are_objects(self):
        # Part.makeSphere is a solid of one face: two balls are two objects (issue 24, F5: they
        # got the two-face tracker's result, with no first_contact). Ball B (r = 0.3) from
        # (2, 0, 0) by (-4, 0, 0) meets ball A (R = 0.5) when the centres are 0.8 apart, t = 0.3;
        # at t = 0.35 (0.6 apart) they cut a circle of radius sqrt(R^2 - x^2), x = (d^2 + R^2 -
        # r^2) / 2d; ball B lies inside A (no curve) while the centres are within R - r = 0.2,
        # t in [0.45, 0.55], and leaves it at t = 0.7.
        a, b = Part.makeSphere(0.5), Part.makeSphere(0.3, V(2, 0, 0))
        res = Tracer.Tracker(a, b, fieldB=Tracer.Translation(V(-4, 0, 0)), t0=0, t1=1).run(times=[0, 0.35, 0.5, 1])
        self.assertIsInstance(res, Tracer.api.objects.ObjectTrackResult)
        self.assertAlmostEqual(res.first_contact, 0.3, delta=1e-9)
        d, R, r = 0.6, 0.5, 0.3
        x = (d * d + R * R - r * r) / (2 * d)
        self.assertEqual(res.wire_counts(), [0, 1, 0, 0])
        w = res.frames[1].wires[0]
        self.assertTrue(w.closed)
        for p in w.points:
            self.assertAlmostEqual(p.x, x, delta=1e-7)
            self.assertAlmostEqual(math.hypot(p.y, p.z), math.sqrt(R * R - x * x), delta=1e-7)
        self.assertEqual([(round(i.begin, 9), round(i.end, 9)) for i in res.contact_intervals], [(0.3, 0.45), (0.55, 0.7)])
        # A single face on each side is still a face pair.
        self.assertIsInstance(Tracer.Tracker(a.Faces[0], b.Faces[0], fieldB=Tracer.Translation(V(-4, 0, 0))),
                              Tracer.Tracker)

    def test_shape_at_a_tolerance_no_fit_reaches(self):
        """A frame's shape at a tolerance no B-spline fit reaches (1e-13): each wire piece is its
        exact samples joined by straight spans instead of an exception. At t = 0.4 the sphere
        cuts the face x = 2 in one circle, of radius sqrt(0.25 - 0.2^2)."""
        box = Part.makeBox(2, 2, 2)
        sphere = Part.makeSphere(0.5, V(3, 1, 1))
        res = Tracer.Tracker(sphere, box, fieldA=Tracer.Translation(V(-2, 0, 0)), t0=0, t1=1).run(frames=11)
        shape = res.shape(4, tolerance=1e-13)
        self.assertEqual(len(shape.Wires), 1)
        curve = shape.Edges[0].Curve
        self.assertEqual(curve.Degree, 1)  # the straight spans, not a fit
        centre = V(2.2, 1, 1)
        for p in curve.getPoles():  # the exact samples: on the sphere and the face
            self.assertLess(abs((p - centre).Length - 0.5), 1e-6)
            self.assertAlmostEqual(p.x, 2, delta=1e-6)
        exact = 2 * math.pi * math.sqrt(0.25 - 0.2 ** 2)
        self.assertAlmostEqual(sum(e.Length for e in shape.Edges), exact, delta=0.01 * exact)

    def test_curve_through_a_sphere_pole_has_a_shape_at_every_frame(self):
        """The GUI test's box and sphere: at t = 0.5 the sphere's centre lies on the face x = 2,
        whose curve is a great circle through both poles of the sphere, cut by the edge y = 0.
        Every frame's shape is made, and its edges lie on the sphere. (Its fit raised
        "no exact intersection point near a fitted span" when the resampling left the sample
        at the pole 9e-7 short of it.)"""
        box = Part.makeBox(2, 2, 2)
        sphere = Part.makeSphere(0.5, V(3, 0.2, 1))
        v = V(-2, 0, 0)
        res = Tracer.Tracker(sphere, box, fieldA=Tracer.Translation(v), fieldB=Tracer.Static(), t0=0, t1=1).run(frames=11)
        for k, t in enumerate(res.times):
            shape = res.shape(k)
            centre = V(3, 0.2, 1) + v * t
            for e in shape.Edges:
                for x in e.discretize(20):
                    self.assertLess(abs((x - centre).Length - 0.5), 1e-6, t)
        self.assertGreater(len(res.shape(5).Edges), 1)

    def test_rotating_bar_through_a_sphere(self):
        """A whole solid under a rigid motion: a bar turning 180 degrees about z sweeps through a
        sphere at 90 degrees. Contact is one interval, symmetric about t = 0.5, its begin at
        the time bisection on OCCT's distance gives."""
        bar = Part.makeBox(2, 0.4, 0.4, V(0.3, -0.2, -0.2))
        sphere = Part.makeSphere(0.3, V(0, 1.5, 0))
        res = Tracer.Tracker(bar, sphere, fieldA=Tracer.Rotation(V(0, 0, 0), V(0, 0, 1), 180),
                             t0=0, t1=1, tolerance=TOL).run(frames=21)
        self.assertEqual(len(res.contact_intervals), 1, res.contact_intervals)
        begin, end = res.contact_intervals[0][:2]
        self.assertAlmostEqual(begin + end, 1.0, delta=1e-9)

        def turned(t):
            b = bar.copy()
            b.rotate(V(0, 0, 0), V(0, 0, 1), 180 * t)
            return b

        lo, hi = begin - 0.02, begin + 0.02
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if turned(mid).distToShape(sphere)[0] > 1e-9 else (lo, mid)
        self.assertAlmostEqual(res.first_contact, 0.5 * (lo + hi), delta=1e-6)
        self.assertEqual(res.stats["unverified_frames"], 0)

    def test_frame_times_an_ulp_past_the_end_are_the_end(self):
        """t0 + (t1 - t0) k / (n - 1) can land an ulp past t1 (the objects harness found such
        times refused): they are taken as t1, as the two-face Tracker takes them."""
        import numpy

        box = Part.makeBox(2, 2, 2)
        sphere = Part.makeSphere(0.5, V(3, 1, 1))
        t0, t1 = 0.14224537, 0.8679934
        past = float(numpy.nextafter(t1, 2.0))
        res = Tracer.Tracker(sphere, box, fieldA=Tracer.Translation(V(-2, 0, 0)), t0=t0, t1=t1).run(times=[t0, 0.5, past])
        self.assertEqual(res.frames[-1].time, t1)
        with self.assertRaisesRegex(Tracer.InvalidInputError, "lies outside"):
            Tracer.Tracker(sphere, box, fieldA=Tracer.Translation(V(-2, 0, 0)), t0=t0, t1=t1).run(times=[t0, t1 + 1e-9])

    def test_bad_input_names_the_problem(self):
        box = Part.makeBox(2, 2, 2)
        sphere = Part.makeSphere(0.5, V(3, 1, 1))
        with self.assertRaisesRegex(Tracer.InvalidInputError, r"shapeB\[1\]: expected a Part.Face"):
            Tracer.Tracker(sphere, [box.Faces[0], box.Edges[0]])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "list of faces is empty"):
            Tracer.Tracker(sphere, [])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "holds no face"):
            Tracer.Tracker(box, Part.Compound([box.Edges[0], box.Edges[1]]))
        with self.assertRaisesRegex(Tracer.InvalidInputError, "3 fields given for 6 faces"):
            Tracer.Tracker(sphere, box, fieldB=[Tracer.Static()] * 3)
        with self.assertRaisesRegex(Tracer.InvalidInputError, "Morph is made for one face"):
            Tracer.Tracker(sphere, box, fieldB=Tracer.Morph(box.Faces[0]))
        with self.assertRaisesRegex(Tracer.InvalidInputError, "faceC"):
            Tracer.Tracker(sphere, box, faceC=box.Faces[0])
        with self.assertRaisesRegex(Tracer.InvalidInputError, "t1 == t0"):
            Tracer.Tracker(sphere, box, t0=1, t1=1)


if __name__ == "__main__":
    unittest.main()
