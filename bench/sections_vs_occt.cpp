// Curves by ODE vs OCCT, side by side in one run:
// - plane sections (tracer::planeSection, every component) vs GeomAPI_IntSS of the plane and
//   the same B-spline surface, on a torus and on the paraboloid z = x^2 + y^2 (an exact
//   degree-2 B-spline patch), with exact answers for both;
// - closest points (tracer::closestPoint) vs GeomAPI_ProjectPointOnSurf, on many points around
//   the torus, against the analytic nearest point.
// Prints CPU time per call, the time ratio (Tracer / OCCT) and the largest distance of each
// result from the exact answer.
//
// Usage: sections_vs_occt

#include <GeomAPI_IntSS.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Plane.hxx>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <gp_Pln.hxx>
#include <random>
#include <string>
#include <vector>

#include "scenarios.h"
#include "tracer/trace/gradient.h"
#include "tracer/trace/section.h"

namespace {

using tracer::Surface;
using tracer::Vec3;

#ifndef TRACER_BENCH_BUILD_TYPE
#define TRACER_BENCH_BUILD_TYPE "unknown"
#endif

constexpr double kIntssTolerance = 1e-7;
constexpr int kIntssSamplesPerLine = 400;

double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// CPU seconds per call of fn: repeated until 0.3 s have passed, best of 3 such runs.
double timePerCall(const std::function<void()>& fn) {
  double best = 1e300;
  for (int run = 0; run < 3; ++run) {
    int calls = 0;
    const double t0 = cpuSeconds();
    double t = t0;
    while (t - t0 < 0.1 || calls < 2) {
      fn();
      ++calls;
      t = cpuSeconds();
    }
    best = std::min(best, (t - t0) / calls);
  }
  return best;
}

struct SectionCase {
  std::string name;
  const Surface* surface;
  Vec3 point, normal;
  // Distance of p from the exact section (the plane and the surface), analytic.
  std::function<double(const Vec3&)> error;
};

void runSection(const SectionCase& c) {
  const Vec3 n = c.normal.normalized();
  std::vector<tracer::TracedCurve> curves;
  const double tTracer =
      timePerCall([&] { curves = tracer::planeSection(*c.surface, c.point, n); });
  double errTracer = 0;
  size_t points = 0;
  for (const auto& curve : curves)
    for (const Vec3& p : curve.points) {
      errTracer = std::max(errTracer, c.error(p));
      ++points;
    }
  Handle(Geom_Plane) plane = new Geom_Plane(
      gp_Pln(gp_Pnt(c.point.x(), c.point.y(), c.point.z()), gp_Dir(n.x(), n.y(), n.z())));
  int lines = 0;
  double errOcct = 0;
  const double tOcct = timePerCall([&] {
    GeomAPI_IntSS intss(plane, c.surface->bspline(), kIntssTolerance);
    lines = intss.IsDone() ? intss.NbLines() : -1;
  });
  GeomAPI_IntSS intss(plane, c.surface->bspline(), kIntssTolerance);
  for (int i = 1; i <= lines; ++i) {
    const Handle(Geom_Curve) line = intss.Line(i);
    const double a = line->FirstParameter(), b = line->LastParameter();
    for (int k = 0; k <= kIntssSamplesPerLine; ++k) {
      const gp_Pnt p = line->Value(a + (b - a) * k / kIntssSamplesPerLine);
      errOcct = std::max(errOcct, c.error(Vec3(p.X(), p.Y(), p.Z())));
    }
  }
  std::printf("%-28s %9.3f %9.3f %7.2f   %9.2e %9.2e   %3zu / %3d\n", c.name.c_str(), 1e3 * tTracer,
              1e3 * tOcct, tTracer / tOcct, errTracer, errOcct, curves.size(), lines);
  (void)points;
}

}  // namespace

int main() {
  std::printf(
      "sections_vs_occt (%s build): CPU ms per call, ratio Tracer / OCCT, largest distance "
      "from the exact answer\n\n",
      TRACER_BENCH_BUILD_TYPE);
  const double R = 2.0, r = 0.7;
  const Surface torus =
      Surface::fromFace(tracer::scenarios::makeTorusFace(Vec3::Zero(), Vec3::UnitZ(), R, r));
  const Surface bowl = Surface::fromFace(tracer::scenarios::makeParaboloidFace());
  auto torusError = [&](const Vec3& n, double d) {
    return [=](const Vec3& p) {
      const double onTorus = std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r);
      return std::max(onTorus, std::abs(p.dot(n) - d));
    };
  };
  // z = x^2 + y^2 cut by z = a + b x: the circle (x - b/2)^2 + y^2 = a + b^2/4 in the plane.
  auto bowlError = [](double a, double b) {
    return [=](const Vec3& p) {
      const double rho = std::sqrt(a + b * b / 4);
      const double inPlane = std::abs(p.z() - a - b * p.x());
      return std::max(inPlane, std::abs(std::hypot(p.x() - b / 2, p.y()) - rho));
    };
  };
  const double va = std::asin(r / R);
  const Vec3 villarceau(-std::sin(va), 0, std::cos(va));
  std::printf(
      "plane section                  Tracer      OCCT   ratio      Tracer      OCCT   "
      "curves/lines\n");
  const std::vector<SectionCase> cases = {
      {"torus z = 0.3", &torus, Vec3(0, 0, 0.3), Vec3::UnitZ(), torusError(Vec3::UnitZ(), 0.3)},
      {"torus x = 0.5", &torus, Vec3(0.5, 0, 0), Vec3::UnitX(), torusError(Vec3::UnitX(), 0.5)},
      {"torus x = 1.8", &torus, Vec3(1.8, 0, 0), Vec3::UnitX(), torusError(Vec3::UnitX(), 1.8)},
      {"torus Villarceau plane", &torus, Vec3::Zero(), villarceau, torusError(villarceau, 0)},
      {"paraboloid z = 0.5", &bowl, Vec3(0, 0, 0.5), Vec3::UnitZ(), bowlError(0.5, 0)},
      {"paraboloid z = 0.3 + 0.2 x", &bowl, Vec3(0, 0, 0.3), Vec3(-0.2, 0, 1), bowlError(0.3, 0.2)},
  };
  for (const SectionCase& c : cases) runSection(c);

  // Closest points around the torus.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  std::vector<Vec3> qs;
  while (qs.size() < 500) {
    const Vec3 q(u(rng), u(rng), u(rng));
    if (std::hypot(q.x(), q.y()) > 0.3) qs.push_back(q);
  }
  auto exact = [&](const Vec3& q) {
    const Vec3 c = R * Vec3(q.x(), q.y(), 0).normalized();
    return Vec3(c + r * (q - c).normalized());
  };
  double errTracer = 0, errOcct = 0, errOcctInit = 0, errTracerOcctEval = 0;
  size_t i = 0;
  const double tTracer = timePerCall([&] {
    const Vec3& q = qs[i++ % qs.size()];
    const tracer::ClosestPoint cp = tracer::closestPoint(torus, q);
    errTracer = std::max(errTracer, (cp.point - exact(q)).norm());
    const gp_Pnt o = torus.bspline()->Value(cp.uv.x(), cp.uv.y());
    errTracerOcctEval = std::max(errTracerOcctEval, (Vec3(o.X(), o.Y(), o.Z()) - exact(q)).norm());
  });
  i = 0;
  const double tOcct = timePerCall([&] {
    const Vec3& q = qs[i++ % qs.size()];
    GeomAPI_ProjectPointOnSurf proj(gp_Pnt(q.x(), q.y(), q.z()), torus.bspline());
    const gp_Pnt p = proj.NearestPoint();
    errOcct = std::max(errOcct, (Vec3(p.X(), p.Y(), p.Z()) - exact(q)).norm());
  });
  // OCCT with its sample grid built once (Init), then Perform per point.
  GeomAPI_ProjectPointOnSurf reused;
  const tracer::ParamBox box = torus.box();
  reused.Init(torus.bspline(), box.u0, box.u1, box.v0, box.v1);
  i = 0;
  const double tOcctInit = timePerCall([&] {
    const Vec3& q = qs[i++ % qs.size()];
    reused.Perform(gp_Pnt(q.x(), q.y(), q.z()));
    const gp_Pnt p = reused.NearestPoint();
    errOcctInit = std::max(errOcctInit, (Vec3(p.X(), p.Y(), p.Z()) - exact(q)).norm());
  });
  std::printf("\nclosest point (%zu points)      Tracer      OCCT   ratio      Tracer      OCCT\n",
              qs.size());
  std::printf("%-28s %9.4f %9.4f %7.2f   %9.2e %9.2e\n", "torus, ProjectPointOnSurf", 1e3 * tTracer,
              1e3 * tOcct, tTracer / tOcct, errTracer, errOcct);
  std::printf("%-28s %9.4f %9.4f %7.2f   %9.2e %9.2e\n", "torus, OCCT grid reused", 1e3 * tTracer,
              1e3 * tOcctInit, tTracer / tOcctInit, errTracer, errOcctInit);
  std::printf("(Tracer's feet evaluated by OCCT at its uv: %.2e)\n", errTracerOcctEval);
  return 0;
}
