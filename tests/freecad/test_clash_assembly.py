"""The Assembly form of the clash study (Tracer.AssemblyMotion, issue 26 part 3), on FreeCAD 1.0's
Assembly workbench, checked against answers made without the tracker or the solver:

- an arm on a revolute joint over a grounded base, driven from 0 to 90 degrees, a clamp fixed to
  the arm (a rigid sub-assembly), a post and a wall the arm and the clamp run into, and a block
  nothing meets (the arm's tip and the clamp's top filleted). The arm and the
  clamp turn exactly (Tracer.Rotation about the pivot, 90 degrees), the rest stays; the clash
  table against the sampled check at 1001 angles (the parts placed by the analytic turn about
  the pivot, every pair whose boxes meet by shape.section and shape.common): every sampled
  contact is in the table, within its intervals; every interval's ends between the samples
  that bracket them; the post/arm interval at its analytic angles 45 -+ asin(9/50) degrees;
- a crank-slider (a crank driven 0 to 90 degrees, a rod, a slider on a slider joint): the rod
  and the slider on keyframe chains, refined until the chains depart from the solved motion by
  less than the tolerance at the midpoints; the chain against the analytic crank-slider at 401
  times; the cap: too few keyframes allowed says so (capped, a warning, the departure as
  measured against the analytic motion);
- the document is as it was after each (placements, joints, nothing touched), and the Clash
  study feature made from the assembly;
- bad input raises InvalidInputError naming the problem; on FreeCAD 0.20 (no Assembly
  workbench) the assembly tests skip and AssemblyMotion raises InvalidInputError saying so.
"""

import json
import math
import os
import tempfile
import unittest
import warnings

import FreeCAD
import Part

import Tracer
from Tracer import compat

V = FreeCAD.Vector
HAS_ASSEMBLY = compat.has_assembly()
NO_ASSEMBLY = f"FreeCAD {'.'.join(FreeCAD.Version()[:2])} has no Assembly workbench (FreeCAD 1.0's)"

PIVOT = V(0, 0, 5)  # the revolute joint's axis: vertical, through the pivot
POST = (50.0, 45.0, 4.0)  # the post's distance from the pivot, direction (degrees) and radius
ARM_HALF_WIDTH = 5.0


def _vertex(obj, point):
    for i, v in enumerate(obj.Shape.Vertexes):
        if (v.Point - point).Length < 1e-9:
            return f"Vertex{i + 1}"
    raise AssertionError(f"{obj.Label} has no vertex at {point}")


def _feature(asm, name, shape, placement):
    obj = asm.newObject("Part::Feature", name)
    obj.Shape = shape
    obj.Placement = placement
    return obj


def _filleted_box(length, width, height, edges):
    box = Part.makeBox(length, width, height)
    chosen = [e for e in box.Edges if edges(e)]
    return box.makeFillet(1.0, chosen)


def _joint(asm, kind, ref1, ref2, offset1=None, offset2=None):
    import JointObject
    import UtilsAssembly

    jg = UtilsAssembly.getJointGroup(asm)
    j = jg.newObject("App::FeaturePython", kind)
    JointObject.Joint(j, JointObject.JointTypes.index(kind))
    if offset1 is not None:
        j.Offset1 = offset1
    if offset2 is not None:
        j.Offset2 = offset2
    (o1, v1), (o2, v2) = ref1, ref2
    j.Proxy.setJointConnectors(j, [[asm, [f"{o1.Name}.{v1}", f"{o1.Name}.{v1}"]],
                                   [asm, [f"{o2.Name}.{v2}", f"{o2.Name}.{v2}"]]])
    return j


def _ground(asm, obj):
    import JointObject
    import UtilsAssembly

    g = UtilsAssembly.getJointGroup(asm).newObject("App::FeaturePython", f"Ground{obj.Name}")
    JointObject.GroundedJoint(g, obj)
    return g


def make_arm_assembly(doc, kind="Revolute"):
    """The arm assembly at 0 degrees, the arm on a `kind` joint (revolute or cylindrical);
    returns (assembly, that joint, parts by name)."""
    asm = doc.addObject("Assembly::AssemblyObject", "Assembly")
    asm.newObject("Assembly::JointGroup", "Joints")
    parts = {}
    parts["Base"] = _feature(asm, "Base", Part.makeBox(200, 120, 10), FreeCAD.Placement(V(-100, -60, -20), FreeCAD.Rotation()))
    # The arm: 80 x 10 x 10, its far vertical edges filleted; its point (5, 5, 0) on the pivot.
    arm = _filleted_box(80, 10, 10, lambda e: e.BoundBox.XMin > 79 and e.BoundBox.ZLength > 9)
    parts["Arm"] = _feature(asm, "Arm", arm, FreeCAD.Placement(V(-5, -5, 5), FreeCAD.Rotation()))
    # The clamp: 6 x 6 x 10 over the arm's end (2 above it), its top edges filleted.
    clamp = _filleted_box(6, 6, 10, lambda e: e.BoundBox.ZMin > 9.9)
    parts["Clamp"] = _feature(asm, "Clamp", clamp, FreeCAD.Placement(V(52, -3, 17), FreeCAD.Rotation()))
    d, deg, r = POST
    c = V(d * math.cos(math.radians(deg)), d * math.sin(math.radians(deg)), 0)
    parts["Post"] = _feature(asm, "Post", Part.makeCylinder(r, 20), FreeCAD.Placement(c, FreeCAD.Rotation()))
    # The wall at 75 degrees, above the arm: the clamp runs into it.
    parts["Wall"] = _feature(asm, "Wall", Part.makeBox(10, 4, 12, V(50, -1.5, 18)),
                             FreeCAD.Placement(V(), FreeCAD.Rotation(V(0, 0, 1), 75)))
    parts["Far"] = _feature(asm, "Far", Part.makeBox(20, 20, 20), FreeCAD.Placement(V(-80, -50, 0), FreeCAD.Rotation()))
    doc.recompute()
    for name in ("Base", "Post", "Wall", "Far"):
        _ground(asm, parts[name])
    base, arm = parts["Base"], parts["Arm"]
    rev = _joint(asm, kind, (base, _vertex(base, V(-100, -60, -20))), (arm, _vertex(arm, V(-5, -5, 5))),
                 offset1=FreeCAD.Placement(V(100, 60, 25), FreeCAD.Rotation()),
                 offset2=FreeCAD.Placement(V(5, 5, 0), FreeCAD.Rotation()))
    clamp = parts["Clamp"]
    _joint(asm, "Fixed", (arm, _vertex(arm, V(-5, -5, 5))), (clamp, _vertex(clamp, V(52, -3, 17))),
           offset1=FreeCAD.Placement(V(57, 2, 12), FreeCAD.Rotation()))
    assert asm.solve() == 0
    doc.recompute()
    return asm, rev, parts


def turned(shape, deg):
    """The shape turned by deg degrees about the pivot's axis (the analytic motion of the arm)."""
    s = shape.copy()
    r = FreeCAD.Rotation(V(0, 0, 1), deg)
    s.Placement = FreeCAD.Placement(PIVOT - r.multVec(PIVOT), r).multiply(s.Placement)
    return s


def sampled_check(shapes, moving, angles):
    """At each angle, every pair whose boxes meet (the `moving` names turned by the angle,
    the rest in place) by shape.section (surfaces meet: an edge or a vertex) and shape.common
    (volumes overlap). Returns ({(a, b): [indices of the angles where they touch]}, [(a, b,
    angle) where the volumes overlap with no surface contact])."""
    names = list(shapes)
    hits, inside = {}, []
    for k, deg in enumerate(angles):
        placed = {n: turned(shapes[n], deg) if n in moving else shapes[n] for n in names}
        boxes = {n: s.BoundBox for n, s in placed.items()}
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                if not boxes[a].intersect(boxes[b]):
                    continue
                sec = placed[a].section(placed[b])
                if sec.Edges or sec.Vertexes:
                    hits.setdefault((a, b), []).append(k)
                elif placed[a].common(placed[b]).Volume > 1e-9:
                    inside.append((a, b, deg))
    return hits, inside


def document_state(doc):
    """Every object's placement-like properties and touched flag, to compare before and after."""
    out = {}
    for o in doc.Objects:
        props = {}
        for p in ("Placement", "Placement1", "Placement2", "Offset1", "Offset2", "JointType", "Detach1", "Detach2",
                  "Activated"):
            if hasattr(o, p):
                v = getattr(o, p)
                props[p] = (tuple(v.Base) + tuple(v.Rotation.Q)) if isinstance(v, FreeCAD.Placement) else v
        props["touched"] = "Touched" in o.State
        out[o.Name] = props
    return out


class AssemblyDocument(unittest.TestCase):
    """A document holding the assembly `make` builds, for the class's tests."""

    make = staticmethod(make_arm_assembly)

    @classmethod
    def setUpClass(cls):
        cls.doc = FreeCAD.newDocument(cls.__name__)
        cls.asm, cls.joint, cls.objects = cls.make(cls.doc)

    @classmethod
    def tearDownClass(cls):
        FreeCAD.closeDocument(cls.doc.Name)


@unittest.skipUnless(HAS_ASSEMBLY, NO_ASSEMBLY)
class ArmAssembly(AssemblyDocument):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.before = document_state(cls.doc)
        cls.motion = Tracer.AssemblyMotion(cls.asm, cls.joint, 0.0, 90.0, tolerance=1e-7)
        cls.after = document_state(cls.doc)
        cls.res = cls.motion.study().run(frames=101)
        cls.names = [name for _, _, name in cls.motion.parts]

    def test_document_unchanged(self):
        self.assertEqual(self.before, self.after)

    def test_motions_are_exact_turns(self):
        kinds = dict(zip(self.names, self.motion.kinds))
        self.assertEqual(kinds, {"Base": "Static", "Arm": "Rotation", "Clamp": "Rotation", "Post": "Static",
                                 "Wall": "Static", "Far": "Static"})
        self.assertFalse(self.motion.capped)
        self.assertLessEqual(self.motion.departure, 1e-7)
        for pm in self.motion.part_motions:
            if pm.kind != "Rotation":
                continue
            m = pm.motion
            self.assertAlmostEqual(m.angle, 90.0, delta=1e-9)
            axis = V(*m.axis)
            self.assertLess(axis.cross(V(0, 0, 1)).Length, 1e-12)
            self.assertGreater(axis.z, 0)
            off = V(*m.center) - PIVOT
            self.assertLess((off - axis * off.dot(axis)).Length, 1e-9)  # the axis through the pivot
            # The part's shape at the start is the one placed at 0 degrees.
            obj = self.objects[pm.name]
            self.assertTrue(pm.shape.Placement.isSame(obj.Placement, 1e-12), pm.name)
            # And the solved placements are the analytic turn at every solve.
            for t, g in pm.placements.items():
                r = FreeCAD.Rotation(V(0, 0, 1), 90.0 * t)
                exact = FreeCAD.Placement(PIVOT - r.multVec(PIVOT), r).multiply(obj.Placement)
                self.assertTrue(g.isSame(exact, 1e-9), (pm.name, t, g, exact))
        self.assertEqual(self.motion.keyframes[0], 0.0)
        self.assertEqual(self.motion.keyframes[-1], 1.0)
        self.assertEqual(self.motion.values[-1], 90.0)

    def test_table_against_the_sampled_check(self):
        shapes = {n: s for s, _, n in self.motion.parts}
        shapes = {n: self.objects[n].Shape.copy() for n in shapes}  # the document's own shapes at 0 degrees
        angles = [90.0 * i / 1000 for i in range(1001)]
        hits, inside = sampled_check(shapes, {"Arm", "Clamp"}, angles)
        self.assertEqual(inside, [])  # no part within another without a surface contact
        self.assertIn(("Arm", "Post"), hits)
        self.assertIn(("Clamp", "Post"), hits)
        self.assertIn(("Clamp", "Wall"), hits)
        rows = {(self.names[r.parts[0]], self.names[r.parts[1]]): r for r in self.res.clashes}
        step = 1.0 / 1000
        frame_step = 1.0 / (len(self.res.frames) - 1)
        frames = [f.time for f in self.res.frames]
        inexact = []
        for (a, b), ks in hits.items():
            self.assertIn((a, b), rows, f"{a} / {b} touch at {[angles[k] for k in ks[:3]]} degrees")
            row = rows[(a, b)]
            for k in ks:
                t = k / 1000
                self.assertTrue(any(lo - 1e-9 <= t <= hi + 1e-9 for lo, hi in row.intervals), (row, t))
            # Each interval's ends between the samples that bracket them: what sampling resolves.
            # An end no event explains is seen at a frame (its contact event not exact): then it
            # is that frame's time, and within a frame step of the samples.
            ends = {(e.kind, e.time): e.exact for e in row.events if e.kind in ("contact_begin", "contact_end")}
            for lo, hi in row.intervals:
                inner = [k for k in ks if lo - 1e-9 <= k / 1000 <= hi + 1e-9]
                self.assertTrue(inner, (row, lo, hi))
                for kind, t, gap in (("contact_begin", lo, inner[0] / 1000 - lo), ("contact_end", hi, hi - inner[-1] / 1000)):
                    exact = ends[(kind, t)]
                    if exact:
                        self.assertLessEqual(gap, step + 1e-9, (row, kind, t))
                    else:
                        inexact.append((a, b, kind, t))
                        self.assertTrue(any(abs(t - f) < 1e-12 for f in frames), (row, kind, t))
                        self.assertLessEqual(gap, step + frame_step + 1e-9, (row, kind, t))
        print(f"\n  clash table: {[(k, [(round(lo * 90, 4), round(hi * 90, 4)) for lo, hi in r.intervals]) for k, r in rows.items()]}"
              f"\n  sampled at 1001 angles: {[(k, angles[v[0]], angles[v[-1]]) for k, v in hits.items()]}"
              f"\n  ends seen at a frame (no exact event): {inexact}")
        # Every row of the table is seen by the sampled check: nothing more, nothing less.
        self.assertEqual(sorted(rows), sorted(hits))
        # The pairs that never meet are never tracked.
        near = {(self.names[p["a"]], self.names[p["b"]]) for p in self.res.near}
        for other in self.names:
            if other != "Far":
                self.assertNotIn(tuple(sorted(("Far", other), key=self.names.index)), near)
        self.assertEqual(self.res.stats["fallbacks"], 0)

    def test_chains_where_not_exact(self):
        # exact=False: the arm and the clamp on keyframe chains. A screw chain through turns
        # about one axis is that turn: the first 5 keyframes do, and the table is the same.
        m = Tracer.AssemblyMotion(self.asm, self.joint, 0.0, 90.0, tolerance=1e-7, exact=False)
        kinds = dict(zip(self.names, m.kinds))
        self.assertEqual((kinds["Arm"], kinds["Clamp"], kinds["Post"]), ("Placements", "Placements", "Static"))
        self.assertEqual(len(m.keyframes), 5)
        self.assertLess(m.departure, 1e-9)
        res = m.study().run(frames=101)
        self.assertEqual([r.parts for r in res.clashes], [r.parts for r in self.res.clashes])
        for a, b in zip(res.clashes, self.res.clashes):
            for (lo, hi), (xlo, xhi) in zip(a.intervals, b.intervals):
                self.assertAlmostEqual(lo, xlo, delta=1e-8)
                self.assertAlmostEqual(hi, xhi, delta=1e-8)

    def test_post_interval_is_analytic(self):
        # The arm's sides (5 from its centre line) reach the post (radius 4, 50 from the pivot at
        # 45 degrees) while 50 |sin(45 deg - angle)| <= 9.
        d, deg, r = POST
        half = math.degrees(math.asin((ARM_HALF_WIDTH + r) / d))
        row = next(r for r in self.res.clashes if {self.names[i] for i in r.parts} == {"Arm", "Post"})
        self.assertEqual(len(row.intervals), 1)
        lo, hi = row.intervals[0]
        self.assertAlmostEqual(lo * 90, deg - half, delta=1e-6)
        self.assertAlmostEqual(hi * 90, deg + half, delta=1e-6)


def make_crank_slider(doc):
    """A crank (radius 20, on a revolute joint at the origin) driving a rod (length 60) and a
    slider on the x axis; returns (assembly, crank joint, parts by name)."""
    asm = doc.addObject("Assembly::AssemblyObject", "CrankSlider")
    asm.newObject("Assembly::JointGroup", "Joints")
    p = {}
    p["Frame"] = _feature(asm, "Frame", Part.makeBox(140, 60, 5), FreeCAD.Placement(V(-30, -30, -20), FreeCAD.Rotation()))
    # The crank from the origin along x: pivot at its local (0, 0, 0), pin at (20, 0, 0).
    p["Crank"] = _feature(asm, "Crank", Part.makeBox(28, 8, 4, V(-4, -4, 0)), FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation()))
    # The rod from the crank's pin (20, 0) to the slider's pin (80, 0), above the crank.
    p["Rod"] = _feature(asm, "Rod", Part.makeBox(68, 6, 4, V(-4, -3, 0)), FreeCAD.Placement(V(20, 0, 6), FreeCAD.Rotation()))
    p["Slider"] = _feature(asm, "Slider", Part.makeBox(16, 16, 6, V(-8, -8, 0)), FreeCAD.Placement(V(80, 0, 12), FreeCAD.Rotation()))
    doc.recompute()
    _ground(asm, p["Frame"])
    frame = p["Frame"]
    corner = _vertex(frame, V(-30, -30, -20))
    crank_j = _joint(asm, "Revolute", (frame, corner), (p["Crank"], _vertex(p["Crank"], V(-4, -4, 0))),
                     offset1=FreeCAD.Placement(V(30, 30, 20), FreeCAD.Rotation()),
                     offset2=FreeCAD.Placement(V(4, 4, 0), FreeCAD.Rotation()))
    _joint(asm, "Revolute", (p["Crank"], _vertex(p["Crank"], V(-4, -4, 0))), (p["Rod"], _vertex(p["Rod"], V(16, -3, 6))),
           offset1=FreeCAD.Placement(V(24, 4, 6), FreeCAD.Rotation()),
           offset2=FreeCAD.Placement(V(4, 3, 0), FreeCAD.Rotation()))
    _joint(asm, "Ball", (p["Rod"], _vertex(p["Rod"], V(16, -3, 6))), (p["Slider"], _vertex(p["Slider"], V(72, -8, 12))),
           offset1=FreeCAD.Placement(V(64, 3, 0), FreeCAD.Rotation()),
           offset2=FreeCAD.Placement(V(8, 8, -6), FreeCAD.Rotation()))
    _joint(asm, "Slider", (frame, corner), (p["Slider"], _vertex(p["Slider"], V(72, -8, 12))),
           offset1=FreeCAD.Placement(V(30, 30, 32), FreeCAD.Rotation(V(0, 1, 0), 90)),
           offset2=FreeCAD.Placement(V(8, 8, 0), FreeCAD.Rotation(V(0, 1, 0), 90)))
    assert asm.solve() == 0
    doc.recompute()
    return asm, crank_j, p


def crank_slider_at(deg):
    """The analytic placements (relative to 0 degrees) of the crank, the rod and the slider."""
    a = math.radians(deg)
    pin = V(20 * math.cos(a), 20 * math.sin(a), 0)
    x = pin.x + math.sqrt(60 ** 2 - pin.y ** 2)
    rod_angle = math.degrees(math.atan2(-pin.y, x - pin.x))
    crank = FreeCAD.Placement(V(), FreeCAD.Rotation(V(0, 0, 1), deg))
    # The rod's point (20, 0) goes to the pin, turned by rod_angle about z.
    r = FreeCAD.Rotation(V(0, 0, 1), rod_angle)
    rod = FreeCAD.Placement(pin - r.multVec(V(20, 0, 0)), r)
    slider = FreeCAD.Placement(V(x - 80, 0, 0), FreeCAD.Rotation())
    return {"Crank": crank, "Rod": rod, "Slider": slider}


@unittest.skipUnless(HAS_ASSEMBLY, NO_ASSEMBLY)
class CrankSlider(AssemblyDocument):
    make = staticmethod(make_crank_slider)

    def chain_error(self, motion, times):
        """The largest distance, over the parts' box corners and `times`, between where the
        motions put a corner and where the analytic crank-slider puts it."""
        worst = 0.0
        for pm in motion.part_motions:
            if pm.name == "Frame":
                continue
            corners = [V(x, y, z) for x in (pm.shape.BoundBox.XMin, pm.shape.BoundBox.XMax)
                       for y in (pm.shape.BoundBox.YMin, pm.shape.BoundBox.YMax)
                       for z in (pm.shape.BoundBox.ZMin, pm.shape.BoundBox.ZMax)]
            at = Tracer.api.fields.placement_of(pm.motion, motion.t0, motion.t1)
            for t in times:
                exact = crank_slider_at(90.0 * t)[pm.name]
                g = at(t)
                worst = max(worst, max((g.multVec(c) - exact.multVec(c)).Length for c in corners))
        return worst

    def test_refined_chains(self):
        before = document_state(self.doc)
        m = Tracer.AssemblyMotion(self.asm, self.joint, 0.0, 90.0, tolerance=1e-3)
        self.assertEqual(document_state(self.doc), before)
        kinds = {pm.name: pm.kind for pm in m.part_motions}
        self.assertEqual(kinds, {"Frame": "Static", "Crank": "Rotation", "Rod": "Placements", "Slider": "Placements"})
        self.assertFalse(m.capped)
        self.assertLessEqual(m.departure, 1e-3)
        self.assertGreater(len(m.keyframes), 5)  # refined beyond the first keyframes
        # The solver's placements are the analytic crank-slider's.
        for pm in m.part_motions[1:]:
            g0 = pm.placements[0.0]
            for t, g in pm.placements.items():
                rel = g.multiply(g0.inverse())
                self.assertTrue(rel.isSame(crank_slider_at(90.0 * t)[pm.name], 1e-7), (pm.name, t))
        # Between keyframes the chains stay near the analytic motion (the departure is measured
        # at the midpoints, where a chain's error between two keyframes is largest).
        err = self.chain_error(m, [i / 400 for i in range(401)])
        self.assertLessEqual(err, 1.5e-3)

    def test_cap(self):
        before = document_state(self.doc)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            m = Tracer.AssemblyMotion(self.asm, self.joint, 0.0, 90.0, tolerance=1e-7, max_keyframes=9)
        self.assertEqual(document_state(self.doc), before)
        self.assertTrue(m.capped)
        self.assertEqual(len(m.keyframes), 9)
        self.assertTrue(any("max_keyframes=9" in str(w.message) for w in caught))
        self.assertIn("max_keyframes=9 reached", m.report[0])
        # The departure reported is the chains' distance from the analytic motion at the midpoints.
        mids = [0.5 * (a + b) for a, b in zip(m.keyframes, m.keyframes[1:])]
        err = self.chain_error(m, mids)
        self.assertGreater(m.departure, 1e-7)
        self.assertAlmostEqual(m.departure, err, delta=1e-6 * err + 1e-9)


def make_slider_assembly(doc):
    """A carriage (20 x 10 x 10 from the origin, its front edges filleted) on a slider joint
    along x over a grounded bed, a ball of radius 3 at (40, 0, 8) in its way; returns
    (assembly, slider joint, parts by name)."""
    asm = doc.addObject("Assembly::AssemblyObject", "Slide")
    asm.newObject("Assembly::JointGroup", "Joints")
    p = {}
    p["Bed"] = _feature(asm, "Bed", Part.makeBox(120, 30, 5), FreeCAD.Placement(V(-10, -15, -10), FreeCAD.Rotation()))
    carriage = _filleted_box(20, 10, 10, lambda e: e.BoundBox.XMin > 19.9 and e.BoundBox.ZLength > 9)
    p["Carriage"] = _feature(asm, "Carriage", carriage, FreeCAD.Placement(V(0, -5, 0), FreeCAD.Rotation()))
    p["Ball"] = _feature(asm, "Ball", Part.makeSphere(3), FreeCAD.Placement(V(40, 0, 8), FreeCAD.Rotation()))
    doc.recompute()
    _ground(asm, p["Bed"])
    _ground(asm, p["Ball"])
    bed, car = p["Bed"], p["Carriage"]
    along_x = FreeCAD.Rotation(V(0, 1, 0), 90)
    joint = _joint(asm, "Slider", (bed, _vertex(bed, V(-10, -15, -10))), (car, _vertex(car, V(0, -5, 0))),
                   offset1=FreeCAD.Placement(V(10, 15, 10), along_x), offset2=FreeCAD.Placement(V(0, 5, 0), along_x))
    assert asm.solve() == 0
    doc.recompute()
    return asm, joint, p


@unittest.skipUnless(HAS_ASSEMBLY, NO_ASSEMBLY)
class SliderAndCylindrical(unittest.TestCase):
    def test_slider_translation(self):
        # The carriage driven 60 along x over [0.5, 2.5]: an exact Translation, the ball met
        # from s = 17 (its front face reaches the ball) to s = 43 (its back face leaves it).
        doc = FreeCAD.newDocument("ClashSlide")
        try:
            asm, joint, objects = make_slider_assembly(doc)
            before = document_state(doc)
            m = Tracer.AssemblyMotion(asm, joint, 0.0, 60.0, t0=0.5, t1=2.5)
            self.assertEqual(document_state(doc), before)
            self.assertEqual(m.kinds, ["Static", "Translation", "Static"])
            pm = m.part_motions[1]
            self.assertLess((V(*pm.motion.vector) - V(30, 0, 0)).Length, 1e-9)  # 60 over a time of 2
            at = Tracer.api.fields.placement_of(pm.motion, m.t0, m.t1)
            car = objects["Carriage"].Shape
            for t in (0.5, 1.0, 2.5):  # the shape as given, moved, is the carriage slid by 30 (t - t0)
                moved = pm.shape.copy()
                moved.Placement = at(t).multiply(moved.Placement)
                self.assertLess((moved.BoundBox.Center - car.BoundBox.Center - V(30 * (t - 0.5), 0, 0)).Length, 1e-9)
            res = m.study().run(frames=51)
            self.assertEqual([r.names for r in res.clashes], [("Carriage", "Ball")])
            (lo, hi), = res.clashes[0].intervals
            self.assertAlmostEqual(lo, 0.5 + 2 * 17 / 60, delta=1e-7)
            self.assertAlmostEqual(hi, 0.5 + 2 * 43 / 60, delta=1e-7)
        finally:
            FreeCAD.closeDocument(doc.Name)

    def test_cylindrical(self):
        doc = FreeCAD.newDocument("ClashCylindrical")
        try:
            asm, joint, objects = make_arm_assembly(doc, "Cylindrical")
            before = document_state(doc)
            turn = Tracer.AssemblyMotion(asm, joint, 0.0, 90.0)  # the angle; the slide kept
            lift = Tracer.AssemblyMotion(asm, joint, 0.0, 1.5, quantity="length")  # the slide; the angle kept
            self.assertEqual(document_state(doc), before)
            kinds = dict(zip([n for _, _, n in turn.parts], turn.kinds))
            self.assertEqual((kinds["Arm"], kinds["Clamp"], kinds["Post"]), ("Rotation", "Rotation", "Static"))
            self.assertAlmostEqual(turn.part_motions[1].motion.angle, 90.0, delta=1e-9)
            kinds = dict(zip([n for _, _, n in lift.parts], lift.kinds))
            self.assertEqual((kinds["Arm"], kinds["Clamp"], kinds["Post"]), ("Translation", "Translation", "Static"))
            self.assertLess((V(*lift.part_motions[1].motion.vector) - V(0, 0, 1.5)).Length, 1e-9)
        finally:
            FreeCAD.closeDocument(doc.Name)


@unittest.skipUnless(HAS_ASSEMBLY, NO_ASSEMBLY)
class AssemblyFeature(AssemblyDocument):
    def test_feature(self):
        doc = self.doc
        doc.UndoMode = 1
        before = document_state(doc)
        count = len(doc.Objects)
        study = Tracer.makeClashStudy(doc, assembly=self.asm, joint=self.joint, start=0.0, end=90.0, frames=101,
                                      tolerance=1e-7, sketch_every=0)
        self.assertEqual(doc.UndoCount, 1)
        self.assertEqual(len(doc.Objects), count + 2)  # the study and its spreadsheet
        state = document_state(doc)
        for name, props in before.items():  # the assembly as it was
            self.assertEqual(state[name], props, name)
        motion = Tracer.AssemblyMotion(self.asm, self.joint, 0.0, 90.0, tolerance=1e-7)
        res = motion.study().run(frames=101)
        table = Tracer.clashes_of(study)
        self.assertEqual([(g["names"], g["begin"], g["end"]) for g in table],
                         [((na, nb), b, e) for na, nb, i, j, b, e, kind in res.table])
        self.assertEqual(len(table), 3)
        self.assertEqual(list(study.AssemblyParts), [pm.object for pm in motion.part_motions])
        self.assertEqual([json.loads(m)["kind"] for m in study.Motions], motion.kinds)
        self.assertEqual(list(study.Keyframes), motion.keyframes)
        self.assertEqual(study.Departure, motion.departure)
        self.assertFalse(study.Capped)
        self.assertEqual(list(study.MotionReport), motion.report)
        # What the animation export moves the parts by: the arm at t = 0.5 turned by 45 degrees.
        moves = dict((p.Name, at) for p, at in study.Proxy.rigid_parts(study))
        r = FreeCAD.Rotation(V(0, 0, 1), 45)
        self.assertTrue(moves["Arm"](0.5).isSame(FreeCAD.Placement(PIVOT - r.multVec(PIVOT), r), 1e-9))
        self.assertTrue(moves["Post"](0.5).isSame(FreeCAD.Placement(), 1e-12))
        # A document recompute leaves it be; moving the wall out of the clamp's way recomputes it.
        doc.recompute()
        self.assertFalse("Touched" in study.State)
        wall = self.objects["Wall"]
        ground = next(j for j in self.asm.Group[0].Group if getattr(j, "ObjectToGround", None) == wall)
        ground.Placement = wall.Placement = FreeCAD.Placement(V(0, 0, 40), FreeCAD.Rotation(V(0, 0, 1), 75))
        doc.recompute()
        names = {g["names"] for g in Tracer.clashes_of(study)}
        self.assertEqual(names, {("Arm", "Post"), ("Clamp", "Post")})
        self.assertFalse([o.Name for o in doc.Objects if "Touched" in o.State or "Invalid" in o.State])
        # The driving joint's end changed: the study follows.
        study.JointEnd = 40.0
        doc.recompute()
        names = {g["names"] for g in Tracer.clashes_of(study)}
        self.assertEqual(names, {("Arm", "Post"), ("Clamp", "Post")})
        self.assertAlmostEqual(Tracer.clashes_of(study)[0]["begin"] * 40, 45 - math.degrees(math.asin(0.18)), delta=1e-6)

    def test_saved_and_reopened(self):
        doc = FreeCAD.newDocument("ClashAssemblySaved")
        asm, joint, objects = make_arm_assembly(doc)
        study = Tracer.makeClashStudy(doc, assembly=asm, joint=joint, start=0.0, end=90.0, frames=11,
                                      sketch_every=0)
        table, name, asm_name = Tracer.clashes_of(study), study.Name, asm.Name
        path = os.path.join(os.environ.get("TRACER_TEST_OUT", tempfile.gettempdir()), "ClashAssemblySaved.FCStd")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        doc.saveAs(path)
        FreeCAD.closeDocument(doc.Name)
        doc = FreeCAD.openDocument(path)
        try:
            study = doc.getObject(name)
            self.assertEqual(Tracer.clashes_of(study), table)
            self.assertEqual(study.Assembly.Name, asm_name)
            before = document_state(doc)
            # The curves at a time inside the arm/post contact (45 degrees): solved again on demand.
            study.Time = 0.5
            self.assertGreater(len(study.Shape.Edges), 0)
            state = document_state(doc)
            for name, props in before.items():
                if name != study.Name:
                    self.assertEqual(state[name], props, name)
        finally:
            FreeCAD.closeDocument(doc.Name)

    def test_bad_input(self):
        doc = self.doc
        count = len(doc.Objects)
        fixed = next(j for j in self.asm.Group[0].Group if getattr(j, "JointType", "") == "Fixed")
        with self.assertRaises(Tracer.InvalidInputError) as ctx:
            Tracer.makeClashStudy(doc, assembly=self.asm, joint=fixed, start=0, end=90)
        self.assertIn("is a Fixed joint", str(ctx.exception))
        with self.assertRaises(Tracer.InvalidInputError) as ctx:
            Tracer.makeClashStudy(doc, assembly=self.asm, joint=self.joint)
        self.assertIn("needs joint, start and end", str(ctx.exception))
        self.assertEqual(len(doc.Objects), count)


@unittest.skipUnless(HAS_ASSEMBLY, NO_ASSEMBLY)
class AssemblyBadInput(AssemblyDocument):

    def test_messages(self):
        fixed = next(j for j in self.asm.Group[0].Group if getattr(j, "JointType", "") == "Fixed")
        other = FreeCAD.newDocument("ClashAssemblyOther")
        try:
            asm2, joint2, _ = make_arm_assembly(other)
            cases = [
                (lambda: Tracer.AssemblyMotion(self.objects["Arm"], self.joint, 0, 90), "is not an Assembly"),
                (lambda: Tracer.AssemblyMotion(self.asm, joint2, 0, 90), "is not a joint of"),
                (lambda: Tracer.AssemblyMotion(self.asm, "Nope", 0, 90), "no joint named 'Nope'"),
                (lambda: Tracer.AssemblyMotion(self.asm, fixed, 0, 90), "is a Fixed joint"),
                (lambda: Tracer.AssemblyMotion(self.asm, self.joint, 0, 90, quantity="length"), "angle, not 'length'"),
                (lambda: Tracer.AssemblyMotion(self.asm, self.joint, 10, 10), "does not move"),
                (lambda: Tracer.AssemblyMotion(self.asm, self.joint, 0, 90, t0=1, t1=0), "t1 must be"),
                (lambda: Tracer.AssemblyMotion(self.asm, self.joint, 0, 90, tolerance=0), "tolerance"),
                (lambda: Tracer.AssemblyMotion(self.asm, self.joint, 0, 90, max_keyframes=1), "max_keyframes"),
            ]
            before = document_state(self.doc)
            for make, text in cases:
                with self.assertRaises(Tracer.InvalidInputError) as ctx:
                    make()
                self.assertIn(text, str(ctx.exception))
            self.assertEqual(document_state(self.doc), before)
        finally:
            FreeCAD.closeDocument(other.Name)

    def test_solver_failure_names_the_value(self):
        # The arm unlinked from the ground (its base no longer grounded): the solver cannot
        # bring the joint to its value, and the error says at which.
        ground = next(j for j in self.asm.Group[0].Group if getattr(j, "ObjectToGround", None) == self.objects["Base"])
        name = ground.Name
        saved = ground.ObjectToGround
        ground.ObjectToGround = self.objects["Far"]
        try:
            before = document_state(self.doc)
            with self.assertRaises(Tracer.InvalidInputError) as ctx:
                Tracer.AssemblyMotion(self.asm, self.joint, 0, 90)
            self.assertRegex(str(ctx.exception), r"at (0|22\.5)°")
            self.assertEqual(document_state(self.doc), before)
        finally:
            self.doc.getObject(name).ObjectToGround = saved


@unittest.skipIf(HAS_ASSEMBLY, "FreeCAD has the Assembly workbench: the assembly tests run instead")
class NoAssemblyWorkbench(unittest.TestCase):
    def test_clear_error(self):
        doc = FreeCAD.newDocument("ClashNoAssembly")
        try:
            box = doc.addObject("Part::Box", "Box")
            doc.recompute()
            with self.assertRaises(Tracer.InvalidInputError) as ctx:
                Tracer.AssemblyMotion(box, "Joint", 0, 90)
            self.assertIn("needs the Assembly workbench of FreeCAD 1.0", str(ctx.exception))
            self.assertFalse(compat.has_assembly())
        finally:
            FreeCAD.closeDocument(doc.Name)


if __name__ == "__main__":
    unittest.main()
