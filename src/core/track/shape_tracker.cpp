// ShapeTracker: culling at construction, then the pairs tracked in parallel, then per frame
// the wires and, over the run, the contact events.
#include "tracer/track/shape_tracker.h"

#include <Standard_Failure.hxx>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/track/swept_box.h"

namespace tracer {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::vector<PairCurves> ShapeTrackResult::curves(size_t frame) const {
  std::vector<PairCurves> out;
  out.reserve(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const Frame& f = pairResults[p].frames[frame];
    out.push_back({pairs[p].faceA, pairs[p].faceB, &f.loops, f.sampleTime});
  }
  return out;
}

ShapeTracker::ShapeTracker(std::shared_ptr<const ShapeSide> a, std::shared_ptr<const ShapeSide> b, double t0,
                           double t1, ShapeTrackOptions options)
    : a_(std::move(a)), b_(std::move(b)), t0_(t0), t1_(t1), options_(std::move(options)) {
  checkInput();
  const double tol = options_.track.tolerance;
  if (options_.cullSlabs < 1) throw InvalidInput("ShapeTracker: cullSlabs must be at least 1");
  const auto clock = std::chrono::steady_clock::now();
  const int n = options_.cullSlabs;
  auto boxes = [&](const ShapeSide& side) {
    std::vector<SweptBoxes> out(side.faceCount());
    tbb::parallel_for(0, side.faceCount(), [&](int i) {
      out[i] = sweptBoxes(side.face(i), *side.surface(i), t0, t1, n, 10 * tol);
    });
    return out;
  };
  const std::vector<SweptBoxes> boxA = boxes(*a_), boxB = boxes(*b_);
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  for (int i = 0; i < a_->faceCount(); ++i)
    for (int j = 0; j < b_->faceCount(); ++j) {
      int first = 0, last = 0;
      if (!overlappingSlabs(boxA[i], boxB[j], n, first, last)) continue;
      const double s0 = first == 0 ? lo : lo + (hi - lo) * first / n;
      const double s1 = last + 1 == n ? hi : lo + (hi - lo) * (last + 1) / n;
      ShapePair p;
      p.faceA = i;
      p.faceB = j;
      p.t0 = t1 > t0 ? s0 : s1;
      p.t1 = t1 > t0 ? s1 : s0;
      pairs_.push_back(p);
    }
  cullSeconds_ = secondsSince(clock);
}

void ShapeTracker::checkInput() const {
  if (!a_ || !b_) throw InvalidInput("ShapeTracker: a shape is missing");
  if (!std::isfinite(t0_) || !std::isfinite(t1_)) throw InvalidInput("ShapeTracker: t0 and t1 must be finite");
  if (t0_ == t1_) throw InvalidInput("ShapeTracker: t1 == t0; the time range is empty");
  const double tol = options_.track.tolerance;
  if (!(tol > 0) || !std::isfinite(tol)) throw InvalidInput("ShapeTracker: the tolerance must be positive");
}

ShapeTracker::ShapeTracker(std::shared_ptr<const ShapeSide> a, std::shared_ptr<const ShapeSide> b, double t0,
                           double t1, std::vector<ShapePair> pairs, ShapeTrackOptions options)
    : a_(std::move(a)), b_(std::move(b)), t0_(t0), t1_(t1), options_(std::move(options)), pairs_(std::move(pairs)) {
  checkInput();
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  for (const ShapePair& p : pairs_)
    if (p.faceA < 0 || p.faceA >= a_->faceCount() || p.faceB < 0 || p.faceB >= b_->faceCount() ||
        !(std::min(p.t0, p.t1) >= lo && std::max(p.t0, p.t1) <= hi))
      throw InvalidInput("ShapeTracker: a given face pair's faces or times are out of range");
}

std::vector<double> ShapeTracker::evenTimes(int frames) const {
  if (frames < 1) throw InvalidInput("ShapeTracker: frames must be at least 1");
  std::vector<double> times(frames);
  for (int i = 0; i < frames; ++i) times[i] = frames == 1 ? t0_ : t0_ + (t1_ - t0_) * i / (frames - 1);
  if (frames > 1) times.back() = t1_;
  return times;
}

ShapeTrackResult ShapeTracker::run(const std::vector<double>& requested, const ProgressCallback& progress) const {
  if (requested.empty()) throw InvalidInput("ShapeTracker.run: no times given");
  const double dir = t1_ > t0_ ? 1 : -1;
  const double lo = std::min(t0_, t1_), hi = std::max(t0_, t1_);
  // Times computed as t0 + (t1 - t0) k / n can round a few ulps past an end: those are the end
  // (as Tracker::run takes them).
  const double slack = 8 * std::numeric_limits<double>::epsilon() * std::max({std::abs(lo), std::abs(hi), hi - lo});
  std::vector<double> times = requested;
  double prev = t0_;
  for (double& t : times) {
    if (!std::isfinite(t)) throw InvalidInput("ShapeTracker.run: a time is NaN or infinite");
    if (t < lo - slack || t > hi + slack) {
      std::ostringstream msg;
      msg << "ShapeTracker.run: time " << t << " lies outside [t0, t1] = [" << t0_ << ", " << t1_ << "]";
      throw InvalidInput(msg.str());
    }
    t = std::clamp(t, lo, hi);
    if (dir * (t - prev) < 0) throw InvalidInput("ShapeTracker.run: times must run from t0 towards t1");
    prev = t;
  }

  ShapeTrackResult out;
  ShapeTrackStats& st = out.stats;
  st.facesA = a_->faceCount();
  st.facesB = b_->faceCount();
  st.pairs = st.facesA * st.facesB;
  st.cullSeconds = cullSeconds_;
  out.pairs = pairs_;
  const size_t np = pairs_.size(), nt = times.size();
  st.tracked = static_cast<int>(np);
  out.pairResults.resize(np);
  out.pairGeometry.resize(np);

  // Each pair's own times: the run's within its range, and the end of its range (or the run's
  // last time, if that comes first) so that its events up to there are found; that last frame
  // is dropped when it is not one of the run's.
  struct PairTimes {
    size_t first = 0;            // index of the pair's first time in `times`
    std::vector<double> times;
    bool extra = false;          // times.back() is not one of the run's
  };
  std::vector<PairTimes> own(np);
  long totalFrames = 0;
  for (size_t p = 0; p < np; ++p) {
    const ShapePair& sp = pairs_[p];
    PairTimes& pt = own[p];
    pt.first = nt;
    for (size_t i = 0; i < nt; ++i)
      if (dir * (times[i] - sp.t0) >= 0 && dir * (times[i] - sp.t1) <= 0) {
        if (pt.first == nt) pt.first = i;
        pt.times.push_back(times[i]);
      }
    const double end = dir * (sp.t1 - times.back()) <= 0 ? sp.t1 : times.back();
    if (dir * (end - sp.t0) > 0 && (pt.times.empty() || pt.times.back() != end)) {
      pt.times.push_back(end);
      pt.extra = true;
    }
    totalFrames += static_cast<long>(pt.times.size());
  }

  // The caller's progress runs on the calling thread only (which takes its share of the
  // pairs): a GUI's progress bar must not be touched from TBB's worker threads.
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<long> done{0};
  std::atomic<bool> cancelled{false};
  auto report = [&](double t) {
    const long d = ++done;
    if (!progress || cancelled || std::this_thread::get_id() != caller) return !cancelled;
    if (!progress(static_cast<int>(d), static_cast<int>(totalFrames), t)) cancelled = true;
    return !cancelled.load();
  };

  std::vector<std::exception_ptr> failures(np);
  std::vector<std::string> reasons(np);
  auto trackPair = [&](size_t p) {
    const ShapePair& sp = pairs_[p];
    const PairTimes& pt = own[p];
    TrackResult& res = out.pairResults[p];
    if (!pt.times.empty()) {
      // Dense frames, as for a single pair. (They were off while the open segments of one
      // sample at one point, which the surgery left where it marched a segment's cut end out of
      // its face, broke the objects' wires: reconnect marches such an end into the face now.)
      const TrackOptions& pairOptions = options_.track;
      const Tracker tracker(a_->surface(sp.faceA), b_->surface(sp.faceB), sp.t0, sp.t1, pairOptions);
      out.pairGeometry[p] = tracker.pairPtr();
      const ProgressCallback cb = [&](int, int, double t) { return report(t); };
      try {
        res = tracker.run(pt.times, cb);
      } catch (const Cancelled&) {
        throw;
      } catch (...) {
        // A valid input never fails: what always works is a static intersection per frame.
        std::string what = "unknown failure";
        try {
          throw;
        } catch (const std::exception& ex) {
          what = ex.what();
        } catch (const Standard_Failure& ex) {
          what = std::string("OCCT ") + ex.GetMessageString();
        }
        if (!options_.track.fallback) throw;
        reasons[p] = "pair (face " + std::to_string(sp.faceA) + ", face " + std::to_string(sp.faceB) + "): " + what;
        res = TrackResult();
        MarchOptions march;
        march.spacing = tracker.options().spacing;
        march.tolerance = 0.1 * options_.track.tolerance;
        for (size_t k = 0; k < pt.times.size(); ++k) {
          SeedReport rep;
          Frame f;
          f.time = f.sampleTime = pt.times[k];
          f.loops = seedLoops(tracker.pair(), pt.times[k], march, options_.track.seed, &rep);
          f.verified = rep.complete();
          res.frames.push_back(std::move(f));
          if (!report(pt.times[k])) throw Cancelled("ShapeTracker.run: cancelled");
        }
      }
    } else {
      out.pairGeometry[p] = std::make_shared<IntersectionPair>(a_->surface(sp.faceA), b_->surface(sp.faceB));
    }
    // One frame per time of the run: no curves outside the pair's range.
    std::vector<Frame> full(nt);
    for (size_t i = 0; i < nt; ++i) full[i].time = full[i].sampleTime = times[i];
    const size_t kept = pt.times.size() - (pt.extra ? 1 : 0);
    for (size_t k = 0; k < kept && k < res.frames.size(); ++k) full[pt.first + k] = std::move(res.frames[k]);
    res.frames = std::move(full);
  };
  const auto clock = std::chrono::steady_clock::now();
  auto guarded = [&](size_t p) {
    try {
      trackPair(p);
    } catch (...) {
      failures[p] = std::current_exception();
      cancelled = true;  // the run fails: stop the others early
    }
  };
  if (options_.parallel && np > 1)
    tbb::parallel_for(tbb::blocked_range<size_t>(0, np, 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t p = r.begin(); p != r.end(); ++p) guarded(p);
    });
  else
    for (size_t p = 0; p < np; ++p) guarded(p);
  // A real failure first, else the cancellation.
  std::exception_ptr cancel;
  for (size_t p = 0; p < np; ++p) {
    if (!failures[p]) continue;
    try {
      std::rethrow_exception(failures[p]);
    } catch (const Cancelled&) {
      cancel = failures[p];
    } catch (...) {
      throw;
    }
  }
  if (cancel) std::rethrow_exception(cancel);
  st.trackSeconds = secondsSince(clock);
  for (size_t p = 0; p < np; ++p) {
    if (!reasons[p].empty()) {
      ++st.fallbacks;
      st.fallbackReasons.push_back(reasons[p]);
    }
    const TrackStats& ps = out.pairResults[p].stats;
    st.eventFallbacks += ps.fallbacks;
    st.evolutionReseeds += ps.evolutionReseeds;
    st.degeneratePieces += ps.degeneratePieces;
    st.polePasses += ps.polePasses;
  }

  const auto joinClock = std::chrono::steady_clock::now();
  const double distance =
      options_.joinDistance > 0 ? options_.joinDistance : 100 * options_.track.tolerance;
  const double eventSlack = options_.track.eventRadius * std::min(a_->size(), b_->size());
  out.frames.resize(nt);
  for (size_t i = 0; i < nt; ++i) {
    ShapeFrame& f = out.frames[i];
    f.time = times[i];
    const std::vector<PairCurves> curves = out.curves(i);
    JoinReport rep;
    f.wires = joinWires(curves, *a_, *b_, distance, &rep, eventSlack);
    f.unjoined = rep.unjoined;
    f.verified = rep.unjoined == 0;
    for (size_t p = 0; p < np; ++p) f.verified = f.verified && out.pairResults[p].frames[i].verified;
    if (!f.verified) ++st.unverifiedFrames;
  }
  st.joinSeconds = secondsSince(joinClock);

  std::vector<const TrackResult*> results;
  for (const TrackResult& r : out.pairResults) results.push_back(&r);
  out.contact = contactEvents(results, times, t0_, t1_);
  st.contactMismatches = out.contact.mismatches;
  if (progress && !progress(static_cast<int>(totalFrames), static_cast<int>(totalFrames), times.back()))
    throw Cancelled("ShapeTracker.run: cancelled");
  return out;
}

}  // namespace tracer
