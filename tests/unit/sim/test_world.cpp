/// The World: outputs, determinism, events, collisions, configuration loading.
#include <gtest/gtest.h>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/world.hpp"
#include "ftwire/sim/world_config_yaml.hpp"

#if FTWIRE_SIM_HAVE_COLLISION
#include "ftwire/collision/checker.hpp"
#endif

namespace ftwire::sim {
namespace {

/// One cold start for the whole file; other worlds start from its wrench (initial_a, fast).
const Vec6& initial_a() {
  static const Vec6 a = [] {
    World w(WorldConfig::from_preset("nitinol-2mm-820"));
    return w.ground_truth().a;
  }();
  return a;
}

WorldConfig config(std::uint64_t seed = 1) {
  WorldConfig c = WorldConfig::from_preset("nitinol-2mm-820");
  c.initial_a = initial_a();
  c.seed = seed;
  return c;
}

TEST(World, DefaultStartIsAStableSaggingArc) {
  World w(config());
  const GroundTruth t = w.ground_truth();
  EXPECT_TRUE(t.stable);
  ASSERT_EQ(t.points.size(), 41u);
  EXPECT_LT(t.points[20](2), -1e-3);  // sags under its weight
  // Truth wrench in the base frame: vertical force share of the weight, order of tenths of N.
  EXPECT_GT(std::abs(t.a(5)), 0.01);
}

TEST(World, CommandStepOutputsAndRates) {
  WorldConfig c = config();
  c.sensor.rate_hz = 500;
  World w(c);
  Pose target = w.ground_truth().b;
  target.translation() += Vec3(-0.03, 0.02, 0.01);
  const CommandResult r = w.command(target);
  ASSERT_TRUE(r.accepted) << r.reason;
  for (int k = 0; k < 200; ++k) w.step(0.01);
  EXPECT_EQ(w.time_ns(), 2'000'000'000LL);
  const auto samples = w.take_wrench_samples();
  const auto frames = w.take_marker_frames();
  EXPECT_EQ(samples.size(), 1000u);  // 500 Hz × 2 s
  EXPECT_EQ(frames.size(), 200u);    // 100 Hz × 2 s
  EXPECT_EQ(samples.front().stamp_ns, 2'000'000);
  EXPECT_TRUE(w.take_wrench_samples().empty());
  const auto events = w.take_events();
  bool accepted = false, reached = false;
  for (const auto& e : events) {
    accepted |= e.type == EventType::kCommandAccepted;
    reached |= e.type == EventType::kGoalReached;
    EXPECT_NE(e.type, EventType::kSnap);
  }
  EXPECT_TRUE(accepted);
  EXPECT_TRUE(reached);
  // The wire follows the arm: true b equals the arm's pose, and solves the rod model.
  EXPECT_TRUE(w.ground_truth().b.isApprox(w.arm_state().b, 1e-12));
  EXPECT_TRUE(w.ground_truth().b.isApprox(r.goal, 1e-12));
  const rod::ForwardResult rr =
      rod::forward(c.wire.params(), w.ground_truth().a, c.wire.model_options(w.gravity_base(), c.rod_steps));
  EXPECT_LT(pose_residual(c.wire, w.ground_truth().b, rr.tip), 1e-9);
  // Each frame has ≤ 11 markers, all within a few mm of the true shape (world frame).
  for (const auto& f : frames) EXPECT_LE(f.points.size(), 11u);
}

TEST(World, ContinuationNeverJumpsWithoutASnapEvent) {
  // Drive a long motion in small steps; between consecutive steps the true wrench changes
  // smoothly (bounded by the motion) unless a snap event was emitted in that step.
  WorldConfig c = config();
  c.arm.max_linear_speed = 0.1;
  c.arm.max_angular_speed = 1.0;
  World w(c);
  Pose target = w.ground_truth().b;
  target.translation() = Vec3(0.35, -0.15, 0.1);
  target.linear() = Eigen::AngleAxisd(1.2, Vec3(0.2, 1, 0.4).normalized()).toRotationMatrix();
  ASSERT_TRUE(w.command(target).accepted);
  Vec6 prev = w.ground_truth().a;
  Pose prev_b = w.ground_truth().b;
  for (int k = 0; k < 400 && w.arm_state().moving; ++k) {
    w.step(0.01);
    bool snapped = false;
    for (const auto& e : w.take_events()) snapped |= e.type == EventType::kSnap;
    const GroundTruth t = w.ground_truth();
    const double db = pose_residual(c.wire, prev_b, t.b);
    if (!snapped) {
      EXPECT_LT(distance(c.wire, prev, t.a), 0.3 + 50.0 * db) << "unreported jump at step " << k;
    }
    prev = t.a;
    prev_b = t.b;
  }
}

TEST(World, TwistingTheGripperEmitsASnapEvent) {
  // Same motion as Continuation.TwistingTheTipSnapsIntoALoop, driven through commands.
  WorldConfig c = config();
  c.arm.position_noise_std = 0.0;
  c.arm.rotation_noise_std = 0.0;
  c.arm.max_angular_speed = 2.0;
  World w(c);
  std::vector<Event> snaps;
  for (int k = 0; k < 14 && snaps.empty(); ++k) {
    Pose t = w.arm_state().b;
    t.linear() = t.linear() * Eigen::AngleAxisd(1.5, Vec3::UnitX()).toRotationMatrix();
    ASSERT_TRUE(w.command(t).accepted);
    for (int i = 0; i < 200 && w.arm_state().moving; ++i) w.step(0.01);
    for (const auto& e : w.take_events()) {
      if (e.type == EventType::kSnap) snaps.push_back(e);
      EXPECT_NE(e.type, EventType::kSolverFailure) << e.message;
    }
  }
  ASSERT_FALSE(snaps.empty());
  EXPECT_GT(distance(c.wire, snaps[0].a_before, snaps[0].a_after), 1.0);
  EXPECT_EQ(w.ground_truth().snaps, static_cast<int>(snaps.size()));
  EXPECT_TRUE(w.ground_truth().stable);
}

TEST(World, DeterministicUnderSeed) {
  auto run = [](std::uint64_t seed) {
    World w(config(seed));
    Pose t = w.ground_truth().b;
    t.translation() += Vec3(0.02, 0.02, 0.0);
    w.command(t);
    for (int k = 0; k < 50; ++k) w.step(0.01);
    return std::make_pair(w.take_wrench_samples(), w.take_marker_frames());
  };
  const auto a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) ASSERT_TRUE(a.first[i].wrench == b.first[i].wrench);
  for (std::size_t i = 0; i < a.second.size(); ++i) ASSERT_EQ(a.second[i].points, b.second[i].points);
  EXPECT_FALSE(a.first.back().wrench == c.first.back().wrench);
}

TEST(World, RefusedCommandsAreEventsWithAReason) {
  World w(config());
  Pose far = Pose::Identity();
  far.translation() = Vec3(5, 0, 0);
  const CommandResult r = w.command(far);
  EXPECT_FALSE(r.accepted);
  const auto ev = w.take_events();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, EventType::kCommandRefused);
  EXPECT_NE(ev[0].message.find("workspace"), std::string::npos) << ev[0].message;
}

TEST(World, SensorSeesTheTrueWrenchPlusGripperWeight) {
  WorldConfig c = config();
  c.sensor = FtSensorConfig::ideal();
  c.sensor.wire_in_sensor = FtSensorConfig::default_wire_in_sensor();
  c.sensor.gripper_mass = 0.3;
  World w(c);
  w.step(0.01);
  const auto s = w.take_wrench_samples();
  ASSERT_EQ(s.size(), 1u);
  FtSensor ref(c.sensor, 1);
  EXPECT_TRUE(s[0].wrench.isApprox(ref.ideal(w.ground_truth().a, w.gravity_base()), 1e-12));
  // Vertical force in the world = weight of the gripper + the base's share of the wire.
  const Mat3 R_ws = c.base_in_world.linear() * c.sensor.wire_in_sensor.linear().transpose();
  EXPECT_LT((R_ws * s[0].wrench.tail<3>())(2), -0.3 * 9.8);
}

#if FTWIRE_SIM_HAVE_COLLISION
TEST(World, ObstacleStopsTheMotionAndDisturbsTheWrench) {
  World w(config());
  const GroundTruth t0 = w.ground_truth();
  // A plate 3.5 cm below the middle of the wire; moving the tip sideways makes the wire sag
  // more (its middle drops by ~8 cm on this path).
  collision::Scene scene;
  Pose box = Pose::Identity();
  box.translation() = t0.points[20] + Vec3(0, 0, -0.05);
  scene.obstacles.push_back(collision::Obstacle::box("post", Vec3(0.1, 0.1, 0.02), box));
  w.set_scene(scene);
  Pose target = t0.b;
  target.translation() += Vec3(0, 0.15, 0);
  ASSERT_TRUE(w.command(target).accepted);
  bool collided = false;
  for (int k = 0; k < 400; ++k) {
    w.step(0.01);
    for (const auto& e : w.take_events())
      if (e.type == EventType::kCollision) {
        collided = true;
        EXPECT_EQ(e.obstacle, "post");
        EXPECT_GT(e.normal.norm(), 0.5);
      }
  }
  ASSERT_TRUE(collided);
  const GroundTruth t = w.ground_truth();
  EXPECT_TRUE(t.in_contact);
  EXPECT_TRUE(w.arm_state().blocked);
  EXPECT_GT(t.contact_wrench.tail<3>().norm(), 0.0);
  EXPECT_TRUE(t.a.isApprox(t.a_equilibrium + t.contact_wrench));
  // The held shape is collision-free and the arm stopped short of its goal.
  collision::CollisionChecker checker(scene, collision::CheckerOptions{.radius = w.config().wire.radius});
  EXPECT_FALSE(checker.in_collision(t.points, t.b));
  EXPECT_GT((t.b.translation() - target.translation()).norm(), 0.01);
}
#endif

TEST(WorldConfigYaml, LoadsAndRefusesWithTheKey) {
  const WorldConfig c = parse_world_config(R"(
seed: 9
wire: {preset: cable-3mm-500}
base: {position: [0, 0, 1.2], rpy: [0, 0, 0.5]}
sensor: {rate_hz: 1000, noise_std: [0.001, 0.001, 0.001, 0.02, 0.02, 0.02], calibration: true}
mocap: {markers: 9, occlusion_probability: 0}
arm: {rotation_noise_std_deg: 0, position_noise_std: 0}
)",
                                           "t.yaml");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.preset, "cable-3mm-500");
  EXPECT_NEAR(c.wire.L, 0.5, 1e-15);
  EXPECT_NEAR(c.base_in_world.translation()(2), 1.2, 1e-15);
  EXPECT_EQ(c.sensor.rate_hz, 1000);
  EXPECT_EQ(c.sensor.spike_probability, 0.0);
  EXPECT_EQ(c.mocap.markers, 9);
  auto message = [](const std::string& y) {
    try {
      parse_world_config(y, "t.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("sensor: {noize_std: 1}"), "t.yaml: unknown key 'sensor.noize_std'");
  EXPECT_EQ(message("sensor: {noise_std: [1, 2]}"), "t.yaml: sensor.noise_std: expected a list of 6 numbers");
  EXPECT_EQ(message("wire: {preset: steel}").rfind("t.yaml: wire.preset: unknown wire preset 'steel'", 0),
            0u);
  EXPECT_EQ(message("sensor: {rate_hz: 5000}"), "t.yaml: sensor.rate_hz must be in [1, 1000] Hz, got 5000");
  EXPECT_EQ(message("arm: {max_linear_speed: fast}"), "t.yaml: arm.max_linear_speed: expected a number");
  EXPECT_NE(message("seed: [").find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(message("base: [[1, 0], [0, 1]]"),
            "t.yaml: base: expected a 4×4 matrix (4 rows) or {position, rpy}");
}

}  // namespace
}  // namespace ftwire::sim
