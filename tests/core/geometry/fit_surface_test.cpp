// Tests of tracer::fitVectorFunction: accuracy away from the check points, exact
// interpolation, cubic reproduction, the doubling strategy and its failure mode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_support.h"
#include "tracer/core/error.h"
#include "tracer/geometry/fit_surface.h"

namespace tracer {
namespace {

using namespace geomtest;

Vec3 smooth(const Vec2& s) {
  const double u = s.x(), v = s.y();
  return {std::sin(2 * u) * std::cos(v), std::exp(0.5 * u * v), 1 / (2 + u + v)};
}

double maxErrorAtRandomPoints(const Handle(Geom_BSplineSurface)& fit,
                              const std::function<Vec3(const Vec2&)>& f, const ParamBox& box,
                              unsigned seed, int n) {
  Sampler rng(seed);
  double err = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 s = rng.inBox(box);
    err = std::max(err, (toVec(fit->Value(s.x(), s.y())) - f(s)).norm());
  }
  return err;
}

TEST(GeometryFitSurface, SmoothFunctionWithinToleranceAtRandomPoints) {
  const ParamBox box{0, 1.5, -0.5, 1};
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    SCOPED_TRACE(::testing::Message() << "tol = " << tol);
    FitOptions options;
    options.tolerance = tol;
    FitReport report;
    const Handle(Geom_BSplineSurface) fit = fitVectorFunction(smooth, box, options, &report);
    ASSERT_FALSE(fit.IsNull());
    EXPECT_LE(report.maxError, tol);
    EXPECT_GE(report.cellsU, options.initialCells);
    EXPECT_LE(report.cellsU, options.maxCells);
    EXPECT_GE(report.cellsV, options.initialCells);
    EXPECT_LE(report.cellsV, options.maxCells);
    EXPECT_LE(maxErrorAtRandomPoints(fit, smooth, box, 41, 2000), tol);
    // The box corners and edges (not-a-knot ends).
    for (double u : {box.u0, box.u1})
      for (double v : {box.v0, 0.3, box.v1})
        EXPECT_LE((toVec(fit->Value(u, v)) - smooth(Vec2(u, v))).norm(), tol);
  }
}

TEST(GeometryFitSurface, ResultIsANonRationalBicubicOnTheBox) {
  const ParamBox box{-2, 3, 10, 10.5};
  FitReport report;
  const Handle(Geom_BSplineSurface) fit =
      fitVectorFunction([](const Vec2& s) { return Vec3(s.x(), s.y(), std::sin(s.x()) * (s.y() - 10)); },
                        box, FitOptions{}, &report);
  EXPECT_EQ(fit->UDegree(), 3);
  EXPECT_EQ(fit->VDegree(), 3);
  EXPECT_FALSE(fit->IsURational());
  EXPECT_FALSE(fit->IsVRational());
  EXPECT_FALSE(fit->IsUPeriodic());
  double u0, u1, v0, v1;
  fit->Bounds(u0, u1, v0, v1);
  EXPECT_DOUBLE_EQ(u0, box.u0);
  EXPECT_DOUBLE_EQ(u1, box.u1);
  EXPECT_DOUBLE_EQ(v0, box.v0);
  EXPECT_DOUBLE_EQ(v1, box.v1);
  // Not-a-knot: cells + 1 sites, cells + 1 poles per direction.
  EXPECT_EQ(fit->NbUPoles(), report.cellsU + 1);
  EXPECT_EQ(fit->NbVPoles(), report.cellsV + 1);
}

TEST(GeometryFitSurface, InterpolatesAtTheGridSites) {
  const ParamBox box{0, 1.5, -0.5, 1};
  FitOptions options;
  options.tolerance = 1e-5;
  FitReport report;
  const Handle(Geom_BSplineSurface) fit = fitVectorFunction(smooth, box, options, &report);
  for (int i = 0; i <= report.cellsU; ++i) {
    for (int j = 0; j <= report.cellsV; ++j) {
      const Vec2 s(box.u0 + box.extent(0) * i / report.cellsU,
                   box.v0 + box.extent(1) * j / report.cellsV);
      EXPECT_TRUE(closeRel(toVec(fit->Value(s.x(), s.y())), smooth(s), 1e-12, "site"));
    }
  }
}

TEST(GeometryFitSurface, ReproducesBicubicPolynomialsOnTheFirstGrid) {
  auto cubic = [](const Vec2& s) {
    const double u = s.x(), v = s.y();
    return Vec3(u * u * u - 2 * u * v * v + 1, v * v * v * u * u * u + u * v, 3 - u + 0.5 * v * v);
  };
  const ParamBox box{-1, 2, 0, 1};
  FitOptions options;
  options.tolerance = 1e-10;
  options.initialCells = 4;
  FitReport report;
  const Handle(Geom_BSplineSurface) fit = fitVectorFunction(cubic, box, options, &report);
  EXPECT_EQ(report.cellsU, 4);
  EXPECT_EQ(report.cellsV, 4);
  EXPECT_LE(maxErrorAtRandomPoints(fit, cubic, box, 42, 500), 1e-11);
  // Derivatives too, against the analytic ones.
  Sampler rng(43);
  for (int k = 0; k < 50; ++k) {
    const Vec2 s = rng.inBox(box);
    const double u = s.x(), v = s.y();
    gp_Pnt P;
    gp_Vec Du, Dv;
    fit->D1(u, v, P, Du, Dv);
    EXPECT_TRUE(closeRel(toVec(Du), Vec3(3 * u * u - 2 * v * v, 3 * v * v * v * u * u + v, -1), 1e-9, "du"));
    EXPECT_TRUE(closeRel(toVec(Dv), Vec3(-4 * u * v, 3 * v * v * u * u * u + u, v), 1e-9, "dv"));
  }
}

TEST(GeometryFitSurface, InitialCellsBelowFourAreRaised) {
  FitOptions options;
  options.initialCells = 1;
  options.tolerance = 1e-3;
  FitReport report;
  const Handle(Geom_BSplineSurface) fit =
      fitVectorFunction([](const Vec2& s) { return Vec3(s.x(), s.y(), 0); }, ParamBox{}, options, &report);
  EXPECT_EQ(report.cellsU, 4);
  EXPECT_LE(maxErrorAtRandomPoints(fit, [](const Vec2& s) { return Vec3(s.x(), s.y(), 0); },
                                   ParamBox{}, 44, 100),
            1e-12);
}

TEST(GeometryFitSurface, NotConvergedWhenMaxCellsIsTooSmall) {
  auto wavy = [](const Vec2& s) { return Vec3(std::sin(30 * s.x()), std::cos(25 * s.y()), s.x() * s.y()); };
  FitOptions options;
  options.tolerance = 1e-10;
  options.maxCells = 16;
  EXPECT_THROW(fitVectorFunction(wavy, ParamBox{}, options), NotConverged);
  // maxCells below initialCells: no attempt at all can succeed.
  options.tolerance = 1;
  options.initialCells = 8;
  options.maxCells = 7;
  EXPECT_THROW(fitVectorFunction(wavy, ParamBox{}, options), NotConverged);
}

// bestEffort: the finest fit instead of NotConverged, reported as not reached; it is the fit a
// single grid of maxCells cells gives (made here directly, with a tolerance it meets).
TEST(GeometryFitSurface, BestEffortReturnsTheFinestFit) {
  auto wavy = [](const Vec2& s) { return Vec3(std::sin(30 * s.x()), std::cos(25 * s.y()), s.x() * s.y()); };
  FitOptions options;
  options.tolerance = 1e-10;
  options.maxCells = 16;
  options.bestEffort = true;
  FitReport report;
  Handle(Geom_BSplineSurface) fit;
  ASSERT_NO_THROW(fit = fitVectorFunction(wavy, ParamBox{}, options, &report));
  ASSERT_FALSE(fit.IsNull());
  EXPECT_FALSE(report.reached);
  EXPECT_GT(report.maxError, options.tolerance);
  EXPECT_EQ(report.cellsU, 16);
  EXPECT_EQ(report.cellsV, 16);
  FitOptions once;
  once.tolerance = 10;
  once.initialCells = once.maxCells = 16;
  FitReport onceReport;
  const Handle(Geom_BSplineSurface) direct = fitVectorFunction(wavy, ParamBox{}, once, &onceReport);
  EXPECT_TRUE(onceReport.reached);
  EXPECT_DOUBLE_EQ(onceReport.maxError, report.maxError);
  Sampler rng(44);
  for (int k = 0; k < 200; ++k) {
    const Vec2 s = rng.inBox(ParamBox{});
    EXPECT_LE((toVec(fit->Value(s.x(), s.y())) - toVec(direct->Value(s.x(), s.y()))).norm(), 1e-14);
  }
  // Without it, the same fit throws.
  options.bestEffort = false;
  EXPECT_THROW(fitVectorFunction(wavy, ParamBox{}, options), NotConverged);
}

TEST(GeometryFitSurface, GridDoublingIsConsistentWithMaxCells) {
  // A fit that needs c cells succeeds with maxCells = c and fails with c - 1.
  const ParamBox box{0, 1.5, -0.5, 1};
  FitOptions options;
  options.tolerance = 1e-7;
  FitReport report;
  fitVectorFunction(smooth, box, options, &report);
  ASSERT_GT(report.cellsU, options.initialCells);  // needed at least one doubling
  options.maxCells = report.cellsU;
  FitReport again;
  EXPECT_NO_THROW(fitVectorFunction(smooth, box, options, &again));
  EXPECT_EQ(again.cellsU, report.cellsU);
  options.maxCells = report.cellsU - 1;
  EXPECT_THROW(fitVectorFunction(smooth, box, options), NotConverged);
}

// A function that is only C1 across u = 0.3 and v = 0.6 (a jump of the second derivative) and
// piecewise cubic: with those breaks it is reproduced exactly on the first grid; without them
// a smooth cubic spline converges slowly and the tolerance is out of reach.
Vec3 piecewise(const Vec2& s) {
  const double a = std::max(s.x() - 0.3, 0.0), b = std::max(0.6 - s.y(), 0.0);
  return {a * a, b * b * s.x(), s.x() * s.x() * s.x() - s.y()};
}

TEST(GeometryFitSurface, BreaksMakePiecewiseFunctionsExact) {
  FitOptions options;
  options.tolerance = 1e-10;
  options.initialCells = 8;
  FitReport report;
  const Handle(Geom_BSplineSurface) fit =
      fitVectorFunction(piecewise, ParamBox{}, options, &report, {0.3}, {0.6});
  EXPECT_LE(maxErrorAtRandomPoints(fit, piecewise, ParamBox{}, 45, 1000), 1e-11);
  EXPECT_LE(report.maxError, 1e-10);
  // The breaks are knots of the result.
  auto hasKnot = [](const Handle(Geom_BSplineSurface)& s, int dir, double x) {
    const int n = dir == 0 ? s->NbUKnots() : s->NbVKnots();
    for (int i = 1; i <= n; ++i)
      if (std::abs((dir == 0 ? s->UKnot(i) : s->VKnot(i)) - x) < 1e-14) return true;
    return false;
  };
  EXPECT_TRUE(hasKnot(fit, 0, 0.3));
  EXPECT_TRUE(hasKnot(fit, 1, 0.6));
  // Unsorted, repeated and out-of-box breaks (and the box ends) mean the same.
  FitReport messy;
  const Handle(Geom_BSplineSurface) fit2 = fitVectorFunction(
      piecewise, ParamBox{}, options, &messy, {0.3, -2.0, 1.0, 0.3, 5.0, 0.0}, {0.6, 0.6, 1.5});
  EXPECT_EQ(messy.cellsU, report.cellsU);
  EXPECT_EQ(messy.cellsV, report.cellsV);
  EXPECT_LE(maxErrorAtRandomPoints(fit2, piecewise, ParamBox{}, 46, 1000), 1e-11);
  // Without the breaks: not reachable with 64 cells.
  options.maxCells = 64;
  EXPECT_THROW(fitVectorFunction(piecewise, ParamBox{}, options), NotConverged);
}

TEST(GeometryFitSurface, BreaksAtSmoothPointsStillFitWithinTolerance) {
  const ParamBox box{0, 1.5, -0.5, 1};
  FitOptions options;
  options.tolerance = 1e-7;
  FitReport report;
  const Handle(Geom_BSplineSurface) fit =
      fitVectorFunction(smooth, box, options, &report, {0.2, 0.5, 1.1}, {0.0});
  EXPECT_LE(report.maxError, 1e-7);
  EXPECT_LE(maxErrorAtRandomPoints(fit, smooth, box, 47, 2000), 1e-7);
  EXPECT_LE(report.cellsU, options.maxCells);
}

// Many breaks in v must not cap the refinement in u: the smooth function needs more than four
// cells in u for this tolerance, and the breaks in v are at points where it is smooth anyway.
TEST(GeometryFitSurface, ManyBreaksInOneDirectionDoNotStarveTheOther) {
  const ParamBox box{0, 1.5, -0.5, 1};
  std::vector<double> breaksV;
  for (int i = 1; i < 70; ++i) breaksV.push_back(box.v0 + box.extent(1) * i / 70);
  FitOptions options;
  options.tolerance = 1e-7;
  FitReport report;
  Handle(Geom_BSplineSurface) fit;
  ASSERT_NO_THROW(fit = fitVectorFunction(smooth, box, options, &report, {}, breaksV));
  EXPECT_LE(maxErrorAtRandomPoints(fit, smooth, box, 49, 2000), 1e-7);
}

TEST(GeometryFitSurface, KnotBreaksAreTheDistinctKnots) {
  const Handle(Geom_BSplineSurface) s = makeRandomBSpline(
      48, 3, 2, {0, 0.2, 0.45, 1}, {4, 1, 2, 4}, {-1, 0.5, 2}, {3, 1, 3}, false);
  EXPECT_EQ(knotBreaks(s, 0), (std::vector<double>{0, 0.2, 0.45, 1}));
  EXPECT_EQ(knotBreaks(s, 1), (std::vector<double>{-1, 0.5, 2}));
}

TEST(GeometryFitSurface, NonFiniteFunctionIsRejected) {
  auto bad = [](const Vec2& s) {
    return Vec3(s.x(), s.y(), s.x() > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 0.0);
  };
  EXPECT_THROW(fitVectorFunction(bad, ParamBox{}), Error);
}

}  // namespace
}  // namespace tracer
