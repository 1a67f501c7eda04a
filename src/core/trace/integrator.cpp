#include "tracer/trace/integrator.h"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"

namespace tracer {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

VecX toVec(const State& s) { return Eigen::Map<const VecX>(s.data(), Eigen::Index(s.size())); }
State toState(const VecX& v) { return State(v.data(), v.data() + v.size()); }

enum class Kind { Bound, CurveStop, Reversal, User, Close, Length };

// Singular points are jumped across from this distance (relative to the curve's size) on.
constexpr double kJumpScale = 1e-4;

// The zero of fn in [a, b] where fa and fb differ in sign (toms748, a Brent-like bracketing
// method, to full precision in t).
template <class Fn>
double locate(Fn fn, double a, double b, double fa, double fb) {
  if (fa == 0 || (fa > 0) == (fb > 0) || !(a < b))
    return a;  // no bracket: the event is at the step's start
  if (fb == 0) return b;
  boost::uintmax_t iterations = 100;
  try {
    const auto r = boost::math::tools::toms748_solve(
        fn, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(50), iterations);
    return 0.5 * (r.first + r.second);
  } catch (const std::exception&) {
    return a;  // not continuous across the step (NaN inside): the event is at its start
  }
}

}  // namespace

OdePath integrate(const OdeCurve& curve, const VecX& x0, double sign, const TraceOptions& o,
                  bool detectClosing) {
  const int n = curve.dim();
  const double size = curve.size();
  const double maxStep = o.maxStep > 0 ? o.maxStep : curve.stepScale() / 32;
  if (!x0.allFinite()) throw InvalidInput("trace: the start has NaN coordinates");
  double orient = sign;
  bool singular = false;
  auto rhs = [&](const State& x, State& dx, double) {
    VecX v(n);
    if (!curve.velocity(toVec(x), v) || !v.allFinite()) {
      singular = true;
      v.setZero();
    }
    for (int i = 0; i < n; ++i) dx[i] = orient * v[i];
  };
  auto stepper =
      odeint::make_dense_output(o.absTol, o.relTol, maxStep, odeint::runge_kutta_dopri5<State>());

  OdePath path;
  path.states.push_back(x0);
  path.s.push_back(0);
  path.length.push_back(0);
  double length = 0;  // on the surface (3D)

  const std::vector<DomainBound> bounds = curve.bounds();
  auto boundValue = [&](const DomainBound& b, const VecX& x) {
    return b.side * (x[b.coord] - b.value);
  };
  // The closing test: the plane through the start normal to the start tangent.
  const Vec3 p0 = curve.point(x0);
  Vec3 t0 = Vec3::Zero();
  {
    VecX v(n);
    if (curve.velocity(x0, v) && v.allFinite() && v.norm() > 0) {
      const double h = 1e-6 * std::max(1.0, size) / v.norm();
      t0 = (curve.point(x0 + h * orient * v) - curve.point(x0 - h * orient * v)).normalized();
    } else {
      path.stop = StopReason::Singular;
      return path;
    }
  }
  auto closeValue = [&](const VecX& x) { return (curve.point(x) - p0).dot(t0); };
  // Projected onto the curve, to within rounding.
  auto onCurve = [&](VecX& x) { return curve.project(x) && curve.residual(x) <= 1e-9 * size; };
  // The 3D direction of +V at x (by a central difference of points along it).
  auto direction3 = [&](const VecX& x, Vec3& d) {
    VecX v(n);
    if (!curve.velocity(x, v) || !v.allFinite() || !(v.norm() > 0)) return false;
    const double h = 1e-7 * std::max(1.0, size) / v.norm();
    d = curve.point(x + h * v) - curve.point(x - h * v);
    return d.norm() > 0;
  };
  auto userValue = [&](const VecX& x) { return o.stop(curve.point(x)); };

  // A curve stop that holds at the start already (a flow started at its target).
  for (int k = 0; k < curve.stopCount(); ++k) {
    if (curve.stopValue(k, x0) <= 0) {
      path.stop = curve.stopReason(k);
      return path;
    }
  }
  const double dt0 = std::min(maxStep, 1e-3 * curve.stepScale());
  State x = toState(x0);
  stepper.initialize(x, 0.0, dt0);
  VecX prev = x0;
  double prevClose = 0, prevUser = o.stop ? userValue(x0) : 0;
  double rhoMax = curve.regularity(x0), rhoPrev = rhoMax;

  for (int step = 0; step < o.maxSteps; ++step) {
    std::pair<double, double> interval;
    try {
      interval = stepper.do_step(rhs);
    } catch (const odeint::step_adjustment_error&) {
      path.stop = StopReason::Singular;  // no step size meets the tolerances here
      return path;
    }
    const double ta = interval.first, tb = interval.second;
    if (singular) {
      path.stop = StopReason::Singular;
      return path;
    }
    const VecX x1 = toVec(stepper.current_state());
    if (!x1.allFinite()) {
      path.stop = StopReason::Singular;
      return path;
    }
    auto at = [&](double t) {
      State s(n);
      stepper.calc_state(t, s);
      return toVec(s);
    };
    // 3D arc length over [a, b]: the ODE variable itself at unit 3D speed, else 3-point
    // Gauss-Legendre on the 3D speed of V at the dense output's states.
    auto arc = [&](double a, double b) {
      if (curve.arcLength()) return b - a;
      if (!curve.wantsLength()) return (curve.point(at(b)) - curve.point(at(a))).norm();
      const double g = std::sqrt(0.6);
      auto speed = [&](double t) {
        const VecX y = at(t);
        VecX v(n);
        if (!curve.velocity(y, v) || !v.allFinite()) return 0.0;
        const double e = 1e-7 * std::max(1.0, curve.stepScale());
        return (curve.point(y + e * v) - curve.point(y - e * v)).norm() / (2 * e);
      };
      auto gauss = [&](double a, double b) {
        const double m = 0.5 * (a + b), h = 0.5 * (b - a);
        return h * (5 * speed(m - g * h) + 8 * speed(m) + 5 * speed(m + g * h)) / 9;
      };
      // Halved until the halves agree: the speed has kinks at the B-spline's knots.
      std::function<double(double, double, double, int)> adapt = [&](double a, double b,
                                                                     double whole, int depth) {
        const double mid = 0.5 * (a + b), l = gauss(a, mid), r = gauss(mid, b);
        if (depth >= 12 || std::abs(l + r - whole) <= 1e-13 * std::max(1.0, size)) return l + r;
        return adapt(a, mid, l, depth + 1) + adapt(mid, b, r, depth + 1);
      };
      return adapt(a, b, gauss(a, b), 0);
    };

    // Events in this step: the earliest wins.
    Kind kind = Kind::Length;
    int index = -1;
    double tEvent = std::numeric_limits<double>::infinity();
    auto consider = [&](Kind k, int i, double t) {
      if (t < tEvent) {
        tEvent = t;
        kind = k;
        index = i;
      }
    };
    for (size_t i = 0; i < bounds.size(); ++i) {
      const double fb = boundValue(bounds[i], x1);
      if (fb >= 0) continue;
      const double fa = boundValue(bounds[i], prev);
      consider(Kind::Bound, int(i),
               locate([&](double t) { return boundValue(bounds[i], at(t)); }, ta, tb, fa, fb));
    }
    for (int k = 0; k < curve.stopCount(); ++k) {
      const double fb = curve.stopValue(k, x1);
      if (fb > 0) continue;
      const double fa = curve.stopValue(k, prev);
      consider(Kind::CurveStop, k,
               locate([&](double t) { return curve.stopValue(k, at(t)); }, ta, tb, fa, fb));
    }
    if (curve.stopsOnReversal()) {
      VecX v0(n), v1(n), vt(n);
      if (curve.velocity(prev, v0) && curve.velocity(x1, v1) && v0.dot(v1) < 0) {
        auto turn = [&](double t) { return curve.velocity(at(t), vt) ? vt.dot(v0) : -1.0; };
        consider(Kind::Reversal, 0, locate(turn, ta, tb, v0.dot(v0), v0.dot(v1)));
      }
    }
    double user = 0;
    if (o.stop) {
      user = userValue(x1);
      if (prevUser != 0 && (user == 0 || (user > 0) != (prevUser > 0)))
        consider(Kind::User, 0,
                 locate([&](double t) { return userValue(at(t)); }, ta, tb, prevUser, user));
    }
    const double close = closeValue(x1);
    if (detectClosing && prevClose < 0 && close >= 0) {
      const double t =
          locate([&](double t) { return closeValue(at(t)); }, ta, tb, prevClose, close);
      const double chord = (curve.point(x1) - curve.point(prev)).norm();
      if ((curve.point(at(t)) - p0).norm() < o.closeTol * size + 1e-3 * chord)
        consider(Kind::Close, 0, t);
    }
    if (tb >= o.maxLength) consider(Kind::Length, 0, o.maxLength);

    if (std::isfinite(tEvent)) {
      VecX xe = at(tEvent);
      switch (kind) {
        case Kind::Bound:
          curve.projectOnBound(xe, bounds[index]);
          path.stop = StopReason::Boundary;
          break;
        case Kind::CurveStop:
          curve.project(xe);
          path.stop = curve.stopReason(index);
          break;
        case Kind::Reversal:
          curve.project(xe);
          path.stop = StopReason::Stationary;
          break;
        case Kind::User:
          curve.project(xe);
          path.stop = StopReason::Event;
          break;
        case Kind::Close:
          xe = x0;  // a closed curve ends exactly at its start
          path.stop = StopReason::Closed;
          path.closed = true;
          break;
        case Kind::Length:
          curve.project(xe);
          path.stop = StopReason::Length;
          break;
      }
      if (kind != Kind::Close) curve.wrap(xe);
      path.states.push_back(xe);
      path.s.push_back(tEvent);
      path.length.push_back(length + arc(ta, tEvent));
      return path;
    }

    VecX x1p = x1;
    if (!curve.project(x1p)) {
      path.stop = StopReason::Singular;
      return path;
    }
    double t = tb;
    double dt = stepper.current_time_step();
    // A simple singular point (node, or a pole of a parametrisation) ahead: the regularity falls
    // linearly towards 0 there and the direction field flips across it, so the stepper would
    // stall. Extrapolate the distance to it; approach it with steps of half that distance
    // until it is within kJumpScale of the size (the field is smooth up to it), then jump
    // across along the chord, a short jump whose chords are as long as the curve within
    // rounding, and continue on the same branch.
    const double rho = curve.regularity(x1p);
    bool jumped = false;
    double jumpLength = 0, perState = 0;
    VecX dir, landing;
    Vec3 travel = Vec3::Zero(), from3 = Vec3::Zero();
    if (std::isfinite(rho)) {
      rhoMax = std::max(rhoMax, rho);
      const double rel = rho / rhoMax, relPrev = rhoPrev / rhoMax;
      const double chord = (x1p - prev).norm();
      if (rel < 0.05 && rel < relPrev && chord > 0) {
        const double delta = chord * rel / (relPrev - rel);
        // The same distance in 3D (along the last chord's ratio), and in the ODE variable.
        const double chord3 = (curve.point(x1p) - curve.point(prev)).norm();
        const double delta3 = delta * chord3 / chord;
        const double ahead = curve.arcLength() ? delta3 : delta;
        if (delta < 2 * chord && delta3 > kJumpScale * std::max(size, 1e-300) && ahead > 0) {
          dt = std::min(dt, 0.5 * ahead);
        } else if (delta < 2 * chord) {
          dir = (x1p - prev) / chord;
          jumpLength = delta + std::max(delta, 0.05 * chord);
          travel = (curve.point(x1p) - curve.point(prev)) / chord3;
          from3 = curve.point(x1p);
          perState = chord3 / chord;
          // Land on a regular point of the curve past the node; further if the landing
          // projects onto the singular set (a pole's row of a sphere's uv box).
          for (int attempt = 0; attempt < 4 && !jumped; ++attempt) {
            if (attempt > 0) jumpLength *= 2;
            VecX xJump = x1p + jumpLength * dir;
            bool inside = true;
            for (const DomainBound& b : bounds) inside = inside && boundValue(b, xJump) > 0;
            if (!inside) break;
            // Wrapped before projecting: past a pole the unwrapped coordinates mean nothing.
            // The landing is on the plane the same 3D distance ahead along the last chord.
            curve.wrap(xJump);
            const bool landed = curve.projectOnPlane(xJump, from3 + jumpLength * perState * travel, travel);
            Vec3 d3;
            // A landing on the singular point itself (Newton onto a sphere's pole) gives no
            // direction to go on: it must be about as regular as the point the jump left.
            if (landed && onCurve(xJump) && direction3(xJump, d3) &&
                curve.regularity(xJump) >= 0.25 * rho) {
              if (orient * d3.dot(curve.point(xJump) - curve.point(x1p)) < 0) orient = -orient;
              jumped = true;
              landing = xJump;
            }
          }
        }
      }
      rhoPrev = rho;
    }
    // The start inside the jump (a curve seeded at, or closing over, a singular point): the
    // jump crosses the closing plane next to the start; the curve closes there.
    bool closesInJump = false;
    if (jumped && detectClosing) {
      const Vec3 a = curve.point(x1p), b = curve.point(landing);
      closesInJump = closeValue(x1p) < 0 && closeValue(landing) >= 0 &&
                     segmentDistance(a, b, p0) <= o.closeTol * size + 0.01 * (b - a).norm();
    }
    const VecX start = x1p;
    curve.wrap(x1p);
    // Over a pole the wrap reflects a coordinate, and with it the field: keep the 3D direction.
    if (!jumped && x1p != start) {
      Vec3 a, b;
      if (direction3(start, a) && direction3(x1p, b) && a.dot(b) < 0) orient = -orient;
    }
    path.states.push_back(x1p);
    path.s.push_back(t);
    length += arc(ta, tb);
    path.length.push_back(length);
    prev = x1p;
    if (jumped) {
      // Points along the jump, projected (those that fail to project, at the node itself, are
      // left out), so that the polyline and its length stay accurate across the node.
      constexpr int kJumpPoints = 16;
      Vec3 last = curve.point(start);
      for (int i = 1; i <= kJumpPoints; ++i) {
        VecX y = start + (jumpLength * i / kJumpPoints) * dir;
        curve.wrap(y);
        Vec3 d3;
        if (i == kJumpPoints) {
          y = landing;
        } else if (!curve.projectOnPlane(y, from3 + (jumpLength * perState * i / kJumpPoints) * travel, travel) ||
                   !onCurve(y) || !direction3(y, d3)) {
          continue;
        }
        if (closesInJump && closeValue(y) >= 0) {
          // Ends exactly at its start, as a closed curve does.
          length += (p0 - last).norm();
          path.states.push_back(x0);
          path.s.push_back(t + (p0 - last).norm());
          path.length.push_back(length);
          path.stop = StopReason::Closed;
          path.closed = true;
          return path;
        }
        // The chord advances the ODE variable too (exactly for 3D arc length).
        const double chord = (curve.point(y) - last).norm();
        t += chord;
        length += chord;
        last = curve.point(y);
        curve.wrap(y);
        path.states.push_back(y);
        path.s.push_back(t);
        path.length.push_back(length);
        prev = y;
      }
      rhoPrev = curve.regularity(prev);
    }
    prevClose = closeValue(prev);
    if (o.stop) prevUser = userValue(prev);
    x = toState(prev);
    stepper.initialize(x, t, dt);
  }
  path.stop = StopReason::MaxSteps;
  return path;
}

TracedCurve toTracedCurve(const OdeCurve& curve, const OdePath& path) {
  TracedCurve c;
  for (const VecX& x : path.states) {
    c.points.push_back(curve.point(x));
    if (curve.uvCount() > 0) c.uv.push_back(curve.uv(x, 0));
    if (curve.uvCount() > 1) c.uvB.push_back(curve.uv(x, 1));
  }
  c.length = path.length.empty() ? 0 : path.length.back() - path.length.front();
  c.stop = c.startStop = path.stop;
  c.closed = path.closed;
  return c;
}

TracedCurve traceCurve(const OdeCurve& curve, const VecX& x0, const TraceOptions& options,
                       double sign) {
  const OdePath forward = integrate(curve, x0, sign, options, true);
  if (forward.closed || !options.bothDirections) return toTracedCurve(curve, forward);
  const OdePath backward = integrate(curve, x0, -sign, options, false);
  OdePath joined;
  for (size_t i = backward.states.size(); i-- > 1;) {
    joined.states.push_back(backward.states[i]);
    joined.s.push_back(-backward.s[i]);
    joined.length.push_back(-backward.length[i]);
  }
  joined.states.insert(joined.states.end(), forward.states.begin(), forward.states.end());
  joined.s.insert(joined.s.end(), forward.s.begin(), forward.s.end());
  joined.length.insert(joined.length.end(), forward.length.begin(), forward.length.end());
  joined.stop = forward.stop;
  TracedCurve c = toTracedCurve(curve, joined);
  c.startStop = backward.stop;
  return c;
}

}  // namespace tracer
