"""Tracer.curves.intersect on FreeCAD faces (issue 16): the whole loop of a cone (apex included,
in every FreeCAD form of it) and a sphere, against a truth computed here; and the isolated
points where faces only touch (.points, of kind 'contact', with their (u, v) on both faces),
against exact points and against face.section's vertices (which are among them; it misses
some)."""

import math
import random
import unittest
import warnings

import numpy
import FreeCAD
import Part

from Tracer import curves

V = FreeCAD.Vector


# --- the cone and sphere of the issue --------------------------------------------------------

H, RB = 3.0, 0.7  # the cone's height and base radius
C, RS = V(0.35, 0.65, 1.3), 0.8  # the sphere


def loop_truth(apex_top, n=256):
    """The loop's length, independent of the tracer: the cone unrolled onto its development
    (L the slant distance from the apex, psi = phi sin(alpha)), where the loop is star-shaped
    about the image of the cone point nearest to the sphere's centre; on each ray the one zero
    of |X - c|^2 - R^2 (bisection), polygons of n, 2n and 4n points extrapolated twice. Also a
    point on the loop."""
    slant = math.hypot(H, RB)
    sin_a, cos_a = RB / slant, H / slant

    def cone(L, psi):
        phi, rho = psi / sin_a, L * sin_a
        return (rho * math.cos(phi), rho * math.sin(phi), H - L * cos_a if apex_top else L * cos_a)

    phic, rhoc = math.atan2(C.y, C.x), math.hypot(C.x, C.y)
    along = rhoc * sin_a + ((H - C.z) if apex_top else C.z) * cos_a
    xc, yc = along * math.cos(phic * sin_a), along * math.sin(phic * sin_a)

    def point(r, theta):
        x, y = xc + r * math.cos(theta), yc + r * math.sin(theta)
        return cone(math.hypot(x, y), math.atan2(y, x))

    def f(r, theta):
        p = point(r, theta)
        return (p[0] - C.x) ** 2 + (p[1] - C.y) ** 2 + (p[2] - C.z) ** 2 - RS * RS

    def polygon(m):
        pts = []
        for i in range(m):
            theta = 2 * math.pi * i / m
            a, step = 0.0, RS / 50
            b = step
            while f(b, theta) < 0:
                a, b = b, b + step
            for _ in range(60):
                mid = 0.5 * (a + b)
                a, b = (mid, b) if f(mid, theta) < 0 else (a, mid)
            pts.append(point(0.5 * (a + b), theta))
        return sum(math.dist(pts[i], pts[(i + 1) % m]) for i in range(m)), pts

    l1, pts = polygon(n)
    l2, _ = polygon(2 * n)
    l4, _ = polygon(4 * n)
    r1, r2 = (4 * l2 - l1) / 3, (4 * l4 - l2) / 3
    return (16 * r2 - r1) / 15, V(*pts[n // 5])


def clamped_cone(apex_top):
    """The cone as the issue has it: a rational B-spline surface of revolution over a
    non-periodic circle (FreeCAD's setNotPeriodic leaves its knots past its bounds)."""
    circle = Part.Circle(V(0, 0, 0), V(0, 0, 1), 1.0).toShape().toNurbs().Edges[0].Curve
    circle.setNotPeriodic()
    poles, weights = circle.getPoles(), circle.getWeights()
    za, zb = (H, 0.0) if apex_top else (0.0, H)
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots([[V(0, 0, za), V(p.x * RB, p.y * RB, zb)] for p in poles],
                               circle.getMultiplicities(), [2, 2], circle.getKnots(), [0, 1], False, False,
                               2, 1, [[w, w] for w in weights])
    return s.toShape()


def cone_forms(apex_top):
    """The lateral face of Part.makeCone (r1 at z = 0, r2 at z = h), its toNurbs(), a revolved
    line and its toNurbs(), and the clamped B-spline of revolution."""
    r1, r2 = (RB, 0.0) if apex_top else (0.0, RB)
    cone = [f for f in Part.makeCone(r1, r2, H).Faces if isinstance(f.Surface, Part.Cone)][0]
    apex, rim = (V(0, 0, H), V(RB, 0, 0)) if apex_top else (V(0, 0, 0), V(RB, 0, H))
    revolved = Part.LineSegment(apex, rim).toShape().revolve(V(0, 0, 0), V(0, 0, 1), 360).Faces[0]
    return {"makeCone": cone, "toNurbs": cone.toNurbs().Faces[0], "revolved line": revolved,
            "revolved line toNurbs": revolved.toNurbs().Faces[0], "clamped B-spline": clamped_cone(apex_top)}


class ConeSphereLoop(unittest.TestCase):
    """Defect 1: one closed loop, of the truth's length within 1e-6, whichever form the cone has,
    whichever way the sphere is turned (a pole on the loop), A and B either way."""

    def test_the_loop_is_whole(self):
        worst = 0.0
        for apex_top in (True, False):
            truth, on_loop = loop_truth(apex_top)
            if apex_top:
                self.assertAlmostEqual(truth, 4.11, delta=0.01)  # the loop
            axis = on_loop - C
            spheres = {"z up": Part.makeSphere(RS, C).Faces[0],
                       "north pole on the loop": Part.makeSphere(RS, C, axis).Faces[0],
                       "south pole on the loop": Part.makeSphere(RS, C, -axis).Faces[0]}
            for cname, cone in cone_forms(apex_top).items():
                for sname, sphere in spheres.items():
                    for a, b in ((cone, sphere), (sphere, cone)):
                        what = f"apex {'top' if apex_top else 'origin'}, {cname}, sphere {sname}"
                        found = curves.intersect(a, b)
                        self.assertEqual(len(found), 1, what)
                        self.assertTrue(found[0].closed, what)
                        self.assertEqual(found.points, [], what)
                        self.assertTrue(found.complete, what)
                        error = abs(found[0].length - truth) / truth
                        worst = max(worst, error)
                        self.assertLess(error, 1e-6, what)
                        for p in found[0].points[::9]:
                            self.assertAlmostEqual((p - C).Length, RS, delta=1e-9)
        print(f"cone/sphere: worst relative length error {worst:.2e}")


# --- faces that touch ------------------------------------------------------------------------


def graph_face(du, dv, x0, x1, y0, y1, f):
    """z = f(x, y), a polynomial of degree du in x and dv in y, over [x0, x1] x [y0, y1], as one
    exact Bezier patch (x, y affine in the parameters; the heights' Bernstein coefficients by
    interpolation at the uniform nodes)."""
    def basis(n):
        return numpy.array([[math.comb(n, j) * (i / n) ** j * (1 - i / n) ** (n - j) for j in range(n + 1)]
                            for i in range(n + 1)])

    xs = [x0 + (x1 - x0) * i / du for i in range(du + 1)]
    ys = [y0 + (y1 - y0) * j / dv for j in range(dv + 1)]
    F = numpy.array([[f(x, y) for y in ys] for x in xs])
    Cz = numpy.linalg.solve(basis(du), numpy.linalg.solve(basis(dv), F.T).T)
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots([[V(xs[i], ys[j], Cz[i, j]) for j in range(dv + 1)] for i in range(du + 1)],
                               [du + 1, du + 1], [dv + 1, dv + 1], [0, 1], [0, 1], False, False, du, dv)
    return s.toShape().Faces[0]


def plane_square(centre, normal, half):
    return Part.Plane(centre, normal).toShape(-half, half, -half, half).Faces[0]


def section_vertices(a, b):
    """The vertices of face.section that end no edge: OCCT's isolated points."""
    s = a.section(b)
    ends = [v.Point for e in s.Edges for v in e.Vertexes]
    return [v.Point for v in s.Vertexes if all((v.Point - q).Length > 1e-7 for q in ends)]


class TouchingFaces(unittest.TestCase):
    """Defect 2: where faces only touch, their contact points (exact within 1e-9, and with their
    (u, v) on both faces), and no spurious curve; face.section gives the same vertices."""

    def check(self, a, b, exact, curves_expected=0, length=0.0, what=""):
        for first, second in ((a, b), (b, a)):
            found = curves.intersect(first, second)
            self.assertEqual(len(found), curves_expected, what)
            self.assertAlmostEqual(sum(c.length for c in found), length, delta=1e-7, msg=what)
            self.assertEqual(len(found.points), len(exact), what)
            for q in exact:
                p = min(found.points, key=lambda p: (p.point - q).Length)
                self.assertEqual(p.kind, "contact")
                self.assertLess((p.point - q).Length, 1e-9, what)
                self.assertLess((first.valueAt(*p.uv) - q).Length, 1e-9, what)
                self.assertLess((second.valueAt(*p.uv_b) - q).Length, 1e-9, what)
            # face.section's isolated vertices are among them (to OCCT's precision); it misses
            # some (a flat patch on an elliptic one: an empty section).
            occt = section_vertices(first, second)
            for o in occt:
                self.assertTrue(any((q - o).Length < 1e-6 for q in exact), f"{what}: section's vertex {o}")
            missed = [q for q in exact if all((q - o).Length >= 1e-6 for o in occt)]
            if missed:
                print(f"  face.section misses {len(missed)} of {len(exact)} ({what})")

    def test_a_plane_tangent_to_a_sphere(self):
        c, r = V(0.2, -0.1, 0.4), 1.3
        sphere = Part.makeSphere(r, c).Faces[0]
        d = V(0.3, -0.5, 0.8).normalize()
        self.check(sphere, plane_square(c + d * r, d, 0.6), [c + d * r], what="generic point")
        up = V(0, 0, 1)
        self.check(sphere, plane_square(c + up * r, up, 0.6), [c + up * r], what="at the pole")

    def test_a_static_tracker_frame_gives_the_contact_points(self):
        # Two static faces are a valid Tracker input: every frame has the contact point, exact.
        import Tracer

        c, r = V(0.2, -0.1, 0.4), 1.3
        sphere = Part.makeSphere(r, c).Faces[0]
        d = V(0.3, -0.5, 0.8).normalize()
        exact = c + d * r
        res = Tracer.Tracker(sphere, plane_square(exact, d, 0.6)).run(frames=3)
        for f in res.frames:
            self.assertEqual(f.loop_count, 0)
            self.assertEqual(len(f.points), 1)
            self.assertEqual(f.points[0].kind, "contact")
            self.assertLess((f.points[0].point - exact).Length, 1e-9)
        # A moving face's contacts are events: a frame at one's very time (here t0, the plane
        # leaving the sphere) holds its point, the others none.
        moving = Tracer.Tracker(sphere, plane_square(exact, d, 0.6), fieldB=Tracer.Translation(d * 0.1)).run(frames=2)
        self.assertEqual([len(f.points) for f in moving.frames], [1, 0])
        self.assertLess((moving.frames[0].points[0] - exact).Length, 1e-9)
        self.assertEqual(moving.frames[0].loop_count, 0)

    def test_a_flat_patch_on_an_elliptic_one(self):
        bowl = graph_face(2, 2, -1, 1, -1, 1, lambda x, y: x * x + 0.5 * y * y + 0.3 * x * y)
        self.check(bowl, plane_square(V(0, 0, 0), V(0, 0, 1), 0.7), [V(0, 0, 0)], what="bowl")

    def test_an_edge_touching_a_plane(self):
        # z = x^2 + y^2 + x on [0, 1] x [-1, 1] meets z = 0 only at the origin, on its edge x = 0.
        a = graph_face(2, 2, 0, 1, -1, 1, lambda x, y: x * x + y * y + x)
        self.check(a, plane_square(V(0, 0, 0), V(0, 0, 1), 2), [V(0, 0, 0)], what="edge")

    def test_two_patches_that_meet_only_at_two_corners(self):
        roof = graph_face(1, 1, 0, 1, 0, 1, lambda x, y: x + y - 2 * x * y)
        floor = graph_face(1, 1, 0, 1, 0, 1, lambda x, y: 0.0)
        self.check(roof, floor, [V(0, 0, 0), V(1, 1, 0)], what="corners")
        found = curves.intersect(roof, floor)
        self.assertEqual(sorted(p.place for p in found.points), ["corner_a", "corner_a"])
        self.assertEqual(sorted(p.boundary for p in found.points), ["u0v0", "u1v1"])

    def test_two_ruled_patches_that_cross_along_a_line_and_touch_at_a_corner(self):
        # A: z = xy; B: z = xy + (x - 0.5)(x + y - 1.4), ruled along x = const, on [0, 0.8] x
        # [-0.5, 0.6]: the segment x = 0.5 and B's corner (0.8, 0.6).
        a = graph_face(1, 1, -1, 1, -1, 1, lambda x, y: x * y)
        b = graph_face(2, 1, 0, 0.8, -0.5, 0.6, lambda x, y: x * y + (x - 0.5) * (x + y - 1.4))
        self.check(a, b, [V(0.8, 0.6, 0.48)], curves_expected=1, length=1.1 * math.sqrt(1.25), what="ruled")

    def test_tangent_on_curves_gives_curves_not_points(self):
        # z = x^2 - y^2 on its tangent plane: the two diagonals through the origin, no point.
        saddle = graph_face(2, 2, -1, 1, -1, 1, lambda x, y: x * x - y * y)
        found = curves.intersect(saddle, plane_square(V(0, 0, 0), V(0, 0, 1), 0.7))
        self.assertEqual(len(found), 2)
        self.assertEqual(found.points, [])
        self.assertAlmostEqual(sum(c.length for c in found), 4 * 0.7 * math.sqrt(2), delta=1e-7)

    def test_a_contact_along_a_curve_is_reported_incomplete(self):
        # A torus lying on a plane touches it along a circle: not reported, but said so.
        torus = Part.makeTorus(2, 0.7).Faces[0]
        plane = plane_square(V(0, 0, -0.7), V(0, 0, 1), 3)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            found = curves.intersect(torus, plane)
        self.assertFalse(found.complete)
        self.assertTrue(any("not reported" in str(w.message) for w in caught))

    def test_implicit_surfaces_have_no_points_searched(self):
        found = curves.intersect(curves.Implicit.sphere(V(0, 0, 0), 1), plane_square(V(0, 0, 1), V(0, 0, 1), 1))
        self.assertEqual(found.points, [])


class StaticFamily(unittest.TestCase):
    """Random spheres touching spheres from outside and inside: one contact point each, no
    curve (0 missed points); and spheres cut near a pole: one loop each (0 missed curves)."""

    def test_random_tangent_spheres(self):
        rng = random.Random(16)
        for k in range(6):
            ca = V(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
            d = V(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalize()
            ra, rb = rng.uniform(0.8, 1.5), rng.uniform(0.3, 0.7)
            cb = ca + d * ((ra - rb) if k % 2 else (ra + rb))
            found = curves.intersect(Part.makeSphere(ra, ca).Faces[0], Part.makeSphere(rb, cb).Faces[0])
            self.assertEqual(len(found), 0)
            self.assertEqual(len(found.points), 1)
            self.assertLess((found.points[0].point - (ca + d * ra)).Length, 1e-9)

    def test_small_loops_round_a_pole(self):
        sphere = Part.makeSphere(1.0).Faces[0]
        for eps in (1e-2, 1e-4, 1e-6):
            found = curves.intersect(sphere, plane_square(V(0, 0, 1 - eps), V(0, 0, 1), 0.5))
            self.assertEqual(len(found), 1)
            self.assertTrue(found[0].closed)
            r = math.sqrt(2 * eps - eps * eps)
            self.assertAlmostEqual(found[0].length, 2 * math.pi * r, delta=1e-6 * 2 * math.pi * r)


if __name__ == "__main__":
    unittest.main()
