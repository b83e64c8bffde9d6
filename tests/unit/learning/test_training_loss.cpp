// ftwire::learning, the marker training loss (training_loss.hpp): on random polylines and
// markers its value is the closed-form point-to-polyline distance (computed here independently,
// and by the metric of `ftwire estimate`), its gradient matches central finite differences, bad
// loss names and unusable combinations are one-line errors, and a hybrid trained on markers only
// (targets that carry no correction) learns the correction at the markers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/training_loss.hpp"
#include "ftwire/rod/forward.hpp"
#include "rod_shapes.hpp"

namespace ftwire::learning {
namespace {

/// Squared distance (m²) from x to the segment [a, b], closed form: the projection parameter
/// clamped to [0, 1] (a zero-length segment is its node).
double segment_distance2(const Vec3& a, const Vec3& b, const Vec3& x) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((x - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (x - (a + t * d)).squaredNorm();
}

/// Mean over the finite markers of the squared distance (m²) to the closest segment.
double closed_form_loss(const std::vector<Vec3>& nodes, const std::vector<Vec3>& markers) {
  double sum = 0.0;
  int used = 0;
  for (const auto& x : markers) {
    if (!x.allFinite()) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s + 1 < nodes.size(); ++s)
      best = std::min(best, segment_distance2(nodes[s], nodes[s + 1], x));
    sum += best;
    ++used;
  }
  return sum / used;
}

/// The same without the clamp (distance to the segments' lines): what a loss that forgot the
/// clamp computes. Used to check that the cases below do exercise the clamp.
double unclamped_loss(const std::vector<Vec3>& nodes, const std::vector<Vec3>& markers) {
  double sum = 0.0;
  int used = 0;
  for (const auto& x : markers) {
    if (!x.allFinite()) continue;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s + 1 < nodes.size(); ++s) {
      const Vec3 d = nodes[s + 1] - nodes[s];
      const double dd = d.squaredNorm();
      const double t = dd > 0.0 ? (x - nodes[s]).dot(d) / dd : 0.0;
      best = std::min(best, (x - (nodes[s] + t * d)).squaredNorm());
    }
    sum += best;
    ++used;
  }
  return sum / used;
}

/// A random polyline (a walk of 4–12 steps of 2–10 cm; node 2 repeated as node 3: a zero-length
/// segment) and 11 markers: near the polyline, beyond both ends (where the clamp acts), far off,
/// and one missing.
void random_case(std::mt19937_64& rng, std::vector<Vec3>& nodes, std::vector<Vec3>& markers) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> steps(4, 12);
  auto rand3 = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  nodes.assign(1, 0.1 * rand3());
  const int n = steps(rng);
  for (int i = 0; i < n; ++i) nodes.push_back(nodes.back() + (0.06 + 0.04 * u(rng)) * rand3().normalized());
  const Vec3 repeated = nodes[2];
  nodes.insert(nodes.begin() + 2, repeated);
  markers.clear();
  std::uniform_int_distribution<std::size_t> node(0, nodes.size() - 1);
  for (int i = 0; i < 7; ++i) markers.push_back(nodes[node(rng)] + 0.03 * rand3());
  markers.push_back(nodes.front() + 1.5 * (nodes.front() - nodes[1]) + 0.01 * rand3());
  markers.push_back(nodes.back() + 2.0 * (nodes.back() - nodes[nodes.size() - 2]) + 0.01 * rand3());
  markers.push_back(0.3 * rand3());
  markers.push_back(Vec3(std::nan(""), 0.0, 0.0));
}

// The value equals the closed-form distance and the metric of `ftwire estimate`, on 20 random
// cases in which a loss without the clamp would be off.
TEST(LearningLoss, MarkerLossIsTheClosedFormPolylineDistance) {
  std::mt19937_64 rng(11);
  int clamp_matters = 0;
  for (int c = 0; c < 20; ++c) {
    std::vector<Vec3> nodes, markers;
    random_case(rng, nodes, markers);
    std::string error;
    const auto loss = marker_loss(nodes, markers, nullptr, error);
    ASSERT_TRUE(loss) << error;
    const double expected = closed_form_loss(nodes, markers);
    EXPECT_NEAR(*loss, expected, 1e-12 * expected + 1e-18) << "case " << c;
    const auto metric = estimation::marker_error(nodes, markers);
    ASSERT_TRUE(metric.ok) << metric.error;
    EXPECT_EQ(metric.used, markers.size() - 1);
    EXPECT_NEAR(*loss, metric.rms_m * metric.rms_m, 1e-12 * expected + 1e-18) << "case " << c;
    if (expected - unclamped_loss(nodes, markers) > 1e-3 * expected) ++clamp_matters;
  }
  EXPECT_GE(clamp_matters, 15);  // the clamp changes the value in (almost) every case
}

// The gradient of the loss in the nodes (what training back-propagates) equals central finite
// differences of the closed-form value, node by node and coordinate by coordinate. The two
// coincident nodes 2 and 3 are moved together: the distance to a zero-length segment is not
// differentiable in one end alone (moving one end opens the segment in that direction), but it
// is in both, and the sum of their gradients must match.
TEST(LearningLoss, MarkerLossGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(12);
  for (int c = 0; c < 10; ++c) {
    std::vector<Vec3> nodes, markers;
    random_case(rng, nodes, markers);
    std::string error;
    std::vector<Vec3> grad;
    ASSERT_TRUE(marker_loss(nodes, markers, &grad, error)) << error;
    ASSERT_EQ(grad.size(), nodes.size());
    const double h = 1e-7;  // m
    double scale = 0.0;
    for (const auto& g : grad) scale = std::max(scale, g.norm());
    ASSERT_GT(scale, 1e-4);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (i == 3) continue;  // moved with node 2
      for (int d = 0; d < 3; ++d) {
        std::vector<Vec3> plus = nodes, minus = nodes;
        plus[i](d) += h;
        minus[i](d) -= h;
        if (i == 2) {
          plus[3](d) += h;
          minus[3](d) -= h;
        }
        const double fd = (closed_form_loss(plus, markers) - closed_form_loss(minus, markers)) / (2.0 * h);
        const double g = i == 2 ? grad[2](d) + grad[3](d) : grad[i](d);
        EXPECT_NEAR(g, fd, 1e-6 * scale) << "case " << c << " node " << i << " axis " << d;
      }
    }
  }
}

// Bad names and unusable inputs: one line each.
TEST(LearningLoss, BadLossNamesAndInputsAreOneLineErrors) {
  LossKind k = LossKind::kPoints;
  ASSERT_FALSE(parse_loss("markers", k));
  EXPECT_EQ(k, LossKind::kMarkers);
  ASSERT_FALSE(parse_loss("points", k));
  EXPECT_EQ(k, LossKind::kPoints);
  for (const std::string bad : {"marker", "Markers", "", "points\nmarkers"}) {
    const auto e = parse_loss(bad, k);
    ASSERT_TRUE(e) << bad;
    EXPECT_EQ(e->find('\n'), std::string::npos) << *e;
    EXPECT_NE(e->find("expected: points, markers"), std::string::npos) << *e;
  }
  EXPECT_EQ(*parse_loss("marker", k), "unknown loss 'marker' (expected: points, markers)");
  std::string error;
  EXPECT_FALSE(marker_loss({Vec3::Zero()}, {Vec3::Ones()}, nullptr, error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_FALSE(marker_loss({Vec3::Zero(), Vec3::UnitX()}, {Vec3::Constant(std::nan(""))}, nullptr, error));
  EXPECT_NE(error.find("no finite marker"), std::string::npos) << error;
}

constexpr int kPoints = 32;
constexpr int kMarkers = 11;

using test::rod_shape;

/// n random wrenches; physics shapes on the nominal wire, markers (11, one of them missing in
/// every 5th sample) on a 30 % stiffer one, and as targets the physics shapes themselves: the
/// curve points hold no correction, only the markers do.
TrainingSet marker_dataset(std::size_t n, std::uint64_t seed) {
  rod::WireParams truth;
  truth.c *= 1.3;
  const rod::WireParams physics;
  const Vec6 a0 = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();  // N·m, N
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TrainingSet d;
  for (std::size_t i = 0; i < n; ++i) {
    Vec6 a = a0;
    for (int j = 0; j < 6; ++j) a(j) += (j < 3 ? 0.03 : 0.06) * u(rng);
    d.a.push_back(a);
    d.physics.push_back(rod_shape(physics, a, kPoints));
    d.shapes.push_back(d.physics.back());
    d.markers.push_back(rod_shape(truth, a, kMarkers));
    if (i % 5 == 0) d.markers.back()[4] = Vec3::Constant(std::nan(""));
  }
  return d;
}

/// Median over the samples of the marker RMS (m) of the model's shapes.
double median_marker_rms(const Model& model, const TrainingSet& d) {
  std::vector<double> rms;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < d.a.size(); ++i) {
    std::string e;
    EXPECT_TRUE(model.predict(d.a[i], &d.physics[i], out, e)) << e;
    rms.push_back(estimation::marker_error(out, d.markers[i]).rms_m);
  }
  std::nth_element(rms.begin(), rms.begin() + static_cast<std::ptrdiff_t>(rms.size() / 2), rms.end());
  return rms[rms.size() / 2];
}

// Trained on the markers, the hybrid learns the stiffer wire's correction although the curve
// points are the physics shapes (a points-loss hybrid learns nothing from them); the loss kind
// is in the metadata, and its validation metric is the marker RMS.
TEST(LearningLoss, HybridLearnsTheCorrectionFromTheMarkers) {
  const TrainingSet train = marker_dataset(200, 21);
  const TrainingSet test = marker_dataset(60, 22);
  TrainOptions o;
  o.kind = ModelKind::kHybrid;
  o.seed = 7;
  o.epochs = 100;
  o.patience = 30;
  o.hidden = 64;
  o.batch = 16;
  o.learning_rate = 3e-3;
  o.loss = LossKind::kMarkers;
  TrainReport report;
  std::string error;
  std::vector<double> physics_rms;
  for (std::size_t i = 0; i < test.a.size(); ++i)
    physics_rms.push_back(estimation::marker_error(test.physics[i], test.markers[i]).rms_m);
  std::sort(physics_rms.begin(), physics_rms.end());
  const double physics_median = physics_rms[physics_rms.size() / 2];
  ASSERT_GT(physics_median, 0.005);  // m
  auto model = Model::train(train, o, {}, report, error);
  ASSERT_TRUE(model) << error;
  EXPECT_LT(median_marker_rms(*model, test), 0.3 * physics_median);
  EXPECT_EQ(model->metadata()["training"]["loss"], "markers");
  // The early-stopping metric (LibTorch, float) is the reported one (estimation::marker_error).
  EXPECT_NEAR(report.val_median_mm, model->metadata()["training"]["val_loss"].get<double>(), 1e-2);
  o.loss = LossKind::kPoints;
  o.epochs = 3;
  auto points = Model::train(train, o, {}, report, error);
  ASSERT_TRUE(points) << error;
  EXPECT_EQ(points->metadata()["training"]["loss"], "points");

  // Unusable combinations: one line, no model.
  o.loss = LossKind::kMarkers;
  o.kind = ModelKind::kSncae;
  EXPECT_FALSE(Model::train(train, o, {}, report, error));
  EXPECT_NE(error.find("sncae"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  o.kind = ModelKind::kFcnn;
  TrainingSet no_markers = train;
  no_markers.markers.clear();
  EXPECT_FALSE(Model::train(no_markers, o, {}, report, error));
  EXPECT_NE(error.find("no markers"), std::string::npos) << error;
  TrainingSet ragged = train;
  ragged.markers[3].pop_back();
  EXPECT_FALSE(Model::train(ragged, o, {}, report, error));
  EXPECT_NE(error.find("sample 3"), std::string::npos) << error;
  o.correction_penalty = -1.0;
  EXPECT_FALSE(Model::train(train, o, {}, report, error));
  EXPECT_NE(error.find("correction penalty"), std::string::npos) << error;
}

}  // namespace
}  // namespace ftwire::learning
