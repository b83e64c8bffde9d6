// ftwire::learning, Λ (a → gripper pose b): the Gram–Schmidt map of the 6-D rotation is a proper
// rotation and recovers a rotation from its first two columns; a lambda model trained on the rod
// model's tip poses learns them (position and rotation errors well below their spread on fresh
// wrenches), survives save → load bit for bit, and lambda and shape models refuse each other's
// place with one line; the pose columns of a recording are read, and their absence is one line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/rotation_6d.hpp"
#include "ftwire/learning/training_data.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::learning {
namespace {

namespace fs = std::filesystem;
using geometry::Mat3;
using geometry::Pose;

const Vec6 kA0 = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();  // N·m, N

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("ftwire_lambda_" + std::to_string(::getpid()) + "_" + name)).string();
}

/// A uniformly random rotation (normalised Gaussian quaternion).
Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

/// n random wrenches around kA0 (±0.03 N·m, ±0.06 N) and the analytic (gravity-free) tip pose of
/// each on the default wire: the map Λ = tip ∘ forward a model should learn.
TrainingSet tip_dataset(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  TrainingSet d;
  for (std::size_t i = 0; i < n; ++i) {
    Vec6 a = kA0;
    for (int j = 0; j < 6; ++j) a(j) += (j < 3 ? 0.03 : 0.06) * u(rng);
    const auto r = rod::forward(rod::WireParams{}, a, fo);
    EXPECT_TRUE(r.ok) << r.error;
    d.a.push_back(a);
    d.poses.push_back(r.tip);
  }
  return d;
}

TrainOptions lambda_options() {
  TrainOptions o;
  o.kind = ModelKind::kLambda;
  o.seed = 7;
  o.epochs = 150;
  o.patience = 40;
  o.hidden = 64;
  o.batch = 16;
  o.learning_rate = 3e-3;
  return o;
}

/// Median position error (m) and rotation error (degrees) of `model` on `d`.
std::pair<double, double> median_errors(const Model& model, const TrainingSet& d) {
  std::vector<double> pos, rot;
  for (std::size_t i = 0; i < d.a.size(); ++i) {
    Pose b;
    std::string e;
    EXPECT_TRUE(model.pose(d.a[i], b, e)) << e;
    pos.push_back((b.translation() - d.poses[i].translation()).norm());
    rot.push_back(rotation_angle_deg(b.linear(), d.poses[i].linear()));
  }
  return {estimation::summarise_errors(pos).median, estimation::summarise_errors(rot).median};
}

// Random (c1, c2): RᵀR = I and det R = +1; r1 is c1's direction and r2 lies in the plane of c1,
// c2 on c2's side (the Gram–Schmidt construction); degenerate inputs give nothing.
TEST(GramSchmidt, GivesAProperRotationForRandomInputs) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double s1 = std::exp(3.0 * n(rng)), s2 = std::exp(3.0 * n(rng));  // any scale
    const Vec3 c1 = s1 * Vec3(n(rng), n(rng), n(rng)), c2 = s2 * Vec3(n(rng), n(rng), n(rng));
    const auto r = rotation_from_6d(c1, c2);
    ASSERT_TRUE(r) << k;
    EXPECT_LT(((*r).transpose() * *r - Mat3::Identity()).norm(), 1e-12) << k;
    EXPECT_NEAR((*r).determinant(), 1.0, 1e-12) << k;
    EXPECT_LT(((*r).col(0) - c1.normalized()).norm(), 1e-12) << k;
    EXPECT_NEAR((*r).col(2).dot(c2), 0.0, 1e-12 * c2.norm()) << k;  // r2 in span(c1, c2)
    EXPECT_GT((*r).col(1).dot(c2), 0.0) << k;
  }
  EXPECT_FALSE(rotation_from_6d(Vec3::Zero(), Vec3::UnitY()));
  EXPECT_FALSE(rotation_from_6d(Vec3::UnitX(), 2.0 * Vec3::UnitX()));
  EXPECT_FALSE(rotation_from_6d(Vec3(std::nan(""), 0, 0), Vec3::UnitY()));
}

// Every rotation is the image of its own first two columns (rotation_to_6d), and of any pair
// that spans the same half-plane: c1 scaled, c2 scaled and sheared along c1.
TEST(GramSchmidt, RecoversARotationFromItsFirstTwoColumns) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 1000; ++k) {
    const Mat3 r = random_rotation(rng);
    const Vec6 six = rotation_to_6d(r);
    const auto back = rotation_from_6d(six.head<3>(), six.tail<3>());
    ASSERT_TRUE(back) << k;
    EXPECT_LT((*back - r).norm(), 1e-12) << k;
    const auto sheared = rotation_from_6d(3.7 * r.col(0), 0.2 * r.col(1) - 5.0 * r.col(0));
    ASSERT_TRUE(sheared) << k;
    EXPECT_LT((*sheared - r).norm(), 1e-12) << k;
  }
}

// The geodesic angle: θ for a rotation by θ about any axis, small and large.
TEST(GramSchmidt, RotationAngleIsTheGeodesicAngle) {
  std::mt19937_64 rng(13);
  for (double deg : {0.0, 1e-4, 0.5, 30.0, 120.0, 179.9}) {
    const Mat3 a = random_rotation(rng);
    const Vec3 axis = Vec3::Random().normalized();
    const Mat3 b = a * Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix();
    EXPECT_NEAR(rotation_angle_deg(a, b), deg, 1e-9 * std::max(1.0, deg)) << deg;
  }
}

class LambdaTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    train_ = new TrainingSet(tip_dataset(300, 21));
    test_ = new TrainingSet(tip_dataset(100, 22));
    TrainReport report;
    std::string error;
    model_ = Model::train(*train_, lambda_options(), {}, report, error).release();
    ASSERT_NE(model_, nullptr) << error;
    report_ = new TrainReport(report);
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
    delete model_;
    delete report_;
  }
  static TrainingSet* train_;
  static TrainingSet* test_;
  static Model* model_;
  static TrainReport* report_;
};
TrainingSet* LambdaTest::train_ = nullptr;
TrainingSet* LambdaTest::test_ = nullptr;
Model* LambdaTest::model_ = nullptr;
TrainReport* LambdaTest::report_ = nullptr;

// On fresh wrenches the learned tip pose is well inside the spread of the poses: median position
// error < 0.25 × the RMS distance of the tip positions to their mean, median rotation error
// < 0.25 × the median angle of the tip rotations to their mean rotation.
TEST_F(LambdaTest, LearnsTheRodTipPose) {
  ASSERT_NE(model_, nullptr);
  Vec3 mean = Vec3::Zero();
  Vec6 six = Vec6::Zero();
  for (const auto& b : test_->poses) {
    mean += b.translation() / static_cast<double>(test_->poses.size());
    six += rotation_to_6d(b.linear()) / static_cast<double>(test_->poses.size());
  }
  const auto r_mean = rotation_from_6d(six.head<3>(), six.tail<3>());
  ASSERT_TRUE(r_mean);
  double ss = 0.0;
  std::vector<double> spread_deg;
  for (const auto& b : test_->poses) {
    ss += (b.translation() - mean).squaredNorm();
    spread_deg.push_back(rotation_angle_deg(*r_mean, b.linear()));
  }
  const double pos_spread = std::sqrt(ss / static_cast<double>(test_->poses.size()));  // m
  const double rot_spread = estimation::summarise_errors(spread_deg).median;           // deg
  ASSERT_GT(pos_spread, 0.02);  // the wrenches do move the tip
  ASSERT_GT(rot_spread, 5.0);
  const auto [pos, rot] = median_errors(*model_, *test_);
  EXPECT_LT(pos, 0.25 * pos_spread) << pos << " m against a spread of " << pos_spread;
  EXPECT_LT(rot, 0.25 * rot_spread) << rot << " deg against a spread of " << rot_spread;
  EXPECT_GT(report_->epochs, 10);
  EXPECT_EQ(report_->val_samples, 45U);  // ⌈0.15 · 300⌉
  EXPECT_GT(report_->val_median_mm, 0.0);
  EXPECT_LT(report_->val_median_mm, 1e3 * 0.25 * pos_spread);
  EXPECT_GT(report_->val_median_deg, 0.0);
  EXPECT_LT(report_->val_median_deg, 0.25 * rot_spread);
  EXPECT_EQ(model_->kind(), ModelKind::kLambda);
  EXPECT_EQ(model_->metadata()["kind"], "lambda");
  EXPECT_EQ(model_->metadata()["training"]["data_hash"], hash_training_set(*train_));
  // Every output is a proper rotation.
  Pose b;
  std::string e;
  ASSERT_TRUE(model_->pose(test_->a[0], b, e)) << e;
  EXPECT_LT((b.linear().transpose() * b.linear() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(b.linear().determinant(), 1.0, 1e-12);
}

// save → load: the same pose bit for bit, the same metadata.
TEST_F(LambdaTest, SaveLoadGivesIdenticalPose) {
  ASSERT_NE(model_, nullptr);
  const std::string path = temp_path("lambda.pt");
  ASSERT_FALSE(model_->save(path));
  std::string error;
  auto loaded = Model::load(path, error, ModelKind::kLambda);
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(loaded->kind(), ModelKind::kLambda);
  EXPECT_EQ(loaded->points(), 0);
  EXPECT_EQ(loaded->metadata(), model_->metadata());
  for (std::size_t i = 0; i < 5; ++i) {
    Pose a, b;
    ASSERT_TRUE(model_->pose(test_->a[i], a, error)) << error;
    ASSERT_TRUE(loaded->pose(test_->a[i], b, error)) << error;
    EXPECT_EQ(a.matrix(), b.matrix()) << i;
  }
  fs::remove(path);
}

// A lambda file where a shape model is expected, and a shape model where a lambda is: one line.
TEST_F(LambdaTest, WrongKindsAreRefusedWithOneLine) {
  ASSERT_NE(model_, nullptr);
  auto one_line = [](const std::string& e, const std::string& expect) {
    EXPECT_NE(e.find(expect), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  const std::string lambda_file = temp_path("wrong_lambda.pt");
  ASSERT_FALSE(model_->save(lambda_file));
  std::string error;
  EXPECT_FALSE(Model::load(lambda_file, error, ModelKind::kFcnn));
  one_line(error, "is a lambda model, expected fcnn");
  estimation::ShapeOptions so;
  so.points = 50;
  EXPECT_FALSE(LearnedBackend::load(lambda_file, so, error));
  one_line(error, "lambda model");
  std::vector<Vec3> pts;
  EXPECT_FALSE(model_->predict(test_->a[0], nullptr, pts, error));
  one_line(error, "lambda");
  Vec6 a;
  EXPECT_FALSE(model_->encode(std::vector<Vec3>(32, Vec3::Zero()), a, error));

  // A shape model (fcnn) where a lambda is expected.
  TrainingSet shapes;
  for (std::size_t i = 0; i < 20; ++i) {
    shapes.a.push_back(train_->a[i]);
    shapes.shapes.emplace_back(8, train_->poses[i].translation());
  }
  TrainOptions o;
  o.epochs = 1;
  TrainReport report;
  auto fcnn = Model::train(shapes, o, {}, report, error);
  ASSERT_TRUE(fcnn) << error;
  const std::string fcnn_file = temp_path("wrong_fcnn.pt");
  ASSERT_FALSE(fcnn->save(fcnn_file));
  EXPECT_FALSE(Model::load(fcnn_file, error, ModelKind::kLambda));
  one_line(error, "is a fcnn model, expected lambda");
  Pose b;
  EXPECT_FALSE(fcnn->pose(test_->a[0], b, error));
  one_line(error, "only a lambda model");
  // Training lambda on shapes alone (no poses): one line.
  o.kind = ModelKind::kLambda;
  EXPECT_FALSE(Model::train(shapes, o, {}, report, error));
  one_line(error, "gripper pose");
  fs::remove(lambda_file);
  fs::remove(fcnn_file);
}

// The pose columns of a recording (quaternion w, x, y, z normalised); a file without them (the
// shared/data layout) is one line naming the missing column.
TEST(LambdaData, ReadsPoseColumnsAndRefusesAFileWithout) {
  const std::string path = temp_path("poses.csv");
  const double h = std::sqrt(0.5);
  std::ofstream(path) << "sample,tau_x,b_x,b_y,b_z,b_qw,b_qx,b_qy,b_qz\n"
                      << "3,0,0.1,0.2,0.3,1,0,0,0\n"
                      << "5,0,0.4,0.5,0.6," << 1.2 * h << ",0,0," << 1.2 * h << "\n"  // norm 1.2
                      << "7,0,0,0,0,3,0,0,0\n"  // norm 3: not a unit quaternion
                      << "6,0,nan,0,0,1,0,0,0\n";
  std::map<std::int64_t, Pose> poses;
  ASSERT_FALSE(read_gripper_poses(path, "b", poses));
  ASSERT_EQ(poses.size(), 4U);
  EXPECT_EQ(poses[3].translation(), Vec3(0.1, 0.2, 0.3));
  EXPECT_LT((poses[3].linear() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_LT((poses[5].linear() - Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix()).norm(),
            1e-12);
  EXPECT_FALSE(poses[6].matrix().allFinite());
  EXPECT_FALSE(poses[7].matrix().allFinite());
  const auto missing = read_gripper_poses(path, "true_b", poses);
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->find("'true_b_x'"), std::string::npos) << *missing;
  EXPECT_EQ(missing->find('\n'), std::string::npos) << *missing;
  std::ofstream(path) << "sample,tau_x,p0_x,p0_y,p0_z\n0,0,1,2,3\n";
  TrainingSet d;
  TrainingSetInfo info;
  const auto e = build_pose_training_set(path, estimation::SampleRanges{}, nullptr, "b", d, info);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("cannot train lambda"), std::string::npos) << *e;
  EXPECT_EQ(e->find('\n'), std::string::npos) << *e;
  fs::remove(path);
}

}  // namespace
}  // namespace ftwire::learning
