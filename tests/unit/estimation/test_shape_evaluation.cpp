/// The shape error metric of `ftwire estimate` (polyline distance, marker RMS, order statistics)
/// against closed forms, and the shape-space calibration fit (sensing/shape_calibration_fit.hpp
/// through the rod model, sensing/rod_shape_residual.hpp): its Jacobians against central
/// differences and the recovery of a known calibration and weight from synthetic markers.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/estimation/fixed_shape_backend.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sensing/rod_shape_residual.hpp"
#include "ftwire/sensing/shape_calibration_fit.hpp"

namespace ftwire::estimation {
namespace {

using geometry::Mat6;
using geometry::Vec3;
using geometry::Vec6;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The null model returns its shape for every finite a, and the metric of `ftwire estimate` on it
// is the closed form: markers 3 mm and 4 mm beside a straight shape → RMS √((9 + 16)/2) mm.
TEST(FixedShapeBackend, SameShapeForEveryWrenchAndTheMetricsClosedForm) {
  const std::vector<Vec3> line{Vec3(0, 0, 0), Vec3(0.4, 0, 0), Vec3(0.8, 0, 0)};
  FixedShapeBackend b(line, rod::WireParams{});
  EXPECT_EQ(b.model(), "mean");
  for (const Vec6& a : {Vec6::Zero().eval(), Vec6::Constant(3.0).eval(), (-Vec6::Ones()).eval()}) {
    const ShapeEstimate e = b.estimate(a);
    ASSERT_TRUE(e.ok) << e.error;
    EXPECT_EQ(e.points, line);
    EXPECT_EQ(e.tip.translation(), line.back());
    EXPECT_FALSE(e.stable);
  }
  const std::vector<Vec3> markers{Vec3(0.2, 0.003, 0), Vec3(0.6, 0, -0.004), Vec3(kNan, kNan, kNan)};
  const MarkerError me = marker_error(b.estimate(Vec6::Zero()).points, markers);
  ASSERT_TRUE(me.ok) << me.error;
  EXPECT_NEAR(me.rms_m, std::sqrt((9e-6 + 16e-6) / 2.0), 1e-15);
  EXPECT_FALSE(b.estimate(Vec6::Constant(kNan)).ok);
  EXPECT_THROW(FixedShapeBackend({Vec3::Zero()}, rod::WireParams{}), std::invalid_argument);
  EXPECT_THROW(FixedShapeBackend({Vec3::Zero(), Vec3(kNan, 0, 0)}, rod::WireParams{}), std::invalid_argument);
  rod::WireParams bad;
  bad.L = -1.0;
  EXPECT_THROW(FixedShapeBackend(line, bad), std::invalid_argument);
}

TEST(PolylineDistance, StraightSegmentsAndEnds) {
  const std::vector<Vec3> line{Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 0, 0)};
  EXPECT_NEAR(distance_to_polyline(line, Vec3(0.3, 0.4, 0)), 0.4, 1e-15);    // interior foot
  EXPECT_NEAR(distance_to_polyline(line, Vec3(0.75, 0, -0.2)), 0.2, 1e-15);  // second segment
  EXPECT_NEAR(distance_to_polyline(line, Vec3(-0.3, 0.4, 0)), 0.5, 1e-15);   // before the base
  EXPECT_NEAR(distance_to_polyline(line, Vec3(1.3, 0, 0.4)), 0.5, 1e-15);    // beyond the tip
  EXPECT_NEAR(distance_to_polyline(line, Vec3(0.5, 0, 0)), 0.0, 1e-15);      // on a node
  EXPECT_TRUE(std::isinf(distance_to_polyline({Vec3::Zero()}, Vec3::Zero())));
  // A repeated node (zero-length segment) counts as its node.
  const std::vector<Vec3> rep{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0)};
  EXPECT_NEAR(distance_to_polyline(rep, Vec3(0.3, 0.5, 0)), 0.3, 1e-15);
}

/// m nodes on a quarter circle of radius R in the xy plane; a point on the bisector of a segment
/// at radius ρ is |ρ − R cos(Δ/2)| from its chord (Δ the angle per segment), and the polyline's
/// distance converges to the arc's |ρ − R| within R(1 − cos(Δ/2)).
TEST(PolylineDistance, CircleChordsClosedForm) {
  const double R = 0.3;
  const int m = 200;
  const double span = std::numbers::pi / 2;
  const double step = span / (m - 1);
  std::vector<Vec3> arc;
  for (int k = 0; k < m; ++k) arc.emplace_back(R * std::cos(k * step), R * std::sin(k * step), 0.0);
  for (const int seg : {0, 57, 198}) {
    const double th = (seg + 0.5) * step;
    for (const double rho : {0.25, 0.31, 0.35}) {
      const Vec3 x(rho * std::cos(th), rho * std::sin(th), 0.0);
      EXPECT_NEAR(distance_to_polyline(arc, x), std::abs(rho - R * std::cos(step / 2)), 1e-12)
          << seg << " " << rho;
      EXPECT_NEAR(distance_to_polyline(arc, x), std::abs(rho - R), R * (1 - std::cos(step / 2)) + 1e-15);
    }
    // Out of plane: Pythagoras with the in-plane chord distance.
    const Vec3 x(R * std::cos(th), R * std::sin(th), 0.01);
    const double in_plane = R * (1 - std::cos(step / 2));
    EXPECT_NEAR(distance_to_polyline(arc, x), std::hypot(in_plane, 0.01), 1e-12);
  }
}

TEST(MarkerError, RmsSkipsMissingMarkersAndRefusesBadInput) {
  const std::vector<Vec3> line{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const std::vector<Vec3> markers{Vec3(0.1, 0.003, 0), Vec3(0.5, 0, -0.004), Vec3(kNan, 0, 0),
                                  Vec3(0.9, 0, 0)};
  const MarkerError e = marker_error(line, markers);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_EQ(e.used, 3u);
  ASSERT_EQ(e.distances.size(), 4u);
  EXPECT_TRUE(std::isnan(e.distances[2]));
  EXPECT_NEAR(e.rms_m, std::sqrt((0.003 * 0.003 + 0.004 * 0.004) / 3.0), 1e-15);
  EXPECT_FALSE(marker_error(line, {Vec3(kNan, 0, 0)}).ok);
  EXPECT_FALSE(marker_error(line, {}).ok);
  EXPECT_FALSE(marker_error({Vec3::Zero()}, markers).ok);
  EXPECT_FALSE(marker_error({Vec3::Zero(), Vec3(kNan, 0, 0)}, markers).ok);
}

TEST(ErrorSummary, QuantilesByLinearInterpolation) {
  std::vector<double> v{10, 3, kNan, 1, 2, 4, 5, 6, 7, 8, 9};
  const ErrorSummary s = summarise_errors(v);
  EXPECT_EQ(s.count, 10u);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.p90, 9.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(summarise_errors({4.0}).median, 4.0);
  EXPECT_DOUBLE_EQ(summarise_errors({1.0, 2.0, 7.0}).median, 2.0);
  EXPECT_EQ(summarise_errors({kNan}).count, 0u);
}

TEST(SampleRanges, ParsesInclusiveRangesAndRefusesBadText) {
  SampleRanges r;
  ASSERT_FALSE(SampleRanges::parse("", r));
  EXPECT_TRUE(r.all());
  EXPECT_TRUE(r.contains(-5));
  ASSERT_FALSE(SampleRanges::parse("0:150,302:754", r));
  EXPECT_TRUE(r.contains(0));
  EXPECT_TRUE(r.contains(150));
  EXPECT_FALSE(r.contains(151));
  EXPECT_FALSE(r.contains(301));
  EXPECT_TRUE(r.contains(754));
  EXPECT_FALSE(r.contains(755));
  for (const char* bad : {"5", "3:1", "a:b", "1:2,", ":4", "1:2:3", "1.5:3"}) {
    SampleRanges k;
    EXPECT_TRUE(SampleRanges::parse(bad, k).has_value()) << bad;
  }
}

// ---- shape-space calibration ---------------------------------------------------------------

rod::WireParams nitinol() {
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  return p;
}

/// Markers at 11 equal arc lengths of the (loaded) model wire for a.
std::vector<Vec3> markers_of(const rod::WireParams& p, const Vec6& a, const Vec3& load) {
  rod::ForwardOptions o;
  o.points = 11;
  o.stability = false;
  o.self_intersection = false;
  o.jacobian = false;
  o.frames = true;
  o.load = load;
  const rod::ForwardResult r = rod::forward(p, a, o);
  EXPECT_TRUE(r.ok) << r.error;
  return r.points;
}

/// Random wrenches of moderate bending (|â| ~ 3) around a sagging U.
std::vector<Vec6> random_wrenches(const rod::WireParams& p, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<Vec6> out;
  for (int k = 0; k < n; ++k) {
    Vec6 ah;
    ah << 0.3 * N(rng), 2.0 + 0.8 * N(rng), 1.0 * N(rng), -3.0 + 2.0 * N(rng), 2.0 * N(rng), 2.0 * N(rng);
    out.push_back(rod::denormalise(p, ah));
  }
  return out;
}

/// ∂r/∂a and ∂r/∂φ of the rod residual against central differences, through the marker
/// distance (the quantity the fit minimises: d|r_k| = r̂_kᵀ dr_k, independent of the foot's slide).
TEST(RodShapeResidual, JacobiansMatchCentralDifferences) {
  const rod::WireParams p = nitinol();
  sensing::RodShapeResidualOptions o;
  o.load = true;
  o.length = true;
  o.torsion = true;
  const Vec3 w(-0.19, 0.03, -0.02);  // N/m
  Eigen::VectorXd phi = sensing::rod_phi_for(p, o, w);
  phi(3) = 0.01;
  phi(4) = -0.1;
  const auto fn = sensing::make_rod_shape_residual(p, o);
  const Vec6 a = rod::denormalise(p, (Vec6() << 0.2, 2.1, -0.7, -2.5, 1.2, 0.8).finished());
  // Markers off the wire by a few mm, in no particular order.
  std::vector<Vec3> markers =
      markers_of(p, rod::denormalise(p, (Vec6() << 0.1, 2.3, -0.5, -2.0, 1.0, 1.0).finished()), w);
  std::swap(markers[2], markers[7]);
  const sensing::ShapeResidual r0 = fn(a, phi, markers, true);
  ASSERT_TRUE(r0.ok) << r0.error;
  ASSERT_EQ(r0.dr_da.rows(), 33);
  ASSERT_EQ(r0.dr_dphi.cols(), 5);
  auto distances = [&](const Vec6& aa, const Eigen::VectorXd& ph) {
    const auto r = fn(aa, ph, markers, false);
    EXPECT_TRUE(r.ok);
    Eigen::VectorXd d(11);
    for (int k = 0; k < 11; ++k) d(k) = r.r.segment<3>(3 * k).norm();
    return d;
  };
  const Vec6 S = rod::denormalise(p, Vec6::Ones());
  for (int i = 0; i < 6; ++i) {
    const double h = 1e-5 * S(i);
    Vec6 ap = a, am = a;
    ap(i) += h;
    am(i) -= h;
    const Eigen::VectorXd fd = (distances(ap, phi) - distances(am, phi)) / (2 * h);
    for (int k = 0; k < 11; ++k) {
      const Vec3 rk = r0.r.segment<3>(3 * k);
      const double an = rk.normalized().dot(r0.dr_da.block<3, 1>(3 * k, i));
      EXPECT_NEAR(an, fd(k), 1e-4 * std::abs(fd(k)) + 1e-3 * r0.dr_da.col(i).cwiseAbs().maxCoeff())
          << "a_" << i << " marker " << k;
    }
  }
  for (int j = 0; j < 5; ++j) {
    const double h = 1e-5;
    Eigen::VectorXd pp = phi, pm = phi;
    pp(j) += h;
    pm(j) -= h;
    const Eigen::VectorXd fd = (distances(a, pp) - distances(a, pm)) / (2 * h);
    for (int k = 0; k < 11; ++k) {
      const Vec3 rk = r0.r.segment<3>(3 * k);
      const double an = rk.normalized().dot(r0.dr_dphi.block<3, 1>(3 * k, j));
      EXPECT_NEAR(an, fd(k), 1e-3 * r0.dr_dphi.col(j).cwiseAbs().maxCoeff() + 1e-8)
          << "phi_" << j << " marker " << k;
    }
  }
}

/// Synthetic recording made with the loaded rod: a = G* w + o*, markers on the loaded wire with
/// weight w* (N/m, base wire frame). From a wrong start (gain off by up to 10 %, offset off, no
/// weight) the shape-space fit must bring the marker error to the noise and find w* and the
/// calibration (in the normalised metric on the samples).
TEST(ShapeCalibrationFit, RecoversKnownCalibrationAndWeight) {
  const rod::WireParams p = nitinol();
  const Vec3 w_true(-0.17, 0.05, -0.06);  // N/m: ρA·g ≈ 0.19 N/m, mostly along −x
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  Mat6 G = Mat6::Identity();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) G(i, j) += 0.05 * N(rng);
  const Vec6 S = rod::denormalise(p, Vec6::Ones());
  Vec6 o_true;
  for (int i = 0; i < 6; ++i) o_true(i) = 0.3 * S(i) * N(rng);
  const sensing::LinearCalibration truth(G, o_true);
  const std::vector<Vec6> as = random_wrenches(p, 45, 11);
  std::vector<sensing::ShapeCalibrationSample> samples;
  const double noise = 0.3e-3;  // m
  for (const Vec6& a : as) {
    sensing::ShapeCalibrationSample s;
    s.raw = G.lu().solve(a - o_true);
    s.markers = markers_of(p, a, w_true);
    for (auto& m : s.markers) m += noise * Vec3(N(rng), N(rng), N(rng));
    samples.push_back(s);
  }
  Mat6 G0 = G;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) G0(i, j) += 0.04 * N(rng) * (i == j ? 2.5 : 1.0);
  Vec6 o0 = o_true;
  for (int i = 0; i < 6; ++i) o0(i) += 0.15 * S(i) * N(rng);
  const sensing::LinearCalibration start(G0, o0);

  sensing::RodShapeResidualOptions ro;
  ro.load = true;
  const auto model = sensing::make_rod_shape_residual(p, ro);
  sensing::ShapeCalibrationOptions so;
  so.wrench_scale = S;
  so.max_iterations = 40;
  const auto res =
      sensing::fit_shape_calibration(samples, start, sensing::rod_phi_for(p, ro, Vec3::Zero()), model, so);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(res.used, samples.size());
  EXPECT_GT(res.initial_rms_m, 10 * noise) << "the start must be visibly wrong";
  // Noise floor: 0.3 mm per coordinate = 0.52 mm per marker in 3D, minus the normal-only part.
  EXPECT_LT(res.rms_m, 0.6e-3) << "start " << res.initial_rms_m;
  rod::WireParams fp;
  Vec3 w_fit;
  sensing::rod_model_of(p, ro, res.phi, fp, w_fit);
  EXPECT_LT((w_fit - w_true).norm(), 0.1 * w_true.norm()) << w_fit.transpose();
  double d2 = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double d = rod::distance(p, res.linear.apply(samples[k].raw), as[k]);
    d2 += d * d;
  }
  const double rms_hat = std::sqrt(d2 / static_cast<double>(samples.size()));
  EXPECT_LT(rms_hat, 0.15) << "calibrated wrenches vs truth, normalised RMS";
  double d0 = 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double d = rod::distance(p, start.apply(samples[k].raw), as[k]);
    d0 += d * d;
  }
  EXPECT_LT(rms_hat, 0.3 * std::sqrt(d0 / static_cast<double>(samples.size())));
  std::cout << "marker RMS " << 1e3 * res.initial_rms_m << " -> " << 1e3 * res.rms_m << " mm in "
            << res.iterations << " iterations; weight " << w_fit.transpose() << " N/m (true "
            << w_true.transpose() << "); normalised wrench RMS "
            << std::sqrt(d0 / static_cast<double>(samples.size())) << " -> " << rms_hat << "\n";
}

TEST(ShapeCalibrationFit, RefusesTooFewSamplesAndBadOptions) {
  const rod::WireParams p = nitinol();
  const auto model = sensing::make_rod_shape_residual(p, {});
  std::vector<sensing::ShapeCalibrationSample> few(3);
  for (auto& s : few) {
    s.raw = rod::denormalise(p, (Vec6() << 0.1, 2, 0.3, -2, 1, 1).finished());
    s.markers = markers_of(p, s.raw, Vec3::Zero());
  }
  auto r = sensing::fit_shape_calibration(few, sensing::LinearCalibration{}, Eigen::VectorXd(), model, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("need at least 7"), std::string::npos) << r.error;
  sensing::ShapeCalibrationOptions bad;
  bad.marker_scale_m = -1;
  r = sensing::fit_shape_calibration(few, sensing::LinearCalibration{}, Eigen::VectorXd(), model, bad);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.error.empty());
}

}  // namespace
}  // namespace ftwire::estimation
