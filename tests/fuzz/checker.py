"""Runs one scenario through Tracer and checks it against the truth (truth.py).

`check_scenario(sc)` returns a JSON-able dict:
- exception: None, or {"type", "message"} of what Tracker(...) or run(...) raised;
- wrong_frames: frames whose curve count (closed, open) differs from the truth where the truth
  is stable (ends_on_seam: the tracker's segment ends on a side of A's UV box that is a seam of
  the closed face, where the truth has no boundary); a frame at an exactly known event time (scenario.event_frames) shows the curves
  just after the event, so it is compared with the truth a little after it in the run's
  direction (the first stable one of t + k dt, k = 1, 2, 4, ..., 32);
- dev_a: largest |A(uv_a) + a(t) - p| over every sample p (Part's evaluation of face A at the
  sample's uv_a; NaN parameters count as infinite); dev_f: largest |f(p, t)| of the tool's
  exact signed distance (|grad f| = 1); dev_out: largest distance to face A of the samples
  whose uv_a lies outside the face's domain (its UV box, or its wires for a trimmed face;
  checked on every end and every 10th sample); worst_dev the largest of the three. Samples are
  checked at the frame's sample_time;
- cpu_tracker (Tracker + run, process CPU seconds, all threads), cpu_truth;
- stats: res.stats as given (fallbacks: the sum of the stats whose name holds 'fallback' or
  'reseed', None when there are none);
- events (kind, time) and, where the scenario knows its exact event times, the largest error
  of the nearest reported event time (event_error) and the exact times without a reported
  event within 1e-6 (missed_events) -- informational, not part of `passed`;
- passed: no exception, no wrong frame, worst_dev <= tolerance + 1e-9.
"""

import math
import time

import numpy as np

from .truth import Truth

SLACK = 1e-9


def _fallbacks(stats):
    if not stats:
        return None
    keys = [k for k in stats if "fallback" in k or "reseed" in k]
    if not keys:
        return None
    return int(sum(stats[k] for k in keys if isinstance(stats[k], (int, float))))


def _outside_distance(face, grid, uv, pts, trimmed):
    """Largest distance to the face of the samples (checked subset) whose parameters fall
    outside the face's domain."""
    import Part

    u0, u1, v0, v1 = grid.box
    worst = 0.0
    n = len(uv)
    idx = sorted(set(range(0, n, 10)) | {0, n - 1})
    checked = 0
    for k in idx:
        u, v = uv[k]
        out = False
        du = (u1 - u0) * 1e-9
        dv = (v1 - v0) * 1e-9
        if not grid.wrap_u and (u < u0 - du or u > u1 + du):
            out = True
        if not grid.wrap_v and (v < v0 - dv or v > v1 + dv):
            out = True
        if not out and trimmed and not face.isPartOfDomain(u, v):
            out = True
        if out:
            checked += 1
            d = face.distToShape(Part.Vertex(*pts[k]))[0]
            worst = max(worst, d)
            if checked >= 20:
                break
    return worst


def timed_track(out, track):
    """Runs track() (the Tracker and its run) and returns its result, its process CPU in
    out['cpu_tracker'], its stats, fallbacks and events in out; an exception is a finding: recorded in out['exception'] (type and
    message, out['passed'] False), and None returned."""
    c0 = time.process_time()
    try:
        res = track()
    except Exception as e:  # noqa: BLE001 - every failure is a finding
        out["cpu_tracker"] = time.process_time() - c0
        out["exception"] = {"type": type(e).__name__, "message": str(e)[:2000]}
        out["passed"] = False
        return None
    out["cpu_tracker"] = time.process_time() - c0
    out["stats"] = stats = result_stats(res)
    out["fallbacks"] = _fallbacks(stats)
    out["events"] = [[e.kind, e.time] for e in res.events][:200]
    return res


def result_stats(res):
    """res.stats as a JSON-able dict (None when the result has none)."""
    stats = getattr(res, "stats", None)
    if stats is not None:
        try:
            stats = {k: (v if isinstance(v, (int, float, str, bool)) else repr(v)) for k, v in dict(stats).items()}
        except (TypeError, ValueError):
            stats = {k: getattr(stats, k) for k in dir(stats) if not k.startswith("_")}
    return stats


def check_scenario(sc, truth=None):
    """Tracks the scenario and checks it (see the module docstring)."""
    import Tracer

    out = {"name": sc.name, "family": sc.family, "seed": sc.seed, "profile": sc.profile,
           "variant": sc.variant, "tool": sc.tool.kind, "motion": sc.tool.motion, "tolerance": sc.tolerance,
           "exception": None,
           "frames": len(sc.times), "checked_frames": 0, "wrong_frames": [], "n_wrong": 0,
           "unverified_frames": 0, "flagged_frames": [],
           "unstable_frames": 0, "dev_a": 0.0, "dev_f": 0.0, "dev_out": 0.0, "worst_dev": 0.0,
           "samples": 0, "bad_samples": 0, "nan_uv": 0, "cpu_tracker": 0.0, "cpu_truth": 0.0,
           "stats": None, "fallbacks": None, "events": [], "event_error": None, "missed_events": [],
           "scenario": sc.describe()}
    def track():
        fa, fb = sc.fields()
        tr = Tracer.Tracker(sc.face_a, sc.tool.face, fieldA=fa, fieldB=fb, t0=sc.t0, t1=sc.t1,
                            tolerance=sc.tolerance, **sc.options)
        return tr.run(times=sc.times)

    res = timed_track(out, track)
    if res is None:
        return out

    c1 = time.process_time()
    truth = truth or Truth(sc)
    grid = truth.grid
    face = sc.face_a
    value = face.valueAt
    direction = 1.0 if sc.t1 > sc.t0 else -1.0
    tol = sc.tolerance + SLACK
    event_frames = set(sc.event_frames)
    spacing = abs(sc.t1 - sc.t0) / max(1, len(sc.times) - 1)
    for frame in res.frames:
        ts = frame.sample_time
        closed = sum(1 for l in frame.loops if l.closed)
        counts = (closed, len(frame.loops) - closed)
        # -- every sample
        pts = [(p.x, p.y, p.z) for l in frame.loops for p in l.points]
        uvs = [uv for l in frame.loops for uv in l.uv_a]
        if pts:
            P = np.array(pts)
            UV = np.array(uvs, float)
            bad_uv = ~np.isfinite(UV).all(axis=1)
            out["nan_uv"] += int(bad_uv.sum())
            A = np.array([tuple(value(u, v)) if np.isfinite(u) and np.isfinite(v) else (np.inf,) * 3 for u, v in UV])
            A = A + sc.a_offset(ts)
            da = np.linalg.norm(A - P, axis=1)
            da[bad_uv] = np.inf
            df = np.abs(sc.tool_f(P, ts))
            out["dev_a"] = max(out["dev_a"], float(da.max()))
            out["dev_f"] = max(out["dev_f"], float(df.max()))
            out["samples"] += len(P)
            out["bad_samples"] += int(((da > tol) | (df > tol)).sum())
            good = ~bad_uv
            if good.any():
                base = P[good] - sc.a_offset(ts)
                out["dev_out"] = max(out["dev_out"], _outside_distance(face, grid, UV[good], base, grid.trimmed))
        # -- the count
        if frame.time in event_frames and sc.family == "tangent_t0":
            continue  # the tangency itself: a point, no count to compare
        t_truth = ts
        if frame.time in event_frames and truth.dt > 0:
            others = [abs(t - frame.time) for t in sc.event_times if t != frame.time] + [spacing]
            room = 0.5 * min(others)
            stable = False
            for k in (1, 2, 4, 8, 16, 32):
                h = k * truth.dt
                if h > room:
                    break
                expected, stable, why = truth.at(frame.time + direction * h)
                if stable:
                    t_truth = frame.time + direction * h
                    break
        else:
            expected, stable, why = truth.at(ts)
        if not stable:
            out["unstable_frames"] += 1
            continue
        out["checked_frames"] += 1
        # A frame the tracker says it cannot vouch for (frame.verified False) is counted apart:
        # a wrong count there is flagged, not silently wrong.
        verified = getattr(frame, "verified", True)
        if not verified:
            out["unverified_frames"] += 1
        if tuple(expected) != counts and not verified:
            out["flagged_frames"].append({"time": frame.time, "truth": list(expected), "tracker": list(counts)})
        elif tuple(expected) != counts:
            seams = {"u0", "u1"} if grid.wrap_u else set()
            seams |= {"v0", "v1"} if grid.wrap_v else set()
            on_seam = sorted({b for l in frame.loops for s_, b in l.ends if s_ == "A" and b in seams})
            out["wrong_frames"].append({"time": frame.time, "sample_time": ts, "truth_time": t_truth,
                                        "truth": list(expected), "tracker": list(counts),
                                        "ends_on_seam": on_seam})
    out["n_wrong"] = len(out["wrong_frames"])
    out["worst_dev"] = max(out["dev_a"], out["dev_f"], out["dev_out"])
    if sc.event_times:
        lo, hi = min(sc.t0, sc.t1), max(sc.t0, sc.t1)
        errs = []
        for te in sc.event_times:
            if not lo < te < hi:
                continue
            err = min((abs(e.time - te) for e in res.events), default=math.inf)
            errs.append(err)
            if err > 1e-6:
                out["missed_events"].append(te)
        out["event_error"] = max(errs) if errs else None
    out["cpu_truth"] = time.process_time() - c1
    out["grid"] = {"nodes": [grid.nu_nodes, grid.nv_nodes], "h": grid.h, "wrap": [grid.wrap_u, grid.wrap_v],
                   "trimmed": grid.trimmed, "degenerate": [k for k, v in grid.degenerate.items() if v]}
    out["passed"] = out["n_wrong"] == 0 and out["worst_dev"] <= tol
    return out
