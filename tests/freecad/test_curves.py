"""Tracer.curves from FreeCAD: curves on FreeCAD faces (parametric) and on their exact implicit
forms, against analytic answers; bad input; and the parametric curve features (one of each
kind: recompute, change an input, save and reopen, undo)."""

import math
import os
import tempfile
import unittest

import FreeCAD
import Part

import Tracer
from Tracer import curves

V = FreeCAD.Vector
TOL = 1e-7  # relative, at the default tolerances


def unwrap(angles):
    out = []
    for a in angles:
        if out:
            a += 2 * math.pi * round((out[-1] - a) / (2 * math.pi))
        out.append(a)
    return out


class CurvesApi(unittest.TestCase):
    """The macro API on FreeCAD faces, every answer known in closed form."""

    def setUp(self):
        self.sphere = Part.makeSphere(2.0).Faces[0]  # centre 0, radius 2

    def assert_circle(self, curve, centre_z, radius, tol=TOL):
        self.assertTrue(curve.closed, curve)
        self.assertEqual(curve.stop, "closed")
        for p in curve.points:
            self.assertLess(abs(p.z - centre_z), tol * radius, p)
            self.assertLess(abs(math.hypot(p.x, p.y) - radius), tol * radius, p)
        self.assertAlmostEqual(curve.length, 2 * math.pi * radius, delta=tol * 2 * math.pi * radius)

    def test_sphere_plane_section_is_the_known_circle(self):
        found = curves.section(self.sphere, V(0, 0, 1), V(0, 0, 1))
        self.assertEqual(len(found), 1)
        self.assert_circle(found[0], 1.0, math.sqrt(3.0))
        # uv are the face's own parameters: valueAt gives the points back.
        c = found[0]
        for (u, v), p in zip(c.uv[::7], c.points[::7]):
            self.assertLess((self.sphere.valueAt(u, v) - p).Length, 1e-7)

    def test_section_of_the_implicit_sphere_agrees(self):
        found = curves.section(curves.Implicit.of_face(self.sphere), V(0, 0, 1), V(0, 0, 1))
        self.assertEqual(len(found), 1)
        self.assert_circle(found[0], 1.0, math.sqrt(3.0))

    def test_torus_sections_have_the_known_component_counts(self):
        R, r = 2.0, 0.7
        torus = Part.makeTorus(R, r).Faces[0]
        # z = 0: two circles (radii R - r and R + r); z = 0.5: two; a vertical plane x = 0: two
        # circles; x = R: one figure-eight, counted as the curves the tracer returns; z = 0.9: none.
        self.assertEqual(len(curves.section(torus, V(0, 0, 0.5), V(0, 0, 1))), 2)
        self.assertEqual(len(curves.section(torus, V(0, 0, 0.9), V(0, 0, 1))), 0)
        self.assertEqual(len(curves.section(torus, V(0, 0, 0), V(1, 0, 0))), 2)
        # The bitangent plane through the centre at angle asin(r / R) gives two Villarceau
        # circles of radius R, each centred at distance r from the centre.
        a = math.asin(r / R)
        normal = V(0, -math.sin(a), math.cos(a))
        found = curves.section(torus, V(0, 0, 0), normal)
        self.assertEqual(len(found), 2)
        for c in found:
            fitted = Part.Circle(c.points[0], c.points[len(c.points) // 3], c.points[2 * len(c.points) // 3])
            self.assertAlmostEqual(fitted.Radius, R, delta=R * TOL * 10)
            self.assertAlmostEqual(fitted.Center.Length, r, delta=R * TOL * 10)
            for p in c.points:
                self.assertLess(abs((p - fitted.Center).Length - R), R * TOL * 10)

    def test_sphere_plane_intersection_in_every_pairing(self):
        plane = Part.makePlane(6, 6, V(-3, -3, 1)).Faces[0]  # z = 1
        pairs = {
            "param/param": (self.sphere, plane),
            "param/implicit": (self.sphere, curves.Implicit.plane(V(0, 0, 1), V(0, 0, 1))),
            "implicit/param": (curves.Implicit.sphere(V(0, 0, 0), 2.0), plane),
            "implicit/implicit": (curves.Implicit.sphere(V(0, 0, 0), 2.0), curves.Implicit.of_face(plane)),
        }
        for name, (a, b) in pairs.items():
            with self.subTest(name):
                found = curves.intersect(a, b)
                self.assertEqual(len(found), 1, name)
                self.assert_circle(found[0], 1.0, math.sqrt(3.0))

    def test_cylinder_sphere_intersection_in_every_pairing(self):
        # Cylinder x^2 + y^2 = 1 (z in [-3, 3]) and the sphere of radius 2: two circles at
        # z = +-sqrt(3), radius 1.
        cylinder = Part.makeCylinder(1.0, 6.0, V(0, 0, -3)).Faces[0]
        pairs = {
            "param/param": (cylinder, self.sphere),
            "param/implicit": (cylinder, curves.Implicit.of_face(self.sphere)),
            "implicit/param": (curves.Implicit.of_face(cylinder), self.sphere),
            "implicit/implicit": (curves.Implicit.cylinder(V(0, 0, 0), V(0, 0, 1), 1.0),
                                  curves.Implicit.sphere(V(0, 0, 0), 2.0)),
        }
        for name, (a, b) in pairs.items():
            with self.subTest(name):
                found = curves.intersect(a, b)
                self.assertEqual(len(found), 2, name)
                for c, z in zip(sorted(found, key=lambda c: c.points[0].z), (-math.sqrt(3), math.sqrt(3))):
                    self.assert_circle(c, z, 1.0)

    def test_helix_on_a_cylinder_is_the_exact_helix(self):
        radius, angle = 1.5, math.radians(60)
        cylinder = Part.makeCylinder(radius, 10.0).Faces[0]
        u0, v0 = 0.3, 2.0
        found = curves.helix(cylinder, (u0, v0), V(0, 0, 1), angle)
        self.assertEqual(len(found), 1)
        c = found[0]
        self.assertGreater(len(c.points), 10)
        # At angle a to the axis: dz/ds = cos a, d(theta)/ds = sin a / radius.
        # z - v0 = +-radius cot(a) (theta - u0), one sign (the handedness) along the curve.
        theta = unwrap([math.atan2(p.y, p.x) for p in c.points])
        far = max(range(len(theta)), key=lambda k: abs(theta[k] - u0))
        hand = 1.0 if (theta[far] - u0) * (c.points[far].z - v0) > 0 else -1.0
        for p, th in zip(c.points, theta):
            self.assertLess(abs(math.hypot(p.x, p.y) - radius), TOL * radius)
            z = v0 + hand * radius / math.tan(angle) * (th - u0)
            self.assertLess(abs(p.z - z), TOL * 10, (p, th))
        self.assertEqual(c.stop, "boundary")  # it runs to the top or bottom rim

    def test_helix_stops_where_no_helix_exists(self):
        # On a sphere, a curve at angle a to Z exists where the tangent plane holds such a
        # direction: |Z's tangential part| = cos(latitude) >= cos(a). From the equator at
        # a = 60 degrees it climbs to latitude 60 degrees, where the discriminant turns negative.
        found = curves.helix(self.sphere, (0.0, 0.0), V(0, 0, 1), math.radians(60), both_directions=False)
        c = found[0]
        self.assertEqual(c.stop, "no_helix")
        self.assertLess(abs(abs(c.points[-1].z) - 2.0 * math.sin(math.radians(60))), 1e-7, c.points[-1])
        for p, q in zip(c.points, c.points[1:]):  # the angle to Z holds all the way
            d = q - p
            if d.Length > 1e-3:
                self.assertLess(abs(abs(d.z) / d.Length - 0.5), 1e-3)

    def test_geodesic_parallel_on_a_sphere_lies_on_its_small_circle(self):
        sphere = Part.makeSphere(1.0).Faces[0]
        equator = [(2 * math.pi * k / 64, 0.0) for k in range(65)]
        for method in ("geodesic", "normal_section"):
            with self.subTest(method):
                found = curves.parallel(sphere, equator, 0.3, method=method)
                self.assertGreaterEqual(len(found), 1)
                for c in found:
                    for p in c.points:
                        self.assertLess(abs(abs(p.z) - math.sin(0.3)), TOL, p)

    def test_closest_point_on_a_torus_is_the_analytic_one(self):
        R, r = 2.0, 0.7
        torus = Part.makeTorus(R, r).Faces[0]
        q = V(3.0, 1.0, 1.2)
        ring = V(q.x, q.y, 0)
        ring = ring * (R / ring.Length)
        exact = ring + (q - ring) * (r / (q - ring).Length)
        found = curves.closest_point(torus, q)
        self.assertEqual(len(found), 1)
        self.assertLess((found[0].points[0] - exact).Length, 1e-9)
        self.assertAlmostEqual(found[0].distance, (q - ring).Length - r, delta=1e-9)
        u, v = found[0].uv[0]
        self.assertLess((torus.valueAt(u, v) - exact).Length, 1e-9)

    def test_sphere_silhouettes_are_the_known_circles(self):
        # Along a direction: the great circle normal to it. From a point at distance d on the
        # axis: the circle at height r^2 / d with radius r sqrt(1 - r^2 / d^2).
        for surface in (self.sphere, curves.Implicit.of_face(self.sphere)):
            with self.subTest(type(surface).__name__):
                found = curves.silhouette(surface, direction=V(0, 0, 1))
                self.assertEqual(len(found), 1)
                self.assert_circle(found[0], 0.0, 2.0)
                found = curves.silhouette(surface, eye=V(0, 0, 10))
                self.assertEqual(len(found), 1)
                self.assert_circle(found[0], 0.4, 2.0 * math.sqrt(1 - 0.04))

    def test_gradient_curve_runs_down_a_sphere_along_a_meridian(self):
        found = curves.gradient(self.sphere, V(0, 0, -1), (0.5, 0.3))
        c = found[0]
        meridian = V(-math.sin(0.5), math.cos(0.5), 0)  # normal of the meridian plane of longitude 0.5
        for p in c.points:
            self.assertLess(abs(p.dot(meridian)), TOL * 2, p)
            self.assertLess(abs(p.Length - 2.0), 1e-7)
        self.assertLess(c.points[-1].z, -2.0 + 1e-6)  # down to the south pole

    def test_isodistance_around_the_pole_of_a_sphere(self):
        # The geodesic circle of radius L around the pole (R, 0, 0) (u = v = 0, away from the
        # parametrisation's own poles): the small circle x = R cos(L / R).
        found = curves.isodistance(self.sphere, (0.0, 0.0), 1.0)
        self.assertEqual(len(found), 1)
        self.assertTrue(found[0].closed)
        for p in found[0].points:
            self.assertLess(abs(p.x - 2.0 * math.cos(0.5)), TOL * 2)
            self.assertLess(abs(p.Length - 2.0), TOL * 2)

    def test_a_curve_that_leaves_the_face_ends_exactly_on_its_boundary(self):
        # The plane x = 0.5 cuts the cylinder x^2 + y^2 = 1, z in [0, 2], in two vertical lines.
        cylinder = Part.makeCylinder(1.0, 2.0).Faces[0]
        found = curves.section(cylinder, V(0.5, 0, 0), V(1, 0, 0))
        self.assertEqual(len(found), 2)
        for c in found:
            self.assertFalse(c.closed)
            self.assertEqual((c.stop, c.start_stop), ("boundary", "boundary"))
            self.assertEqual(sorted(round(p.z, 9) for p in (c.points[0], c.points[-1])), [0.0, 2.0])
            for p in (c.points[0], c.points[-1]):
                self.assertLess(min(abs(p.z), abs(p.z - 2.0)), 1e-12, p)
            for p in c.points:
                self.assertLess(abs(p.x - 0.5), 1e-12)
                self.assertLess(abs(abs(p.y) - math.sqrt(0.75)), TOL)
            self.assertAlmostEqual(c.length, 2.0, delta=2.0 * TOL)

    def test_implicit_surface_from_a_python_callable(self):
        # The sphere of radius 2 as a callable f = (|x|^2 - 4) / 4 with its exact gradient.
        def sphere(x, y, z):
            return (x * x + y * y + z * z - 4.0) / 4.0, (x / 2.0, y / 2.0, z / 2.0)

        surface = curves.Implicit.function(sphere, box=(V(-3, -3, -3), V(3, 3, 3)), scale=2.0)
        found = curves.section(surface, V(0, 0, 1), V(0, 0, 1))
        self.assertEqual(len(found), 1)
        self.assert_circle(found[0], 1.0, math.sqrt(3.0))
        plane = Part.makePlane(6, 6, V(-3, -3, 1)).Faces[0]
        found = curves.intersect(plane, surface)
        self.assertEqual(len(found), 1)
        self.assert_circle(found[0], 1.0, math.sqrt(3.0))

    def test_intersection_from_a_start_point_finds_its_component(self):
        # From a start away from both surfaces, the gradient flow of the squared distance walks
        # to the intersection; the one component through it is traced.
        plane = Part.makePlane(6, 6, V(-3, -3, 1)).Faces[0]
        found = curves.intersect(self.sphere, plane, start=V(2.5, 0.3, 1.8))
        self.assertEqual(len(found), 1)
        self.assert_circle(found[0], 1.0, math.sqrt(3.0))

    def test_disjoint_surfaces_have_no_intersection(self):
        far = Part.makePlane(6, 6, V(-3, -3, 5)).Faces[0]
        self.assertEqual(curves.intersect(self.sphere, far), [])
        with self.assertRaises((Tracer.NotConvergedError, Tracer.InvalidInputError)):
            curves.intersect(self.sphere, far, start=V(0, 0, 3))

    def test_bad_input_names_the_problem(self):
        with self.assertRaisesRegex(Tracer.InvalidInputError, "normal"):
            curves.section(self.sphere, V(0, 0, 1), V(0, 0, 0))
        with self.assertRaisesRegex(Tracer.InvalidInputError, "NaN"):
            curves.section(self.sphere, V(0, 0, float("nan")), V(0, 0, 1))
        with self.assertRaises(Tracer.InvalidInputError):
            curves.section(None, V(0, 0, 1), V(0, 0, 1))
        with self.assertRaises(Tracer.InvalidInputError):
            curves.section(Part.makeBox(1, 1, 1), V(0, 0, 1), V(0, 0, 1))  # six faces
        plane = Part.makePlane(2, 2).Faces[0]
        with self.assertRaises(Tracer.DegenerateGeometryError):  # the field is normal to the face
            curves.gradient(plane, V(0, 0, -1), (1.0, 1.0))
        with self.assertRaisesRegex(Tracer.InvalidInputError, "off the surface|not on"):
            curves.helix(curves.Implicit.of_face(self.sphere), V(5, 0, 0), V(0, 0, 1), 0.5)
        with self.assertRaises(Tracer.InvalidInputError):
            curves.silhouette(self.sphere)
        with self.assertRaises(Tracer.InvalidInputError):
            curves.Implicit.of_face(Part.makeCylinder(1, 1).Faces[1].toNurbs().Faces[0])


class CurveFeatures(unittest.TestCase):
    """One parametric feature of each kind in a document."""

    def setUp(self):
        self.doc = FreeCAD.newDocument("TracerCurvesTest")
        self.doc.UndoMode = 1
        self.sphere = self.doc.addObject("Part::Sphere", "Sphere")
        self.sphere.Radius = 2.0
        self.cylinder = self.doc.addObject("Part::Cylinder", "Cylinder")
        self.cylinder.Radius, self.cylinder.Height = 1.0, 6.0
        self.cylinder.Placement.Base = V(0, 0, -3)
        self.plane = self.doc.addObject("Part::Plane", "Plane")
        self.plane.Length = self.plane.Width = 6
        self.plane.Placement.Base = V(-3, -3, 1)
        self.base = self.doc.addObject("Part::Circle", "Base")  # on the cylinder, at z = 0
        self.base.Radius = 1.0
        self.doc.recompute()
        self.sphere_face = (self.sphere, "Face1")
        self.side = (self.cylinder, "Face1")  # the lateral face

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)

    def make_all(self):
        T = Tracer
        return {
            "Section": T.makeSection(self.doc, self.sphere_face, V(0, 0, 1), V(0, 0, 1)),
            "Gradient": T.makeGradient(self.doc, self.sphere_face, (0.5, 0.3)),
            "ClosestPoint": T.makeClosestPoint(self.doc, self.sphere_face, V(3, 1, 1.5)),
            "Intersection": T.makeIntersection(self.doc, self.sphere_face, (self.plane, "Face1"), implicit_b=True),
            "Parallel": T.makeParallel(self.doc, self.side, (self.base, "Edge1"), 1.0),
            "IsoDistance": T.makeIsoDistance(self.doc, self.sphere_face, (0.0, 0.0), 1.0),
            "Helix": T.makeHelix(self.doc, self.side, (0.0, 1.0), direction=(0, 0, 1), angle=60.0),
            "Silhouette": T.makeSilhouette(self.doc, self.sphere_face, direction=(0, 0, 1)),
        }

    def check_all(self, made):
        sqrt3 = math.sqrt(3.0)
        section = made["Section"]
        self.assertEqual(section.Components, 1)
        self.assertIsNotNone(section.Sketch)
        self.assertEqual(len(section.Sketch.Geometry), 1)
        self.assertLess(abs(section.Sketch.Placement.Base.z - 1.0), 1e-9)
        for e in section.Shape.Edges:
            for p in e.discretize(100):  # the fitted edge, between samples too
                self.assertLess(abs(math.hypot(p.x, p.y) - sqrt3), section.FitTolerance, p)
                self.assertLess(abs(p.z - 1.0), 1e-9)
        self.assertLess(made["Gradient"].Shape.Edges[0].Vertexes[-1].Point.z, -1.99)
        closest = made["ClosestPoint"]
        q = V(3, 1, 1.5)
        self.assertAlmostEqual(closest.Distance, q.Length - 2.0, delta=1e-9)
        self.assertLess((closest.Shape.Vertexes[0].Point - q * (2.0 / q.Length)).Length, 1e-9)
        inter = made["Intersection"]
        self.assertEqual(inter.Components, 1)
        self.assertAlmostEqual(inter.Lengths[0], 2 * math.pi * sqrt3, delta=1e-6)
        parallel = made["Parallel"]  # of the circle z = 0 on the cylinder: z = 1 or z = -1
        self.assertGreaterEqual(parallel.Components, 1)
        for e in parallel.Shape.Edges:
            for p in e.discretize(50):
                self.assertLess(abs(abs(p.z) - 1.0), 1e-6, p)
        for p in made["IsoDistance"].Shape.Edges[0].discretize(50):
            self.assertLess(abs(p.x - 2.0 * math.cos(0.5)), 1e-6)
        helix = made["Helix"]
        self.assertEqual(helix.Components, 1)
        self.assertIsNone(helix.Sketch)  # a helix is not planar
        silhouette = made["Silhouette"]
        self.assertEqual(silhouette.Components, 1)
        self.assertAlmostEqual(silhouette.Lengths[0], 4 * math.pi, delta=1e-6)
        self.assertIsNotNone(silhouette.Sketch)

    def test_one_feature_of_each_kind(self):
        made = self.make_all()
        self.assertEqual(sorted(made), sorted(Tracer.features.curves.KINDS))
        for kind, obj in made.items():
            self.assertTrue(obj.isValid(), (kind, obj.State))
            self.assertEqual(obj.Kind, kind)
        self.check_all(made)

    def test_recompute_when_an_input_changes(self):
        section = Tracer.makeSection(self.doc, self.sphere_face, V(0, 0, 1), V(0, 0, 1))
        self.sphere.Radius = 3.0
        self.doc.recompute()
        self.assertAlmostEqual(section.Lengths[0], 2 * math.pi * math.sqrt(8.0), delta=1e-6)
        section.Point = V(0, 0, 5)  # misses the sphere: no curve, an empty sketch
        self.doc.recompute()
        self.assertEqual(section.Components, 0)
        self.assertEqual(len(section.Shape.Edges), 0)

    def test_save_and_reopen(self):
        self.make_all()
        path = os.path.join(os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir()), "TracerCurvesTest.FCStd")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        made = {o.Kind: o for o in self.doc.Objects if "Kind" in o.PropertiesList}
        self.assertEqual(sorted(made), sorted(Tracer.features.curves.KINDS))
        self.check_all(made)
        for obj in made.values():  # the proxies came back: they recompute
            obj.touch()
        self.doc.recompute()
        self.check_all(made)

    def test_undo_and_failure_leave_the_document_as_before(self):
        names = sorted(o.Name for o in self.doc.Objects)
        Tracer.makeSection(self.doc, self.sphere_face, V(0, 0, 1), V(0, 0, 1))
        self.doc.undo()
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), names)
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.makeSection(self.doc, self.sphere_face, V(0, 0, 1), V(0, 0, 0))
        self.assertEqual(sorted(o.Name for o in self.doc.Objects), names)


if __name__ == "__main__":
    unittest.main()
