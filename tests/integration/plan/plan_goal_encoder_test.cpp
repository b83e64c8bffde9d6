/// ftwire-plan with `goal_encoder:` in its own process over real DDS: a small SnCAE is trained
/// here on analytic shapes of the planner's wire (the open scene's), its encoder error measured on
/// held-out shapes, and a GOAL_SHAPE request with the analytic shape of the scene's (stable) goal
/// must be planned to the encoder's wrench: the last waypoint is this process's encoding of the
/// same shape (same file, same resampling), within the encoder's own error of the true goal in
/// the normalised metric, and its shape within the encoder's own shape error of the goal shape.
/// A goal whose decoded shape hits an obstacle is refused before planning; a missing file, a
/// model of another kind and (without LibTorch) the key at all exit 2 with one line.
/// `pose_model:` (a Λ trained here on the analytic tip poses): every planned waypoint's b is this
/// process's Λ of its a, not the model's Γ(a); a Λ whose poses lie outside `workspace_radius`
/// makes the start invalid while the same configuration with the unbiased Λ plans.
#include <gtest/gtest.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/geometry/polyline.hpp"
#include "ftwire/planning/problem.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"
#include "scene_msg.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include <nlohmann/json.hpp>
#include <random>

#include "ftwire/learning/goal_encoder.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/pose_model.hpp"
#endif

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using geometry::Vec3;
using geometry::Vec6;
using wire_msgs::msg::PlanRequest;
using wire_msgs::msg::PlanResult;

constexpr int kDomain = domain::kPlanGoalEncoder;  // own DDS domain of this test

std::string write_config(const std::string& dir, const std::string& body) {
  const std::string path = temp_dir(dir) + "/plan.yaml";
  std::ofstream(path) << "dds:\n  domain_id: " << kDomain << "\n" << body;
  return path;
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// Analytic centreline of a (m points at equal arc length, base wire frame, m).
std::vector<Vec3> shape_of(const rod::WireParams& w, const Vec6& a, int points) {
  rod::ForwardOptions fo;
  fo.points = points;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  const rod::ForwardResult r = rod::forward(w, a, fo);
  return r.ok ? r.points : std::vector<Vec3>{};
}

double max_point_distance(const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
  if (p.size() != q.size() || p.empty()) return 1e9;
  double d = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) d = std::max(d, (p[k] - q[k]).norm());
  return d;
}

constexpr int kPoints20 = 20;  // the point count of the resampling check (the SnCAE's m below)

TEST(PlanGoalEncoder, ResampleEqualArcMatchesTheWireAt20Points) {
  const planning::Problem open =
      planning::load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/open.yaml");
  std::string error;
  const auto r = geometry::resample_equal_arc(shape_of(open.wire, open.goal, 50), kPoints20, error);
  ASSERT_TRUE(r) << error;
  // The 50-point polyline is 0.1 mm or so shorter than the wire: resampling it by its own arc
  // length lands within 1 mm of the wire's points at t_k = k·L/(m−1).
  EXPECT_LT(max_point_distance(*r, shape_of(open.wire, open.goal, kPoints20)), 1e-3);
  EXPECT_FALSE(geometry::resample_equal_arc({Vec3::Zero()}, kPoints20, error));
  EXPECT_FALSE(geometry::resample_equal_arc({Vec3::Zero(), Vec3::Zero()}, kPoints20, error));
}

#ifdef FTWIRE_HAVE_LEARNING
constexpr int kModelPoints = 20;  // the SnCAE's m (a multiple of 4); the request carries 50
constexpr double kSigma = 0.15;   // spread of the training wrenches around the goal (normalised)

/// `n` wrenches a_hat = goal_hat + σ·N(0, 1) per normalised component, denormalised, with their
/// analytic shapes (m points).
learning::TrainingSet sample_shapes(const rod::WireParams& w, const Vec6& goal, int n, unsigned seed,
                                    double sigma = kSigma) {
  learning::TrainingSet data;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vec6 goal_hat = rod::normalise(w, goal);
  while (static_cast<int>(data.a.size()) < n) {
    Vec6 a_hat = goal_hat;
    for (int i = 0; i < 6; ++i) a_hat(i) += sigma * n01(rng);
    const Vec6 a = rod::denormalise(w, a_hat);
    auto s = shape_of(w, a, kModelPoints);
    if (s.empty()) continue;
    data.a.push_back(a);
    data.shapes.push_back(std::move(s));
  }
  return data;
}

nlohmann::json wire_meta(const rod::WireParams& w) {
  return {{"wire", {{"c", {w.c(0), w.c(1), w.c(2)}}, {"L", w.L}, {"radius", w.radius}}},
          {"physics", {{"backend", "analytic"}}}};
}

/// What the test measures of the trained encoder on held-out shapes (same distribution).
struct EncoderError {
  double a_median = 0.0;      ///< median of rod::distance(enc(shape(a)), a), normalised
  double a_p90 = 0.0;         ///< its 90th percentile
  double shape_median = 0.0;  ///< median over samples of max_k |forward(enc(x))_k − x_k|, m
  double shape_p90 = 0.0;     ///< its 90th percentile, m
};

EncoderError measure(const learning::Model& model, const rod::WireParams& w,
                     const learning::TrainingSet& held) {
  EncoderError e;
  std::vector<double> da, ds;
  for (std::size_t i = 0; i < held.a.size(); ++i) {
    Vec6 a;
    std::string error;
    if (!model.encode(held.shapes[i], a, error)) {
      ADD_FAILURE() << error;
      return e;
    }
    da.push_back(rod::distance(w, a, held.a[i]));
    ds.push_back(max_point_distance(shape_of(w, a, kModelPoints), held.shapes[i]));
  }
  std::sort(da.begin(), da.end());
  std::sort(ds.begin(), ds.end());
  e.a_median = da[da.size() / 2];
  e.a_p90 = da[da.size() * 9 / 10];
  e.shape_median = ds[ds.size() / 2];
  e.shape_p90 = ds[ds.size() * 9 / 10];
  return e;
}

struct Client {
  std::shared_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::PlanRequestPubSubType>> requests;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>> results;

  Client() {
    dds::ParticipantConfig pc;
    pc.domain_id = kDomain;
    pc.name = "plan-encoder-test";
    std::string error;
    participant = dds::Participant::create(pc, &error);
    if (!participant) throw std::runtime_error(error);
    requests = std::make_unique<dds::Publisher<wire_msgs::msg::PlanRequestPubSubType>>(
        participant, dds::topics::kPlanRequest, dds::Role::kReliable);
    results = std::make_unique<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>>(
        participant, dds::topics::kPlanResult, dds::Role::kReliable);
  }
  std::optional<PlanResult> wait(std::uint64_t id, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      for (auto& r : results->take_all())
        if (r.client() == "plan-encoder-test" && r.request_id() == id) return r;
      std::this_thread::sleep_for(20ms);
    }
    return std::nullopt;
  }
};

/// A request of this test's client from p.start in `scene` (RRTConnect, 10 s, 10 waypoints); the
/// goal is the caller's.
PlanRequest request_from_start(std::uint64_t id, const planning::Problem& p, const collision::Scene& scene) {
  PlanRequest q;
  q.request_id(id);
  q.client("plan-encoder-test");
  q.start(dds::to_array(p.start));
  q.use_latched_scene(false);
  q.scene(planning_service::to_msg(scene));
  q.planner("RRTConnect");
  q.time_limit(10.0);
  q.waypoints(10);
  return q;
}

PlanRequest shape_request(std::uint64_t id, const planning::Problem& p, const collision::Scene& scene,
                          const std::vector<Vec3>& goal_shape) {
  PlanRequest q = request_from_start(id, p, scene);
  q.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_SHAPE);
  for (const auto& x : goal_shape) q.goal_shape().push_back(dds::to_point(x));
  return q;
}

TEST(PlanGoalEncoder, ShapeGoalIsPlannedToTheEncodersWrench) {
  const planning::Problem open =
      planning::load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/open.yaml");
  const rod::WireParams& w = open.wire;

  // 1. Train: 400 shapes around the goal (the last 15 % validate), then 60 held-out shapes.
  const auto t0 = std::chrono::steady_clock::now();
  learning::TrainOptions o;
  o.kind = learning::ModelKind::kSncae;
  o.seed = 1;
  o.epochs = 150;
  o.hidden = 64;
  o.sncae_latent_weight = 10.0;
  learning::TrainReport report;
  std::string error;
  const auto model =
      learning::Model::train(sample_shapes(w, open.goal, 400, 7), o, wire_meta(w), report, error);
  ASSERT_TRUE(model) << error;
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string model_path = temp_dir("plan-encoder") + "/sncae.pt";
  ASSERT_FALSE(model->save(model_path).has_value());
  // The encoder's own error on held-out shapes: over the training spread, and near the goal
  // (σ = 0.03 normalised). Tolerances: twice the 90th percentile near the goal (the factor covers
  // the goal's 50 → 20 point resampling, ≤ 1 mm). Over the whole spread the tail is long (twist τ1
  // and axial force f1 are weakly observable: the centreline hardly changes with them).
  const EncoderError enc = measure(*model, w, sample_shapes(w, open.goal, 60, 11));
  const EncoderError near = measure(*model, w, sample_shapes(w, open.goal, 30, 13, 0.03));
  const double tol_a = 2.0 * near.a_p90;
  const double tol_shape = 2.0 * near.shape_p90;
  std::printf(
      "sncae: trained in %.1f s (%d epochs, val median %.2f mm); held-out encoder error (normalised a; "
      "shape max, mm), median / p90: over the spread %.4f / %.4f; %.1f / %.1f mm, near the goal "
      "%.4f / %.4f; %.1f / %.1f mm\n",
      train_s, report.epochs, report.val_median_mm, enc.a_median, enc.a_p90, 1e3 * enc.shape_median,
      1e3 * enc.shape_p90, near.a_median, near.a_p90, 1e3 * near.shape_median, 1e3 * near.shape_p90);
  ASSERT_LT(tol_shape, 0.03) << "the encoder is too poor for the test to mean anything";
  // The tolerance separates goals: the shape of a wrench 0.3 (normalised bending τ2) away, inside
  // the training spread, is encoded further than tol_a from the goal.
  {
    const Vec6 other = rod::denormalise(w, rod::normalise(w, open.goal) + 0.3 * Vec6::Unit(1));
    Vec6 a;
    ASSERT_TRUE(model->encode(shape_of(w, other, kModelPoints), a, error)) << error;
    EXPECT_GT(rod::distance(w, a, open.goal), tol_a);
  }

  // What the service must get: this process's encoding of the same 50-point goal shape.
  const std::vector<Vec3> goal_shape = shape_of(w, open.goal, 50);
  auto here = learning::GoalEncoder::load(model_path, error);
  ASSERT_TRUE(here) << error;
  Vec6 a_enc;
  ASSERT_TRUE(here->encode(goal_shape, a_enc, error)) << error;
  const double enc_goal_err = rod::distance(w, a_enc, open.goal);
  std::printf("sncae: goal encoded %.4f (normalised) from the true goal\n", enc_goal_err);
  ASSERT_GT(enc_goal_err, 1e-3) << "an exact encoder cannot be told from the shape fit";

  // 2. The service, plans over DDS.
  ChildProcess service({binary("ftwire-plan"), "--config",
                        write_config("plan-encoder",
                                     "ftwire-plan:\n  wire_c: [0.042, 0.055, 0.055]\n"
                                     "  wire_length: 0.82\n  margin: 0.005\n"
                                     "  goal_encoder: " +
                                         model_path + "\n")});
  Client client;
  ASSERT_TRUE(client.requests->wait_for_readers(1, 20s)) << service.stderr_text();
  ASSERT_TRUE(client.results->wait_for_writers(1, 20s)) << service.stderr_text();
  {
    const auto t1 = std::chrono::steady_clock::now();
    client.requests->publish(shape_request(1, open, open.scene, goal_shape));
    const auto r = client.wait(1, 30s);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    ASSERT_TRUE(r.has_value()) << service.stderr_text();
    ASSERT_TRUE(r->success()) << r->reason();
    EXPECT_EQ(r->reason().rfind("goal: encoder sncae " + model_path, 0), 0u) << r->reason();
    ASSERT_GE(r->waypoints().size(), 2u);
    const Vec6 last = dds::from_array(r->waypoints().back().a());
    EXPECT_LT(rod::distance(w, last, a_enc), 1e-4) << "not the encoder's wrench";
    EXPECT_LT(rod::distance(w, last, open.goal), tol_a);
    std::vector<Vec3> last_shape = shape_of(w, last, 50);
    const double shape_err = max_point_distance(last_shape, goal_shape);
    EXPECT_LT(shape_err, tol_shape);
    std::printf(
        "goal shape over DDS: last a %.4f (normalised, tol %.4f) from the goal, shape max %.1f mm "
        "(tol %.1f mm); planning %.3f s, reply %.3f s\n  reason: %s\n",
        rod::distance(w, last, open.goal), tol_a, 1e3 * shape_err, 1e3 * tol_shape, r->planning_time(), dt,
        r->reason().c_str());
  }
  // 3. A ball on the goal shape's middle: refused before planning, naming the decoded shape.
  {
    collision::Scene blocked = open.scene;
    collision::Obstacle ball = open.scene.obstacles.front();
    ball.name = "on_goal";
    ball.radius = 0.03;
    ball.pose = geometry::Pose::Identity();
    ball.pose.translation() = goal_shape[25];
    blocked.obstacles.push_back(ball);
    client.requests->publish(shape_request(2, open, blocked, goal_shape));
    const auto r = client.wait(2, 10s);
    ASSERT_TRUE(r.has_value()) << service.stderr_text();
    EXPECT_FALSE(r->success());
    EXPECT_NE(r->reason().find("invalid goal: decoded goal shape"), std::string::npos) << r->reason();
    EXPECT_NE(r->reason().find("'on_goal'"), std::string::npos) << r->reason();
    EXPECT_NE(r->reason().find("(goal: encoder sncae"), std::string::npos) << r->reason();
  }
}

/// `n` wrenches a_hat = start_hat + u·(goal_hat − start_hat) + σ·N(0, 1), u uniform in [0, 1],
/// with the analytic tip pose Γ(a) translated by `shift` (m, base wire frame): a Λ's data.
learning::TrainingSet sample_poses(const rod::WireParams& w, const Vec6& start, const Vec6& goal, int n,
                                   unsigned seed, const Vec3& shift) {
  learning::TrainingSet data;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Vec6 s_hat = rod::normalise(w, start);
  const Vec6 g_hat = rod::normalise(w, goal);
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  while (static_cast<int>(data.a.size()) < n) {
    Vec6 a_hat = s_hat + u01(rng) * (g_hat - s_hat);
    for (int i = 0; i < 6; ++i) a_hat(i) += kSigma * n01(rng);
    const Vec6 a = rod::denormalise(w, a_hat);
    const rod::ForwardResult r = rod::forward(w, a, fo);
    if (!r.ok) continue;
    geometry::Pose b = r.tip;
    b.translation() += shift;
    data.a.push_back(a);
    data.poses.push_back(b);
  }
  return data;
}

PlanRequest wrench_request(std::uint64_t id, const planning::Problem& p) {
  PlanRequest q = request_from_start(id, p, p.scene);
  q.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
  q.goal_wrench(dds::to_array(p.goal));
  return q;
}

TEST(PlanGoalEncoder, PoseModelGivesTheWaypointsPosesAndTheWorkspaceTest) {
  const planning::Problem open =
      planning::load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/open.yaml");
  const rod::WireParams& w = open.wire;
  learning::TrainOptions o;
  o.kind = learning::ModelKind::kLambda;
  o.seed = 3;
  o.epochs = 80;
  o.patience = 30;
  o.hidden = 64;
  o.batch = 16;
  o.learning_rate = 3e-3;
  // The workspace sphere holds every pose of the inextensible wire (|b| ≤ L < 1.5 L); the biased
  // Λ's poses, 3 L off along x, lie outside it whatever a is (|b + d| ≥ 3 L − L).
  const double radius = 1.5 * w.L;
  const std::string dir = temp_dir("plan-pose-model");
  std::string error;
  for (const bool biased : {false, true}) {
    const Vec3 shift = biased ? Vec3(3.0 * w.L, 0.0, 0.0) : Vec3::Zero();
    learning::TrainReport report;
    const auto lambda = learning::Model::train(sample_poses(w, open.start, open.goal, 200, 5, shift), o,
                                               wire_meta(w), report, error);
    ASSERT_TRUE(lambda) << error;
    const std::string path = dir + (biased ? "/lambda_biased.pt" : "/lambda.pt");
    ASSERT_FALSE(lambda->save(path).has_value());
    auto here = learning::PoseModel::load(path, error);
    ASSERT_TRUE(here) << error;

    ChildProcess service({binary("ftwire-plan"), "--config",
                          write_config("plan-pose-model",
                                       "ftwire-plan:\n  wire_c: [0.042, 0.055, 0.055]\n"
                                       "  wire_length: 0.82\n  margin: 0.005\n  workspace_radius: " +
                                           std::to_string(radius) + "\n  pose_model: " + path + "\n")});
    Client client;
    ASSERT_TRUE(client.requests->wait_for_readers(1, 20s)) << service.stderr_text();
    ASSERT_TRUE(client.results->wait_for_writers(1, 20s)) << service.stderr_text();
    const std::uint64_t id = biased ? 11 : 10;
    client.requests->publish(wrench_request(id, open));
    const auto r = client.wait(id, 30s);
    ASSERT_TRUE(r.has_value()) << service.stderr_text();
    if (biased) {
      EXPECT_FALSE(r->success());
      EXPECT_EQ(r->reason().rfind("invalid start", 0), 0u) << r->reason();
      EXPECT_NE(r->reason().find("outside the workspace"), std::string::npos) << r->reason();
      std::printf("biased lambda (poses %.2f m off): %s\n", shift.norm(), r->reason().c_str());
      continue;
    }
    ASSERT_TRUE(r->success()) << r->reason();
    ASSERT_GE(r->waypoints().size(), 2u);
    double worst_here = 0.0;
    std::vector<double> off_gamma;
    for (const auto& wp : r->waypoints()) {
      const Vec6 a = dds::from_array(wp.a());
      const geometry::Pose b = dds::from_msg(wp.b());
      geometry::Pose lam;
      ASSERT_TRUE(here->pose(a, lam, error)) << error;
      worst_here = std::max(
          worst_here, (b.translation() - lam.translation()).norm() + (b.linear() - lam.linear()).norm());
      const auto g = rod::forward(w, a, rod::ForwardOptions{});
      ASSERT_TRUE(g.ok) << g.error;
      off_gamma.push_back((b.translation() - g.tip.translation()).norm());
    }
    std::sort(off_gamma.begin(), off_gamma.end());
    const double median_gamma = off_gamma[off_gamma.size() / 2];
    // b travels as a position and a quaternion (doubles): Λ's own answer up to rounding.
    EXPECT_LT(worst_here, 1e-9) << "the waypoints' b are not the pose model's";
    EXPECT_GT(off_gamma.front(), 1e-7) << "the waypoints' b are the wire model's Γ(a)";
    std::printf(
        "lambda (val %.1f mm): %zu waypoints, b = Λ(a) to %.1e; |Λ − Γ| median %.1f mm over the path\n",
        report.val_median_mm, r->waypoints().size(), worst_here, 1e3 * median_gamma);
  }
}

TEST(PlanGoalEncoder, BadEncoderFileExits2WithOneLine) {
  // A model of another kind: a tiny FC-NN.
  const planning::Problem open =
      planning::load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/open.yaml");
  learning::TrainOptions o;
  o.kind = learning::ModelKind::kFcnn;
  o.epochs = 2;
  o.hidden = 8;
  learning::TrainReport report;
  std::string error;
  const auto fcnn = learning::Model::train(sample_shapes(open.wire, open.goal, 40, 3), o,
                                           wire_meta(open.wire), report, error);
  ASSERT_TRUE(fcnn) << error;
  const std::string dir = temp_dir("plan-encoder-bad");
  ASSERT_FALSE(fcnn->save(dir + "/fcnn.pt").has_value());
  std::ofstream(dir + "/text.pt") << "not a model\n";
  for (const std::string key : {"goal_encoder", "pose_model"}) {
    for (const auto& [file, word] :
         std::vector<std::pair<std::string, std::string>>{{"/nonexistent.pt", "nonexistent.pt"},
                                                          {dir + "/fcnn.pt", "fcnn"},
                                                          {dir + "/text.pt", "text.pt"}}) {
      ChildProcess p({binary("ftwire-plan"), "--config",
                      write_config("plan-encoder-bad", "ftwire-plan:\n  " + key + ": " + file + "\n")});
      const auto rc = p.wait(20s);
      ASSERT_TRUE(rc.has_value());
      EXPECT_EQ(*rc, 2) << key << " " << file << p.stderr_text();
      EXPECT_EQ(count_lines(p.stderr_text()), 1) << p.stderr_text();
      EXPECT_NE(p.stderr_text().find("ftwire-plan." + key), std::string::npos) << p.stderr_text();
      EXPECT_NE(p.stderr_text().find(word), std::string::npos) << p.stderr_text();
    }
  }
}
#else
TEST(PlanGoalEncoder, KeyRefusedWithoutLibTorch) {
  for (const std::string key : {"goal_encoder", "pose_model"}) {
    ChildProcess p({binary("ftwire-plan"), "--config",
                    write_config("plan-encoder-bad", "ftwire-plan:\n  " + key + ": /any.pt\n")});
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2) << p.stderr_text();
    EXPECT_EQ(count_lines(p.stderr_text()), 1) << p.stderr_text();
    EXPECT_NE(p.stderr_text().find("ftwire-plan." + key), std::string::npos) << p.stderr_text();
    EXPECT_NE(p.stderr_text().find("LibTorch"), std::string::npos) << p.stderr_text();
  }
}
#endif

}  // namespace
}  // namespace ftwire::test
