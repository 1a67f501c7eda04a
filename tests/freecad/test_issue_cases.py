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
