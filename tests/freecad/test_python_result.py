"""The Python result of a run: made on demand from the C++ result. The samples' NumPy arrays
equal the FreeCAD.Vector and tuple lists (and the binding's former tuple conversion); a frame
whose loops are not asked for is not converted; making the result is a small share of
Tracker.run on the demo's 301-frame run."""

import collections
import gc
import json
import math
import os
import time
import unittest
import weakref

import FreeCAD
import numpy
import Part

import Tracer

V = FreeCAD.Vector


def demo_tracker(t0=0.10, t1=0.40):
    torus = Part.makeTorus(2, 0.7, V(0, 0, 2), V(0, -0.5, math.sqrt(3) / 2)).Faces[0]
    plane = Part.makePlane(8, 8, V(-4, -4, 0)).Faces[0]
    return Tracer.Tracker(torus, plane, fieldA=Tracer.Translation(V(0, 0, -4)), fieldB=Tracer.Static(),
                          t0=t0, t1=t1, tolerance=1e-7)


class CountingCore:
    """Stands in for a result's C++ object and counts the calls made through it."""

    def __init__(self, core):
        self._inner = core
        self.calls = collections.Counter()

    def __getattr__(self, name):
        attr = getattr(self._inner, name)
        if not callable(attr):
            return attr

        def counted(*args, **kwargs):
            self.calls[name] += 1
            return attr(*args, **kwargs)

        return counted


class ArraysAndLists(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.res = demo_tracker().run(frames=301)

    def assertArrayIsList(self, array, rows, width):
        self.assertIsInstance(array, numpy.ndarray)
        self.assertEqual(array.dtype, numpy.float64)
        self.assertEqual(array.shape, (len(rows), width))
        self.assertFalse(array.flags.writeable)
        self.assertEqual([tuple(r) for r in array.tolist()], [tuple(r) for r in rows])

    def test_arrays_equal_the_lists(self):
        core = self.res._core
        for i, f in enumerate(self.res.frames):
            self.assertEqual(len(f.loops), f.loop_count)
            # The binding's former conversion (tuples) gives the same numbers.
            before = core.frames[i].loops
            uvs = core.face_parameters(i)
            for loop, old, (ua, ub) in zip(f.loops, before, uvs):
                self.assertEqual(len(loop), len(loop.points))
                self.assertTrue(all(isinstance(p, FreeCAD.Vector) for p in loop.points))
                self.assertTrue(all(type(uv) is tuple and len(uv) == 2 for uv in loop.uv_a + loop.uv_b))
                self.assertArrayIsList(loop.array, [(p.x, p.y, p.z) for p in loop.points], 3)
                self.assertArrayIsList(loop.uv_a_array, loop.uv_a, 2)
                self.assertArrayIsList(loop.uv_b_array, loop.uv_b, 2)
                self.assertEqual([(p.x, p.y, p.z) for p in loop.points], list(old.points))
                self.assertEqual(loop.uv_a, list(ua))
                self.assertEqual(loop.uv_b, list(ub))
                self.assertEqual(loop.closed, old.closed)
        self.assertEqual(self.res.loop_counts(), [len(f.loops) for f in self.res.frames])

    def test_to_json_has_the_arrays(self):
        out = os.path.join(os.environ.get("TRACER_TEST_OUT", "/tmp"), "python_result.json")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        self.res.to_json(out)
        with open(out) as f:
            data = json.load(f)
        self.assertEqual(len(data["frames"]), len(self.res.frames))
        for f, d in zip(self.res.frames[::30], data["frames"][::30]):
            self.assertEqual(d["time"], f.time)
            self.assertEqual(d["sample_time"], f.sample_time)
            for loop, dl in zip(f.loops, d["loops"]):
                self.assertEqual(dl["points"], [[p.x, p.y, p.z] for p in loop.points])
                self.assertEqual(dl["uv_a"], [list(uv) for uv in loop.uv_a])
                self.assertEqual(dl["uv_b"], loop.uv_b_array.tolist())
                self.assertEqual(dl["closed"], loop.closed)
        self.assertEqual(data["stats"], self.res.stats)

    def test_stats_and_frame_fields(self):
        s = self.res.stats
        for key in ("steps", "rejected_steps", "samples_evolved", "refine_iterations", "inserted", "deleted",
                    "seed_intss_lines", "seed_points", "seed_marched"):
            self.assertIsInstance(s[key], int, key)
        # Every frame but the first is stepped to or made inside a step (dense output).
        self.assertIsInstance(s["dense_frames"], int)
        self.assertGreaterEqual(s["steps"] + s["dense_frames"], 300)
        self.assertGreater(s["dense_frames"], 0)
        self.assertGreaterEqual(s["samples_evolved"], s["steps"])
        self.assertGreaterEqual(s["seed_marched"], 1)
        fields = self.res.frame_fields
        self.assertEqual(fields["time"], self.res.times)
        self.assertEqual(fields["loop_count"], [1] * 301)
        self.assertEqual(self.res.frames[7].loop_count, 1)
        with self.assertRaises(AttributeError):
            self.res.frames[7].no_such_field
        self.assertGreater(self.res.core_cpu_seconds, 0)
        self.assertGreater(self.res.core_seconds, 0)


class Laziness(unittest.TestCase):
    def test_frames_are_made_when_asked_for(self):
        tracker = demo_tracker()
        counting = CountingCore(tracker._core.run(tracker.times(301), None))
        res = Tracer.TrackResult(counting, tracker.tolerance)  # what tracker.run(frames=301) makes
        self.assertIsInstance(res.frames, list)
        self.assertEqual(len(res.frames), 301)
        self.assertEqual(res.loop_counts(), [1] * 301)
        repr(res), repr(res.frames[3]), res.events

        def samples():  # the calls that convert samples
            return {k: n for k, n in counting.calls.items() if k in ("frame_loops", "loop_face_parameters")}

        self.assertEqual(samples(), {})  # no sample converted yet
        f = res.frames[100]
        loop = f.loops[0]
        self.assertEqual(samples(), {"frame_loops": 1})
        self.assertIs(f.loops, f.loops)
        self.assertIs(loop.array, loop.array)
        self.assertIs(loop.points, loop.points)
        self.assertEqual(samples(), {"frame_loops": 1})  # points come from the array
        self.assertIs(loop.uv_a, loop.uv_a)
        self.assertIs(loop.uv_a_array, loop.uv_a_array)
        self.assertEqual(samples(), {"frame_loops": 1, "loop_face_parameters": 1})
        loop.uv_b
        self.assertEqual(counting.calls["loop_face_parameters"], 2)
        # The other frames were never converted.
        self.assertEqual([k for k, g in enumerate(res.frames) if g._loops is not None], [100])
        self.assertEqual(res.events, [])

    def test_no_reference_cycle_keeps_a_dropped_result(self):
        # The frames and loops hold the C++ result, not the Python one: dropping the result
        # frees the samples at once, without waiting for the garbage collector.
        tracker = demo_tracker()
        gc.disable()
        try:
            res = tracker.run(frames=11)
            loops = [l for f in res.frames for l in f.loops]
            loops[0].points, loops[0].uv_a, res.events, repr(res)
            core = weakref.ref(res._core)
            del res
            self.assertIsNotNone(core())  # the loops still hold it
            del loops
            self.assertIsNone(core())
        finally:
            gc.enable()

    def test_making_the_result_is_a_small_share_of_the_run(self):
        # The demo's 301-frame run: tracker.run's CPU time beside the C++ run's (minimum of 3).
        tracker = demo_tracker()
        best = None
        for _ in range(3):
            start = time.process_time()
            res = tracker.run(frames=301)
            total = time.process_time() - start
            if best is None or total < best[0]:
                best = (total, res.core_cpu_seconds)
        total, core = best
        share = (total - core) / total
        print(f"\n  301 frames: tracker.run {total * 1e3:.1f} ms CPU, C++ run {core * 1e3:.1f} ms, "
              f"Python result {(total - core) * 1e3:.2f} ms = {share:.1%} of the run")
        self.assertLess(share, 0.25)  # the target is 10%; generous so that load cannot flake it
        # Touching one frame costs a small part of a frame's share of the run.
        start = time.perf_counter()
        res.frames[150].loops[0].array
        one = time.perf_counter() - start
        self.assertLess(one, 0.05)


class ThreeFaces(unittest.TestCase):
    def test_pair_loop_arrays_equal_the_lists(self):
        # Three planes, the third moving (test_three_surfaces.ThreePlanes): A-B is the static
        # pair traced once, A-C and B-C are tracked; every pair's segment has the triple point
        # put in among its samples.
        a = Part.makePlane(8, 8, V(-4, -4, 0)).Faces[0]
        b = Part.Plane(V(0.3, 0, 0), V(1, -0.1, 0)).toShape(-4, 4, -4, 4)
        c = Part.Plane(V(0, -1, 0), V(0, 1, -1)).toShape(-4, 4, -4, 4)
        res = Tracer.Tracker(a, b, faceC=c, fieldC=Tracer.Translation(V(0, 1, 0.2)), t0=0.0, t1=1.0).run(frames=5)
        self.assertTrue(all(f._loops is None for f in res.frames))  # nothing made yet
        for f in res.frames[:4]:
            self.assertEqual(len(f.triple_points), 1)
            tp = f.triple_points[0]
            self.assertEqual(f.triple_array.tolist(), [[tp.point.x, tp.point.y, tp.point.z]])
            self.assertEqual(f.triple_uv_c_array.tolist(), [list(tp.uv_c)])
            for loop in f.loops:
                self.assertEqual(len(loop.vertices), 1)
                self.assertEqual(loop.array.shape, (len(loop.points), 3))
                self.assertEqual(loop.array.tolist(), [[p.x, p.y, p.z] for p in loop.points])
                self.assertEqual(loop.uv_a_array.tolist(), [list(uv) for uv in loop.uv_a])
                self.assertEqual(loop.uv_b_array.tolist(), [list(uv) for uv in loop.uv_b])
                k, _ = loop.vertices[0]
                self.assertEqual(loop.array[k].tolist(), [tp.point.x, tp.point.y, tp.point.z])
                if "C" in loop.pair:
                    self.assertIs(loop.uv_c_array, loop.uv_b_array)
                    self.assertEqual(loop.uv_array("C")[k].tolist(), list(tp.uv_c))
                else:
                    self.assertIsNone(loop.uv_c_array)
                self.assertIs(loop.uv_array(loop.pair[0]), loop.uv_a_array)
        self.assertIsNone(res.frames[4]._loops)  # never asked for


if __name__ == "__main__":
    unittest.main()
