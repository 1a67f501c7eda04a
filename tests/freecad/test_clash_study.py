"""The clash study (Tracer.ClashStudy), checked against answers made without the tracker:

- three spheres of radius 0.5 passing through a static box [0, 2]^3 along lines through its
  inside, two of them passing each other: a sphere's surface meets the box's while its centre is
  within 0.5 of the face it crosses (entering, and leaving); two spheres meet while their
  centres are less than 1 apart (a quadratic in t). Every interval within 1e-9 of those times;
  the pairs that never meet are culled (never tracked);
- the example mechanism (Tracer/examples/mechanism.py) against the sampled check at 1001 frames
  (every pair whose boxes meet, by shape.section at each frame): every sampled contact lies in
  the table's intervals; the knob's graze of the guard is at its analytic times, between two of
  101 frames, and the 101-frame sampled check misses it;
- the Clash study feature: one undo step, its spreadsheet row for row the API's table, its
  Shape at a time, and a recompute when a part moves;
- bad input raises InvalidInputError naming the problem.
"""

import math
import os
import sys
import unittest

import FreeCAD
import Part

import Tracer

sys.path.insert(0, os.path.join(os.path.dirname(Tracer.__file__), "examples"))
import mechanism  # noqa: E402  (Tracer/examples/mechanism.py)

V = FreeCAD.Vector
R = 0.5

# centre c(t) = c0 + t v
SPHERES = {
    "s1": (V(-1, 1, 1), V(6, 0, 0)),    # along x through the box
    "s2": (V(1, -2, 0.7), V(0, 6, 0)),  # along y, meets s1 inside the box
    "s3": (V(1, 1, -8), V(0, 0, 11)),   # along z, later
}


def sphere_box_times(c0, v):
    """The four times the centre crosses a face's plane at distance 0.5 (axis-aligned motion
    through the box's inside, 0.5 or more from the other faces): contact from the first to the
    second and from the third to the fourth."""
    k = max(range(3), key=lambda i: abs(v[i]))
    return sorted((x - c0[k]) / v[k] for x in (-R, R, 2 - R, 2 + R))


def sphere_sphere_times(a, b):
    d0, dv = a[0] - b[0], a[1] - b[1]
    qa, qb, qc = dv.dot(dv), 2 * d0.dot(dv), d0.dot(d0) - (2 * R) ** 2
    disc = qb * qb - 4 * qa * qc
    if disc <= 0:
        return None
    s = math.sqrt(disc)
    return ((-qb - s) / (2 * qa), (-qb + s) / (2 * qa))


class SpheresAndBox(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        parts = [(Part.makeBox(2, 2, 2), Tracer.Static(), "box")]
        for name, (c0, v) in SPHERES.items():
            parts.append((Part.makeSphere(R, c0), Tracer.Translation(v), name))
        cls.study = Tracer.ClashStudy(parts, t0=0, t1=1, tolerance=1e-7)
        cls.res = cls.study.run(frames=101)

    def test_intervals_are_the_analytic_times(self):
        names = ["box"] + list(SPHERES)
        expected = {}
        for k, (c0, v) in enumerate(SPHERES.values(), start=1):
            t = sphere_box_times(c0, v)
            expected[(0, k)] = [(t[0], t[1]), (t[2], t[3])]
        for i in range(1, 4):
            for j in range(i + 1, 4):
                t = sphere_sphere_times(SPHERES[names[i]], SPHERES[names[j]])
                if t is not None and 0 < t[0] and t[1] < 1:
                    expected[(i, j)] = [t]
        self.assertIn((1, 2), expected)  # s1 and s2 pass each other
        got = {row.parts: row for row in self.res.clashes}
        self.assertEqual(sorted(got), sorted(expected))
        for key, intervals in expected.items():
            row = got[key]
            self.assertEqual(row.names, (names[key[0]], names[key[1]]))
            self.assertEqual(len(row.intervals), len(intervals), row)
            for (b, e), (xb, xe) in zip(row.intervals, intervals):
                self.assertAlmostEqual(b, xb, delta=1e-9)
                self.assertAlmostEqual(e, xe, delta=1e-9)
            self.assertAlmostEqual(row.first_contact, intervals[0][0], delta=1e-9)
            self.assertFalse(row.permanent)
            kinds = [e.kind for e in row.events if e.kind.startswith("contact_")]
            self.assertEqual(kinds, ["contact_begin", "contact_end"] * len(intervals))
        # Sorted by first contact.
        firsts = [r.first_contact for r in self.res.clashes]
        self.assertEqual(firsts, sorted(firsts))

    def test_first_contact_point(self):
        row = next(r for r in self.res.clashes if r.parts == (1, 2))
        c0a, va = SPHERES["s1"]
        c0b, vb = SPHERES["s2"]
        t = row.first_contact
        ca, cb = c0a + va * t, c0b + vb * t
        mid = (ca + cb) * 0.5
        self.assertLess((row.first_contact_point - mid).Length, 1e-6)

    def test_never_meeting_pairs_are_culled(self):
        s = self.res.stats
        self.assertEqual(s["pairs"], 6)
        # s1/s3 and s2/s3 never meet: culled by their boxes, never tracked.
        self.assertEqual(s["tracked"], 4)
        self.assertEqual(s["culled"], 2)
        near = {(p["a"], p["b"]) for p in self.res.near}
        self.assertNotIn((1, 3), near)
        self.assertNotIn((2, 3), near)
        self.assertEqual(s["fallbacks"], 0)
        self.assertEqual(s["unverified_frames"], 0)
        for key in ("box_seconds", "cull_seconds", "permanent_seconds", "track_seconds"):
            self.assertGreaterEqual(s[key], 0)

    def test_frames_hold_the_touching_pairs(self):
        for f in self.res.frames:
            touching = {p.parts for p in f.pairs}
            for row in self.res.clashes:
                inside = any(b + 1e-6 < f.time < e - 1e-6 for b, e in row.intervals)
                outside = all(f.time < b - 1e-6 or f.time > e + 1e-6 for b, e in row.intervals)
                if inside:
                    self.assertIn(row.parts, touching, f.time)
                elif outside:
                    self.assertNotIn(row.parts, touching, f.time)
            for w in f.wires:
                self.assertTrue(w.closed)
        t = self.res.frames[40].time  # s1 inside the box's middle, s2 crossing into it
        self.assertAlmostEqual(t, 0.4)
        self.assertTrue(self.res.frames[40].wires)

    def test_table_one_row_per_interval(self):
        self.assertEqual(len(self.res.table), sum(len(r.intervals) for r in self.res.clashes))


class Permanent(unittest.TestCase):
    def test_pin_turning_in_its_hole(self):
        plate = Part.makeBox(2, 2, 0.5, V(-1, -1, 0)).cut(Part.makeCylinder(0.3, 3, V(0, 0, -1)))
        pin = Part.makeCylinder(0.3, 1.5, V(0, 0, -0.5))
        res = Tracer.ClashStudy([(plate, Tracer.Static(), "plate"),
                                 (pin, Tracer.Rotation(V(0, 0, 0), V(0, 0, 1), 90), "pin")]).run(frames=5)
        self.assertEqual(len(res.clashes), 1)
        row = res.clashes[0]
        self.assertTrue(row.permanent)
        self.assertEqual(row.intervals, [(0.0, 1.0)])
        self.assertIn("coincident cylinders", row.reason)
        self.assertEqual(res.stats["tracked"], 0)


class Mechanism(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.parts = mechanism.build()
        cls.res = Tracer.ClashStudy(cls.parts).run(frames=101)
        cls.names = [name for _, _, name in cls.parts]

    def row(self, a, b):
        key = (self.names.index(a), self.names.index(b))
        return next((r for r in self.res.clashes if r.parts == key), None)

    def test_sampled_contacts_lie_in_the_table(self):
        times = [i / 1000 for i in range(1001)]
        hits = mechanism.sampled_check(self.parts, times)
        rows = {r.parts: r for r in self.res.clashes}
        self.assertIn((self.names.index("Guard"), self.names.index("Knob")), hits)
        for pair, ts in hits.items():
            self.assertIn(pair, rows, f"{self.names[pair[0]]} / {self.names[pair[1]]} touch at {ts[:3]}")
            for t in ts:
                self.assertTrue(any(b - 1e-9 <= t <= e + 1e-9 for b, e in rows[pair].intervals),
                                f"{rows[pair]}: sampled contact at t={t}")
        # And every transient row of the table is seen by the dense sampled check.
        for r in self.res.clashes:
            if not r.permanent:
                self.assertIn(r.parts, hits, r)

    def test_graze_between_frames(self):
        row = self.row("Guard", "Knob")
        self.assertIsNotNone(row)
        self.assertEqual(len(row.intervals), 1)
        (b, e), (xb, xe) = row.intervals[0], mechanism.GRAZE
        self.assertAlmostEqual(b, xb, delta=1e-9)  # an exact rotation of a ball against a plane
        self.assertAlmostEqual(e, xe, delta=1e-9)
        frames = [f.time for f in self.res.frames]
        self.assertFalse(any(b <= t <= e for t in frames))  # between frames 34 and 35 of 101
        hits = mechanism.sampled_check(self.parts, frames)
        self.assertNotIn(row.parts, hits)  # what the 101-frame sampled check misses
        for r in self.res.clashes:
            if r.parts in hits:
                self.assertTrue(all(any(b - 1e-9 <= t <= e + 1e-9 for b, e in r.intervals) for t in hits[r.parts]))

    def test_permanent_and_culled(self):
        s = self.res.stats
        self.assertEqual(s["pairs"], 14 * 13 // 2)
        for a, b in (("Bearing", "Shaft"), ("RailLeft", "Slider"), ("Arm", "Knob"), ("Slider", "SliderPin")):
            self.assertTrue(self.row(a, b).permanent, (a, b))
        # The pins in the rod's holes have a clearance: near, never touching, proven apart.
        self.assertIsNone(self.row("CrankPin", "Rod"))
        self.assertGreaterEqual(s["proven"], 2)
        self.assertEqual(s["tracked"] + s["permanent"] + s["culled"], s["pairs"])
        self.assertEqual(s["fallbacks"], 0)
        self.assertEqual(s["unverified_frames"], 0)


class ClashDocument(unittest.TestCase):
    def test_feature(self):
        doc, parts = mechanism.make_document(FreeCAD.newDocument("ClashDoc"))
        doc.UndoMode = 1
        before = len(doc.Objects)
        study = Tracer.makeClashStudy(doc, parts, frames=101)
        self.assertEqual(doc.UndoCount, 1)
        res = Tracer.ClashStudy([(o, m) for o, m in parts]).run(frames=101)
        table = Tracer.clashes_of(study)
        self.assertEqual(len(table), len(res.table))
        for got, (na, nb, i, j, b, e, kind) in zip(table, res.table):
            self.assertEqual(got["parts"], (i, j))
            self.assertEqual(got["names"], (na, nb))
            self.assertEqual((got["begin"], got["end"], got["kind"]), (b, e, kind))
        sheet = study.ClashSheet
        self.assertEqual(sheet.get("A1"), "Part A")
        for row, (na, nb, i, j, b, e, kind) in enumerate(res.table, start=2):
            self.assertEqual((sheet.get(f"A{row}"), sheet.get(f"B{row}"), sheet.get(f"E{row}")), (na, nb, kind))
            self.assertEqual(float(sheet.get(f"C{row}")), b)
            self.assertEqual(float(sheet.get(f"D{row}")), e)
        self.assertEqual(len(study.Curves), 101)
        self.assertEqual(len(doc.Objects), before + 1 + 1 + 101)
        study.Time = sum(mechanism.GRAZE) / 2  # between frames: the knob's curve, evolved there
        self.assertEqual(len(study.Shape.Edges), 1)
        study.Time = 0.5
        self.assertTrue(study.Shape.isNull())
        # Moving a part recomputes the study: the guard sunk into the base, the knob misses it.
        guard = doc.getObject("Guard")
        guard.Placement = FreeCAD.Placement(V(0, 0, -3), FreeCAD.Rotation())
        doc.recompute()
        names = {(g["names"]) for g in Tracer.clashes_of(study)}
        self.assertNotIn(("Guard", "Knob"), names)
        self.assertIn(("Base", "Guard"), names)
        self.assertIn(("Bumper", "Slider"), names)
        FreeCAD.closeDocument(doc.Name)

    def test_bad_input(self):
        doc = FreeCAD.newDocument("ClashBad")
        box = doc.addObject("Part::Feature", "Box")
        box.Shape = Part.makeBox(1, 1, 1)
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.makeClashStudy(doc, [(box, Tracer.Static())])
        with self.assertRaises(Tracer.InvalidInputError):
            Tracer.makeClashStudy(doc, [(box, Tracer.Static()), (box, Tracer.Static())])
        self.assertEqual(len(doc.Objects), 1)
        FreeCAD.closeDocument(doc.Name)


class BadInput(unittest.TestCase):
    def test_messages(self):
        box = Part.makeBox(1, 1, 1)
        cases = [
            (lambda: Tracer.ClashStudy([(box, Tracer.Static())]), "at least two parts"),
            (lambda: Tracer.ClashStudy("box"), "list of (shape, motion)"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box,)]), "parts[1]"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, 3)]), "Tracer field"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, None)]), "no motion"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (Part.Shape(), Tracer.Static())]), "null"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, Tracer.Static())], t0=1, t1=0), "t1 must be"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, Tracer.Static())], tolerance=0), "tolerance"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, Tracer.Static())]).run(), "frames=N"),
            (lambda: Tracer.ClashStudy([(box, Tracer.Static()), (box, Tracer.Static())]).run(times=[0.5, 2]),
             "not in [t0, t1]"),
        ]
        for make, text in cases:
            with self.assertRaises(Tracer.InvalidInputError) as ctx:
                make()
            self.assertIn(text, str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
