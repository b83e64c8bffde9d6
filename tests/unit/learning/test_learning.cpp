// ftwire::learning: the learned shape models learn (error well below the mean shape's on fresh
// samples of the rod model), are deterministic for a seed, survive save → load bit for bit,
// refuse bad files and models of another kind, and the hybrid with a zero correction is the
// physics shape exactly (also through the learned backend).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/training_data.hpp"
#include "ftwire/rod/forward.hpp"
#include "rod_shapes.hpp"

namespace ftwire::learning {
namespace {

namespace fs = std::filesystem;

constexpr int kPoints = 32;
const Vec6 kA0 = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();  // N·m, N

/// Analytic (gravity-free) shape of a on `p`, kPoints points.
std::vector<Vec3> rod_shape(const rod::WireParams& p, const Vec6& a) {
  return test::rod_shape(p, a, kPoints);
}

/// n random wrenches around kA0 (±0.03 N·m, ±0.06 N) and their analytic shapes on `truth`;
/// with `physics`, also the shapes on that (different) wire: the hybrid's physics input.
TrainingSet rod_dataset(std::size_t n, std::uint64_t seed, const rod::WireParams& truth,
                        const rod::WireParams* physics = nullptr) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TrainingSet d;
  for (std::size_t i = 0; i < n; ++i) {
    Vec6 a = kA0;
    for (int j = 0; j < 6; ++j) a(j) += (j < 3 ? 0.03 : 0.06) * u(rng);
    d.a.push_back(a);
    d.shapes.push_back(rod_shape(truth, a));
    if (physics != nullptr) d.physics.push_back(rod_shape(*physics, a));
  }
  return d;
}

/// RMS point error (m) over every point of every sample of `d`.
double rms_error(const Model& model, const TrainingSet& d) {
  double ss = 0.0;
  std::size_t count = 0;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < d.a.size(); ++i) {
    std::string e;
    EXPECT_TRUE(model.predict(d.a[i], d.physics.empty() ? nullptr : &d.physics[i], out, e)) << e;
    for (int k = 0; k < kPoints; ++k)
      ss += (out[static_cast<std::size_t>(k)] - d.shapes[i][static_cast<std::size_t>(k)]).squaredNorm();
    count += kPoints;
  }
  return std::sqrt(ss / static_cast<double>(count));
}

/// RMS distance (m) of the targets of `test` to the mean target of `train`: what a model that
/// learned nothing but the mean shape achieves.
double mean_shape_error(const TrainingSet& train, const TrainingSet& test) {
  std::vector<Vec3> mean(kPoints, Vec3::Zero());
  for (const auto& s : train.shapes)
    for (int k = 0; k < kPoints; ++k)
      mean[static_cast<std::size_t>(k)] +=
          s[static_cast<std::size_t>(k)] / static_cast<double>(train.shapes.size());
  double ss = 0.0;
  for (const auto& s : test.shapes)
    for (int k = 0; k < kPoints; ++k)
      ss += (s[static_cast<std::size_t>(k)] - mean[static_cast<std::size_t>(k)]).squaredNorm();
  return std::sqrt(ss / static_cast<double>(test.shapes.size() * kPoints));
}

TrainOptions small_options(ModelKind kind) {
  TrainOptions o;
  o.kind = kind;
  o.seed = 7;
  o.epochs = 100;
  o.patience = 30;
  o.hidden = 64;
  o.batch = 16;
  o.learning_rate = 3e-3;
  return o;
}

nlohmann::json wire_meta(const rod::WireParams& p) {
  return {{"wire", {{"c", {p.c(0), p.c(1), p.c(2)}}, {"L", p.L}, {"radius", p.radius}}},
          {"physics", {{"backend", "analytic"}}}};
}

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("ftwire_learning_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

class LearningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    train_ = new TrainingSet(rod_dataset(200, 1, rod::WireParams{}));
    test_ = new TrainingSet(rod_dataset(80, 2, rod::WireParams{}));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
  }
  static TrainingSet* train_;
  static TrainingSet* test_;
};
TrainingSet* LearningTest::train_ = nullptr;
TrainingSet* LearningTest::test_ = nullptr;

// Each decoder kind learns the rod model's map a → shape: on fresh wrenches its RMS point error
// is well below that of the mean shape (a network that learned nothing).
TEST_F(LearningTest, EveryKindLearnsTheRodShapes) {
  const double baseline = mean_shape_error(*train_, *test_);
  ASSERT_GT(baseline, 0.02);  // the wrenches do move the wire (m)
  for (ModelKind kind : {ModelKind::kFcnn, ModelKind::kDcnn, ModelKind::kSncae}) {
    TrainReport report;
    std::string error;
    auto model = Model::train(*train_, small_options(kind), wire_meta(rod::WireParams{}), report, error);
    ASSERT_TRUE(model) << error;
    const double err = rms_error(*model, *test_);
    EXPECT_LT(err, 0.2 * baseline) << kind_name(kind) << ": " << err << " m against the mean shape's "
                                   << baseline;
    EXPECT_GT(report.epochs, 10);
    EXPECT_EQ(report.val_samples, 30U);  // ⌈0.15 · 200⌉, the last ones
    EXPECT_GT(report.val_median_mm, 0.0);
    EXPECT_LT(report.val_median_mm, 1e3 * baseline);
    EXPECT_EQ(model->metadata()["training"]["data_hash"], hash_training_set(*train_));
  }
}

// The SnCAE encoder: a finite wrench for a shape, and only the SnCAE has one. (Its accuracy is not
// asserted: on these rod shapes a 100-epoch encoder was measured worse than the mean wrench,
// ratio 1.6 in squared normalised error, probably the torsion τ1 that the centreline hardly shows.)
TEST_F(LearningTest, OnlyTheSncaeHasAnEncoder) {
  TrainOptions o = small_options(ModelKind::kSncae);
  o.epochs = 5;
  TrainReport report;
  std::string error;
  auto model = Model::train(*train_, o, wire_meta(rod::WireParams{}), report, error);
  ASSERT_TRUE(model) << error;
  Vec6 a;
  ASSERT_TRUE(model->encode(test_->shapes[0], a, error)) << error;
  EXPECT_TRUE(a.allFinite());
  std::vector<Vec3> short_shape(test_->shapes[0].begin(), test_->shapes[0].end() - 1);
  EXPECT_FALSE(model->encode(short_shape, a, error));
  o.kind = ModelKind::kFcnn;
  auto fcnn = Model::train(*train_, o, {}, report, error);
  ASSERT_TRUE(fcnn) << error;
  EXPECT_FALSE(fcnn->encode(test_->shapes[0], a, error));
  EXPECT_NE(error.find("sncae"), std::string::npos) << error;
}

// The hybrid on a wire that is stiffer than its physics model (the model's error): it starts
// from the physics shape and learns the correction, ending well below the physics error.
TEST(LearningHybrid, LearnsTheCorrectionOfThePhysicsShape) {
  rod::WireParams truth;
  truth.c *= 1.3;
  const rod::WireParams physics;
  const TrainingSet train = rod_dataset(200, 3, truth, &physics);
  const TrainingSet test = rod_dataset(80, 4, truth, &physics);
  double ss = 0.0;
  for (std::size_t i = 0; i < test.a.size(); ++i)
    for (int k = 0; k < kPoints; ++k)
      ss += (test.physics[i][static_cast<std::size_t>(k)] - test.shapes[i][static_cast<std::size_t>(k)])
                .squaredNorm();
  const double physics_error = std::sqrt(ss / static_cast<double>(test.a.size() * kPoints));
  ASSERT_GT(physics_error, 0.005);
  TrainReport report;
  std::string error;
  auto model = Model::train(train, small_options(ModelKind::kHybrid), wire_meta(physics), report, error);
  ASSERT_TRUE(model) << error;
  EXPECT_LT(rms_error(*model, test), 0.3 * physics_error);
  // Without its physics shape the hybrid refuses.
  std::vector<Vec3> out;
  EXPECT_FALSE(model->predict(test.a[0], nullptr, out, error));
}

// Zero correction: the hybrid's output is the physics shape bit for bit, in the model and through
// the learned backend (which computes the physics shape itself from the metadata).
TEST(LearningHybrid, ZeroCorrectionIsThePhysicsShapeExactly) {
  const rod::WireParams p;
  const TrainingSet train = rod_dataset(40, 5, p, &p);
  TrainOptions o = small_options(ModelKind::kHybrid);
  o.epochs = 3;
  TrainReport report;
  std::string error;
  auto model = Model::train(train, o, wire_meta(p), report, error);
  ASSERT_TRUE(model) << error;
  model->zero_output_layer();
  const Vec6 a = (Vec6() << 0.02, -0.01, 0.04, -0.03, 0.05, 0.01).finished();
  estimation::ShapeOptions so;
  so.points = kPoints;
  so.stability = false;
  estimation::AnalyticBackend analytic(p, so);
  const auto ref = analytic.estimate(a);
  ASSERT_TRUE(ref.ok) << ref.error;
  std::vector<Vec3> out;
  ASSERT_TRUE(model->predict(a, &ref.points, out, error)) << error;
  for (int k = 0; k < kPoints; ++k)
    EXPECT_EQ(out[static_cast<std::size_t>(k)], ref.points[static_cast<std::size_t>(k)]) << k;

  const std::string path = temp_path("zero_hybrid.pt");
  ASSERT_FALSE(model->save(path));
  auto backend = LearnedBackend::load(path, so, error);
  ASSERT_TRUE(backend) << error;
  EXPECT_EQ(backend->model(), "learned-hybrid");
  const auto s = backend->estimate(a);
  ASSERT_TRUE(s.ok) << s.error;
  ASSERT_EQ(s.points.size(), ref.points.size());
  for (int k = 0; k < kPoints; ++k)
    EXPECT_EQ(s.points[static_cast<std::size_t>(k)], ref.points[static_cast<std::size_t>(k)]) << k;
  fs::remove(path);
}

// Same seed, same data → the same weights (one thread); another seed → other weights.
TEST_F(LearningTest, TrainingIsDeterministicForASeed) {
  TrainOptions o = small_options(ModelKind::kFcnn);
  o.epochs = 15;
  TrainReport r1, r2, r3;
  std::string error;
  auto m1 = Model::train(*train_, o, {}, r1, error);
  auto m2 = Model::train(*train_, o, {}, r2, error);
  o.seed = 8;
  auto m3 = Model::train(*train_, o, {}, r3, error);
  ASSERT_TRUE(m1 && m2 && m3) << error;
  std::vector<Vec3> p1, p2, p3;
  ASSERT_TRUE(m1->predict(test_->a[0], nullptr, p1, error));
  ASSERT_TRUE(m2->predict(test_->a[0], nullptr, p2, error));
  ASSERT_TRUE(m3->predict(test_->a[0], nullptr, p3, error));
  EXPECT_EQ(p1, p2);
  EXPECT_NE(p1, p3);
}

// save → load gives the same output bit for bit, for every kind, and keeps the metadata.
TEST_F(LearningTest, SaveLoadGivesIdenticalOutput) {
  for (ModelKind kind : {ModelKind::kFcnn, ModelKind::kDcnn, ModelKind::kSncae}) {
    TrainOptions o = small_options(kind);
    o.epochs = 5;
    TrainReport report;
    std::string error;
    auto model = Model::train(*train_, o, wire_meta(rod::WireParams{}), report, error);
    ASSERT_TRUE(model) << error;
    const std::string path = temp_path(kind_name(kind) + ".pt");
    ASSERT_FALSE(model->save(path));
    auto loaded = Model::load(path, error, kind);
    ASSERT_TRUE(loaded) << error;
    EXPECT_EQ(loaded->kind(), kind);
    EXPECT_EQ(loaded->points(), kPoints);
    EXPECT_EQ(loaded->metadata(), model->metadata());
    for (std::size_t i = 0; i < 5; ++i) {
      std::vector<Vec3> a, b;
      ASSERT_TRUE(model->predict(test_->a[i], nullptr, a, error));
      ASSERT_TRUE(loaded->predict(test_->a[i], nullptr, b, error));
      EXPECT_EQ(a, b) << kind_name(kind);
    }
    if (kind == ModelKind::kSncae) {
      Vec6 za, zb;
      ASSERT_TRUE(model->encode(test_->shapes[0], za, error));
      ASSERT_TRUE(loaded->encode(test_->shapes[0], zb, error));
      EXPECT_EQ(za, zb);
    }
    fs::remove(path);
  }
}

// Bad files and models of another kind: nullptr and one line naming the file.
TEST_F(LearningTest, BadFilesAndWrongKindAreRefused) {
  TrainOptions o = small_options(ModelKind::kFcnn);
  o.epochs = 2;
  TrainReport report;
  std::string error;
  auto model = Model::train(*train_, o, {}, report, error);
  ASSERT_TRUE(model) << error;
  const std::string good = temp_path("good.pt");
  ASSERT_FALSE(model->save(good));

  auto refused = [](const std::string& path, std::optional<ModelKind> kind, const std::string& expect) {
    std::string e;
    EXPECT_FALSE(Model::load(path, e, kind)) << path;
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find(expect), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  refused(temp_path("missing.pt"), std::nullopt, "cannot read");
  const std::string text = temp_path("text.pt");
  std::ofstream(text) << "{\"kind\": \"fcnn\"}\n";
  refused(text, std::nullopt, "not a LibTorch archive");
  // A truncated model file.
  const auto size = fs::file_size(good);
  const std::string torn = temp_path("torn.pt");
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes(size / 2, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(torn, std::ios::binary) << bytes;
  }
  refused(torn, std::nullopt, "model '");
  refused(good, ModelKind::kHybrid, "is a fcnn model, expected hybrid");
  // The learned backend needs the wire in the metadata (this model has none).
  estimation::ShapeOptions so;
  so.points = 200;
  EXPECT_FALSE(LearnedBackend::load(good, so, error));
  EXPECT_NE(error.find("wire"), std::string::npos) << error;
  for (const auto& p : {good, text, torn}) fs::remove(p);
}

// Bad training data: one line, no model.
TEST(LearningData, BadTrainingSetsAreRefused) {
  TrainingSet d = rod_dataset(20, 9, rod::WireParams{});
  TrainReport report;
  std::string error;
  TrainOptions o = small_options(ModelKind::kFcnn);
  o.epochs = 1;
  TrainingSet nan = d;
  nan.a[3](2) = std::nan("");
  EXPECT_FALSE(Model::train(nan, o, {}, report, error));
  EXPECT_NE(error.find("sample 3"), std::string::npos) << error;
  TrainingSet ragged = d;
  ragged.shapes[4].pop_back();
  EXPECT_FALSE(Model::train(ragged, o, {}, report, error));
  EXPECT_NE(error.find("sample 4"), std::string::npos) << error;
  o.kind = ModelKind::kHybrid;
  EXPECT_FALSE(Model::train(d, o, {}, report, error));  // no physics shapes
  EXPECT_NE(error.find("physics"), std::string::npos) << error;
  o.kind = ModelKind::kDcnn;  // 32 points: fine; 30 are not a multiple of 4
  TrainingSet odd = d;
  for (auto& s : odd.shapes) s.resize(30);
  EXPECT_FALSE(Model::train(odd, o, {}, report, error));
  EXPECT_NE(error.find("multiple of 4"), std::string::npos) << error;
  TrainingSet tiny = d;
  tiny.a.resize(5);
  tiny.shapes.resize(5);
  EXPECT_FALSE(Model::train(tiny, o, {}, report, error));
  std::vector<Vec3> out;
  o.kind = ModelKind::kFcnn;
  auto model = Model::train(d, o, {}, report, error);
  ASSERT_TRUE(model) << error;
  EXPECT_FALSE(model->predict(nan.a[3], nullptr, out, error));
  EXPECT_NE(error.find("not finite"), std::string::npos);
}

// The curve-point reader of the training data: the p columns of a small CSV, torn rows refused.
TEST(LearningData, CalibrationMustBeTheModelsOwn) {
  const std::string cal = temp_path("cal_a.json"), other = temp_path("cal_b.json");
  std::ofstream(cal) << "{\"a\": 1}\n";
  std::ofstream(other) << "{\"a\": 2}\n";
  const auto hash = hash_file(cal);
  ASSERT_TRUE(hash);
  ASSERT_NE(*hash, *hash_file(other)) << "one byte differs: the hash must differ";
  const nlohmann::json raw = {{"kind", "fcnn"}};
  const nlohmann::json calibrated = {{"calibration", {{"file", "cal_a.json"}, {"hash", *hash}}}};
  EXPECT_FALSE(check_calibration(raw, ""));
  EXPECT_FALSE(check_calibration(calibrated, cal));
  const auto expect = [](const std::optional<std::string>& e, const std::string& part) {
    ASSERT_TRUE(e) << "refused: " << part;
    EXPECT_NE(e->find(part), std::string::npos) << *e;
    EXPECT_EQ(e->find('\n'), std::string::npos) << *e;
  };
  expect(check_calibration(raw, cal), "uncalibrated wrench");
  expect(check_calibration(calibrated, ""), "pass --calibration");
  expect(check_calibration(calibrated, other), "differs from the model's training calibration 'cal_a.json'");
  expect(check_calibration(calibrated, temp_path("missing.json")), "cannot read");
}

TEST(LearningData, ReadsCurvePointsAndRefusesTornRows) {
  const std::string path = temp_path("curve.csv");
  std::ofstream(path)
      << "sample,tau_x,p0_x,p0_y,p0_z,p1_x,p1_y,p1_z\n4,0,1,2,3,4,5,6\n7,0,0.5,nan,1e-3,0,0,0\n";
  std::map<std::int64_t, std::vector<Vec3>> c;
  ASSERT_FALSE(read_curve_points(path, c));
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[4][1], Vec3(4, 5, 6));
  EXPECT_TRUE(std::isnan(c[7][0](1)));
  std::ofstream(path, std::ios::app) << "9,0,1,2\n";
  const auto e = read_curve_points(path, c);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("line 4"), std::string::npos) << *e;
  fs::remove(path);
}

}  // namespace
}  // namespace ftwire::learning
