"""The reliability issue's failing cases, rebuilt from their descriptions and checked by the
fuzz harness's independent grid truth (tests/fuzz): no exception, no wrong curve count at a
frame where the truth is stable, every sample within the tolerance of both surfaces.

Moving cases: face A static, the sphere of the issue's construction (radius 0.25 L, from
c + (L + r) d, d = (-1, -0.3, 0.2) normalised, moving by 2 (c - start) over [0, 1]; 41 frames,
tolerance 1e-7), or a large tilted plane sweeping a random open bicubic sheet. Static cases:
both faces still (a valid input: the same curves at every time), the tool an exact sphere."""

import os
import random
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from fuzz import tools  # noqa: E402
from fuzz.checker import check_scenario  # noqa: E402
from fuzz.families import Scenario, box_of  # noqa: E402

import FreeCAD  # noqa: E402
import Part  # noqa: E402

V = FreeCAD.Vector


def loft_tube():
    sections = [Part.Wire(Part.makeCircle(1, V(0, 0, 0))), Part.Wire(Part.Ellipse(V(0, 0, 2), 1.5, 0.8).toShape()),
                Part.Wire(Part.makeCircle(0.9, V(0, 0, 4)))]
    return Part.makeLoft(sections, False).Faces[0]


def revolved_profile():
    profile = Part.BSplineCurve()
    profile.interpolate([V(1, 0, 0), V(1.5, 0, 1), V(0.8, 0, 2), V(1.2, 0, 3)])
    return profile.toShape().revolve(V(0, 0, 0), V(0, 0, 1), 360).Faces[0]


def swept_circle():
    path = Part.BSplineCurve()
    path.interpolate([V(0, 0, 0), V(1, 0.5, 2), V(0, 1, 4), V(-1, 0, 5)])
    pipe = Part.BRepOffsetAPI.MakePipeShell(Part.Wire(path.toShape()))
    pipe.add(Part.Wire(Part.makeCircle(0.4, V(0, 0, 0), path.tangent(path.FirstParameter)[0])))
    pipe.build()
    return pipe.shape().Faces[0]


def fillet_faces():
    box = Part.makeBox(4, 3, 2)
    solid = box.makeFillet(0.6, box.Edges[:4])
    return [f for f in solid.Faces if "Cylinder" in type(f.Surface).__name__]


def random_sheet(seed):
    rng = random.Random(seed)
    n, m = rng.randint(5, 8), rng.randint(5, 8)
    poles = [[V(i, j, rng.uniform(-0.7, 0.7)) for j in range(m)] for i in range(n)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [4] + [1] * (n - 4) + [4], [4] + [1] * (m - 4) + [4],
                               list(range(n - 2)), list(range(m - 2)), False, False, 3, 3)
    return s.toShape().Faces[0]


def bspline_of(face):
    return face.toNurbs().Faces[0]


def scenario(name, face, tool=None, frames=41, static=False):
    sc = Scenario("issue12", 0, "full")
    sc.face_a = face
    c, L = box_of(face)
    sc.tool = tool or tools.sweeping_tool("sphere", random.Random(name), c, L, reference=True)
    sc.times = [k / (frames - 1) for k in range(frames)]
    if static:
        sc.times = [0.0, 0.5, 1.0]
    sc.face_info = {"case": name}
    return sc


class IssueCases(unittest.TestCase):
    def check(self, sc, kind, unverified=0):
        r = check_scenario(sc)
        self.assertIsNone(r["exception"], f"{kind}: {r['exception']}")
        self.assertEqual(r["n_wrong"], 0, f"{kind}: wrong frames {r['wrong_frames'][:3]}")
        self.assertLessEqual(r["unverified_frames"], unverified, f"{kind}: unverified frames")
        self.assertGreater(r["checked_frames"], 0, kind)
        self.assertLessEqual(r["worst_dev"], sc.tolerance + 1e-9, kind)
        print(f"{kind}: {r['checked_frames']} frames checked, fallbacks {r['fallbacks']}, "
              f"cpu {r['cpu_tracker']:.2f} s")
        return r

    def test_loft_tube_sphere(self):
        self.check(scenario("loft", loft_tube()), "loft")

    def test_revolved_bspline_profile_sphere(self):
        self.check(scenario("revolve", revolved_profile()), "revolution")

    def test_swept_circle_sphere(self):
        self.check(scenario("sweep", swept_circle(), frames=21), "sweep")

    def test_cone_with_apex_sphere_over_the_apex(self):
        cone = Part.makeCone(0, 1, 2).Faces[0]
        c, L = box_of(cone)
        # The sphere passes over the apex (0, 0, 0) itself.
        tool = tools.sweeping_tool("sphere", random.Random("apex"), (0, 0, 0), L, reference=True)
        # Limit: at t = 0.4 the sphere passes through the apex itself, where the seeding cannot
        # march the curve; the tracker marks that frame and the next unverified (not wrong).
        self.check(scenario("cone", cone, tool), "cone apex", unverified=2)

    def test_fillet_faces_sphere(self):
        faces = fillet_faces()
        self.assertEqual(len(faces), 4)
        for k, f in enumerate(faces):
            with self.subTest(fillet=k):
                self.check(scenario(f"fillet{k}", f), f"fillet face {k}")

    def test_fillet_solid_face_2_sphere(self):
        box = Part.makeBox(4, 3, 2)
        self.check(scenario("fillet Faces[2]", box.makeFillet(0.6, box.Edges[:4]).Faces[2]), "Faces[2]")

    def test_random_bicubic_sheets_tilted_plane(self):
        for seed in range(7):
            with self.subTest(sheet=seed):
                face = random_sheet(seed)
                c, L = box_of(face)
                plane = tools.sweeping_tool("plane", random.Random(f"sheet{seed}"), c, L)
                self.check(scenario(f"sheet{seed}", face, plane), f"sheet {seed}")

    def test_static_cone_and_sphere_as_rational_bsplines(self):
        # The issue's static class: cone and sphere as rational B-spline faces (also a sphere
        # whose poles lie on the cone): they raised GeometryKernelError (gp_Dir zero norm).
        cone = bspline_of(Part.makeCone(0, 0.7, 3).Faces[0])
        for axis, name in ((V(0, 0, 1), "poles off the cone"), (V(1, 0, 0), "poles on the cone")):
            with self.subTest(sphere=name):
                tool = tools.Sphere((0.35, 0.65, 1.3), 0.8, axis=(axis.x, axis.y, axis.z))
                tool.face = bspline_of(tool.face)
                self.check(scenario(name, cone, tool, static=True), name)

    def test_cone_and_sphere_as_rational_bsplines_brought_from_far_apart(self):
        # The issue's "brought together by a translation from far apart" class, on the static
        # pair above: the sphere starts clear of the cone, passes the static position at t = 0.5
        # and leaves on the other side, so that every curve is born at an event.
        cone = bspline_of(Part.makeCone(0, 0.7, 3).Faces[0])
        c = (0.35, 0.65, 1.3)
        d = tools.unit((-1.0, -0.3, 0.2))
        start = [c[k] + 4.0 * d[k] for k in range(3)]
        for axis, name in (((0, 0, 1), "poles off the cone"), ((1, 0, 0), "poles on the cone")):
            with self.subTest(sphere=name):
                tool = tools.Sphere(start, 0.8, axis=axis, velocity=[2 * (c[k] - start[k]) for k in range(3)])
                tool.face = bspline_of(tool.face)
                self.check(scenario(f"far {name}", cone, tool), f"from far apart, {name}")


if __name__ == "__main__":
    unittest.main()


DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")


class DegeneratePieces(unittest.TestCase):
    """Issue 24, case 2: pieces of one or two samples at one point. A segment cut down to its
    boundary end by an event's surgery was marched from there out of its face, not into it: the
    curve it should have become was lost, and a segment of length 0 was left in its place
    (frames verified, a whole object's wire open, `res.shape` raising)."""

    check = IssueCases.check

    def test_sheet_swept_by_plane(self):
        # The random bicubic sheet of the issue swept by a plane (its polygon face, as the issue
        # builds it): at t = 0.6 and 0.625 there were 4 and 3 curves, one of length 0 on the
        # sheet's edge u0, where the grid counts 3 and 2.
        sheet = Part.read(os.path.join(DATA, "sheet_swept_by_plane.brep")).Faces[0]
        n = V(-0.19835434, 0.01627472, 0.97999525)
        e1 = V(0, 0.99986213, -0.01660465)
        e2 = n.cross(e1)
        p0 = n * -1.8
        tool = tools.Plane((p0.x, p0.y, p0.z), (n.x, n.y, n.z), 24, velocity=(3.6 * n.x, 3.6 * n.y, 3.6 * n.z))
        tool.face = Part.Face(Part.makePolygon([p0 + e1 * 12 + e2 * 12, p0 - e1 * 12 + e2 * 12, p0 - e1 * 12 - e2 * 12,
                                                p0 + e1 * 12 - e2 * 12, p0 + e1 * 12 + e2 * 12]))
        r = self.check(scenario("sheet swept by plane", sheet, tool), "sheet swept by plane")
        self.assertEqual(r["stats"].get("degenerate_pieces"), 0)

    def test_pin_through_a_filleted_box(self):
        # The issue's pin through the box filleted on every edge: at t = 0.8, 0.85 and 0.9 the
        # wire was open where the curve is closed, and res.shape raised.
        import math
        import Tracer

        box = Part.makeBox(2, 1.5, 1, V(-1, -0.75, -0.5))
        fb = box.makeFillet(0.11, box.Edges)
        pin = Part.makeCylinder(0.175, 2.5, V(-1.108, 3.74, 0.375), V(-0.00356, -0.99025, -0.13924))
        v = V(2.5, -4.535, -0.477)
        res = Tracer.Tracker(fb, pin, fieldB=Tracer.Translation(v), t0=0, t1=1, tolerance=1e-7).run(frames=21)
        self.assertEqual(res.stats["degenerate_pieces"], 0)
        self.assertEqual(res.stats["unverified_frames"], 0)
        for k, f in enumerate(res.frames):
            shape = res.shape(k)
            moved = pin.translated(v * f.time)
            # The boundaries of two solids meet in closed curves: every wire is closed, and
            # every sample lies on both shells.
            for w in f.wires:
                self.assertTrue(w.closed, f.time)
                for p in w.points[::5]:
                    vp = Part.Vertex(p)
                    self.assertLess(vp.distToShape(fb)[0], 1e-7, f.time)
                    self.assertLess(vp.distToShape(moved)[0], 1e-7, f.time)
            # The curves' length against FreeCAD's section (planes, fillet cylinders and spheres,
            # a cylinder and its discs: the section is valid here).
            exact = fb.section(moved).Length
            self.assertAlmostEqual(sum(e.Length for e in shape.Edges), exact, delta=1e-3 * max(exact, 1e-3) + 1e-6,
                                   msg=f"t={f.time}")
            if 0.78 <= f.time <= 0.9:
                self.assertEqual(len(f.wires), 1, f.time)
        self.assertFalse(math.isnan(res.first_contact))
