/// ftwire-shape in a real process over real DDS. This process plays the sensing service and the
/// simulator: it publishes wire states, (latched) wire parameters and arm states, and checks
/// the shapes, markers, residuals and events that come out against rod::forward.
#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <visualization_msgs/msg/MarkerPubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/se3.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include <nlohmann/json.hpp>
#include <random>

#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#endif
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
/// The service against the same model called here, m: agreement to round-off (the service also
/// integrates the variational equations for the per-point uncertainty, which moves the last bits).
constexpr double kSameModel = 1e-9;
using namespace std::chrono_literals;
using geometry::Vec3;
using geometry::Vec6;
using wire_msgs::msg::WireShape;
namespace wf = estimation::wire_flags;

constexpr int kDomain = domain::kShape;
const Vec6 kA = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();

/// Nitinol 3 mm, 0.63 m: deliberately not the service's nominal parameters.
rod::WireParams published_params() {
  rod::WireParams p;
  p.c = Vec3(0.214, 0.278, 0.278);
  p.L = 0.63;
  return p;
}

double polyline_length(const WireShape& s) {
  double len = 0.0;
  for (std::size_t i = 1; i < s.points().size(); ++i) {
    len += (dds::from_point(s.points()[i]) - dds::from_point(s.points()[i - 1])).norm();
  }
  return len;
}

class ShapeService : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    participant_ = make_participant(kDomain, "shape-test", &error);
    ASSERT_TRUE(participant_) << error;
    states_ = std::make_unique<dds::Publisher<wire_msgs::msg::WireStatePubSubType>>(
        participant_, dds::topics::kWireState, dds::Role::kSensorStream);
    params_ = std::make_unique<dds::Publisher<wire_msgs::msg::WireParamsPubSubType>>(
        participant_, dds::topics::kParams, dds::Role::kLatched);
    arm_ = std::make_unique<dds::Publisher<wire_msgs::msg::ArmStatePubSubType>>(
        participant_, dds::topics::kArmState, dds::Role::kSensorStream);
    shapes_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>>(
        participant_, dds::topics::kShape, dds::Role::kSensorStream,
        dds::Subscriber<wire_msgs::msg::WireShapePubSubType>::Callback{}, dds::QosOptions{}, 100000);
    markers_ = std::make_unique<dds::Subscriber<visualization_msgs::msg::MarkerPubSubType>>(
        participant_, dds::topics::kShapeMarker, dds::Role::kSensorStream);
    residuals_ = std::make_unique<dds::Subscriber<geometry_msgs::msg::PoseStampedPubSubType>>(
        participant_, dds::topics::kModelResidual, dds::Role::kSensorStream);
    events_ = std::make_unique<dds::Subscriber<wire_msgs::msg::EventPubSubType>>(
        participant_, dds::topics::kEvents, dds::Role::kReliable);
  }
  void TearDown() override {
    if (service_) {
      const int rc = service_->terminate();
      EXPECT_EQ(rc, 0) << "SIGTERM must give exit 0\n" << service_->stderr_text();
    }
  }

  void publish_params(const rod::WireParams& p) {
    wire_msgs::msg::WireParams m;
    m.header().stamp(dds::to_msg_time(dds::now_ns()));
    m.c({p.c(0), p.c(1), p.c(2)});
    m.length(p.L);
    m.converged(true);
    m.method("test");
    ASSERT_TRUE(params_->publish(m));
  }

  void start_service(const std::string& section) {
    const std::string path = write_config(
        "shape", "dds:\n  domain_id: " + std::to_string(kDomain) + "\nftwire-shape:\n" + section);
    service_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-shape"), "--config", path});
    ASSERT_TRUE(states_->wait_for_readers(1, 20s)) << "service's wire state reader not matched\n"
                                                   << service_->stderr_text();
    ASSERT_TRUE(shapes_->wait_for_writers(1, 20s)) << "service's shape writer not matched";
  }

  /// Publishes one wire state; returns its seq.
  std::uint64_t publish_state(const Vec6& a, std::uint32_t flags = 0) {
    wire_msgs::msg::WireState m;
    const std::int64_t now = dds::now_ns();
    m.header().stamp(dds::to_msg_time(now));
    m.header().frame_id("base_wire");
    m.a(dds::to_array(a));
    m.source("test");
    m.flags(flags);
    m.seq(++seq_);
    m.raw_stamp(dds::to_msg_time(now - 12345));
    raw_stamps_[seq_] = now - 12345;
    EXPECT_TRUE(states_->publish(m));
    return seq_;
  }

  /// Publishes states of `a` every 5 ms until a shape for one of them arrives.
  std::optional<WireShape> roundtrip(const Vec6& a, std::chrono::milliseconds timeout = 5s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    std::uint64_t first = seq_ + 1;
    while (std::chrono::steady_clock::now() < end) {
      publish_state(a);
      shapes_->wait_for_count(shapes_->received() + 1, 5ms);
      collect();
      if (auto it = by_seq_.lower_bound(first); it != by_seq_.end()) return it->second;
    }
    return std::nullopt;
  }
  void collect() {
    for (auto& s : shapes_->take_all()) by_seq_[s.source_sequence()] = std::move(s);
  }
  bool wait_for_event(std::uint8_t kind, wire_msgs::msg::Event* out, std::chrono::milliseconds timeout,
                      const std::function<void()>& meanwhile = {}) {
    return wait_until(
        [&] {
          if (meanwhile) meanwhile();
          for (auto& e : events_->take_all()) {
            if (e.kind() == kind && e.source() == "ftwire-shape") {
              *out = e;
              return true;
            }
          }
          return false;
        },
        timeout);
  }

  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireStatePubSubType>> states_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireParamsPubSubType>> params_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>> shapes_;
  std::unique_ptr<dds::Subscriber<visualization_msgs::msg::MarkerPubSubType>> markers_;
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::PoseStampedPubSubType>> residuals_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::EventPubSubType>> events_;
  std::unique_ptr<ChildProcess> service_;
  std::map<std::uint64_t, WireShape> by_seq_;
  std::map<std::uint64_t, std::int64_t> raw_stamps_;
  std::uint64_t seq_ = 0;
};

TEST_F(ShapeService, LateJoinerUsesLatchedParamsAndMatchesForwardModel) {
  const rod::WireParams p = published_params();
  publish_params(p);  // BEFORE the service exists: only transient-local delivery can bring it
  start_service("  nominal: {c: [0.042, 0.055, 0.055], length: 0.82}\n  marker_rate_hz: 1000\n");
  ASSERT_TRUE(
      wait_until([&] { return service_->stderr_text().find("L = 0.63 m") != std::string::npos; }, 10s))
      << "latched WireParams published before the service started never reached it\n"
      << service_->stderr_text();

  const auto s = roundtrip(kA);
  ASSERT_TRUE(s.has_value()) << service_->stderr_text();
  // The same a through rod::forward with the same options, in this process.
  const rod::ForwardResult r =
      rod::forward(p, kA, estimation::AnalyticBackend::to_forward_options(estimation::ShapeOptions{}));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(s->points().size(), 100u);
  double max_err = 0.0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    max_err = std::max(max_err, (dds::from_point(s->points()[i]) - r.points[i]).norm());
  }
  EXPECT_LT(max_err, kSameModel);
  EXPECT_NEAR(polyline_length(*s), 0.63, 1e-3)
      << "shape length must be the latched params' L, not nominal 0.82";
  EXPECT_LT((dds::from_msg(s->predicted_b()).matrix() - r.tip.matrix()).norm(), 1e-9);
  EXPECT_EQ(s->stable(), r.stable);
  EXPECT_EQ(s->singular(), r.singular);
  EXPECT_EQ(s->model(), "kirchhoff");
  EXPECT_EQ(s->header().frame_id(), "base_wire");
  EXPECT_EQ(dds::from_msg_time(s->raw_stamp()), raw_stamps_.at(s->source_sequence()));
  EXPECT_EQ((dds::from_array(s->a()) - kA).norm(), 0.0);

  // The viewer marker: a LINE_STRIP of the same points in base_wire.
  ASSERT_TRUE(wait_until(
      [&] {
        publish_state(kA);
        return markers_->wait_for_count(1, 20ms);
      },
      5s));
  const auto mk = markers_->latest();
  ASSERT_TRUE(mk.has_value());
  EXPECT_EQ(mk->type(), visualization_msgs::msg::Marker_Constants::LINE_STRIP);
  EXPECT_EQ(mk->header().frame_id(), "base_wire");
  ASSERT_EQ(mk->points().size(), 100u);
  EXPECT_LT((dds::from_point(mk->points()[99]) - r.points[99]).norm(), kSameModel);

  // New params at run time are used from then on.
  rod::WireParams q = p;
  q.L = 0.91;
  publish_params(q);
  ASSERT_TRUE(wait_until(
      [&] {
        const auto t = roundtrip(kA, 1s);
        return t && std::abs(polyline_length(*t) - 0.91) < 1e-3;
      },
      10s));
}

TEST_F(ShapeService, FlaggedStatesGiveNoShapeAndNominalParamsBeforeAnyParams) {
  start_service("  nominal: {c: [0.042, 0.055, 0.055], length: 0.5}\n");
  const auto first = roundtrip(kA);
  ASSERT_TRUE(first.has_value()) << service_->stderr_text();
  EXPECT_NEAR(polyline_length(*first), 0.5, 1e-3) << "without WireParams the nominal length is used";

  std::vector<std::uint64_t> flagged, good;
  Vec6 nan = kA;
  nan(0) = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 20; ++i) {
    flagged.push_back(publish_state(nan, wf::kNan));
    std::this_thread::sleep_for(3ms);
    flagged.push_back(publish_state(kA, wf::kSpike));
    std::this_thread::sleep_for(3ms);
    good.push_back(publish_state(kA, wf::kLost | wf::kUncalibrated));  // informational flags: valid
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(wait_until(
      [&] {
        collect();
        return by_seq_.count(good.back()) > 0;
      },
      5s));
  for (auto sq : flagged)
    EXPECT_EQ(by_seq_.count(sq), 0u) << "a flagged state became a shape (seq " << sq << ")";
  int got = 0;
  for (auto sq : good) got += static_cast<int>(by_seq_.count(sq));
  EXPECT_GE(got, 15) << "valid states with informational flags must give shapes";
}

TEST_F(ShapeService, ModelResidualAlarmAndCollisionEvents) {
  publish_params(published_params());
  start_service(
      "  monitor: {sustain_s: 0.2, clear_s: 0.2, translation_threshold_m: 0.02}\n"
      "  collision: {window_s: 0.05, threshold: 1.0, holdoff_s: 0.2, noise_sigmas: 0}\n");
  ASSERT_TRUE(
      wait_until([&] { return service_->stderr_text().find("L = 0.63 m") != std::string::npos; }, 10s));
  const auto s = roundtrip(kA);
  ASSERT_TRUE(s.has_value());
  const geometry::Pose predicted = dds::from_msg(s->predicted_b());

  // Measured b = predicted b shifted 0.1 m along its own x: residual E = b_m⁻¹ b_p = shift⁻¹.
  geometry::Pose shift = geometry::Pose::Identity();
  shift.translation() = Vec3(0.1, 0.0, 0.0);
  wire_msgs::msg::ArmState arm;
  arm.base_world(dds::to_msg(geometry::Pose::Identity()));
  arm.second_world(dds::to_msg(predicted * shift));
  arm.b(dds::to_msg(predicted * shift));
  arm.moving(false);
  ASSERT_TRUE(arm_->wait_for_readers(1, 20s));
  wire_msgs::msg::Event ev;
  ASSERT_TRUE(wait_for_event(wire_msgs::msg::Event_Constants::MODEL_RESIDUAL, &ev, 10s,
                             [&] {
                               arm_->publish(arm);
                               publish_state(kA);
                               std::this_thread::sleep_for(5ms);
                             }))
      << "no MODEL_RESIDUAL event for a sustained 0.1 m residual\n"
      << service_->stderr_text();
  EXPECT_NEAR(ev.value(), 0.1, 1e-6);
  const auto res = residuals_->latest();
  ASSERT_TRUE(res.has_value());
  EXPECT_EQ(res->header().frame_id(), "second_wire");
  const geometry::Pose E = dds::from_msg(res->pose());
  EXPECT_LT((E.translation() - Vec3(-0.1, 0, 0)).norm(), 1e-6) << E.translation().transpose();

  // Arm still, steady wrench, then a step of 3 N along the wire (≈ 4.3 normalised units for
  // c2 = 0.278, L = 0.63): one COLLISION event carrying the jump.
  arm.b(dds::to_msg(predicted));
  for (int i = 0; i < 40; ++i) {
    arm_->publish(arm);
    publish_state(kA);
    std::this_thread::sleep_for(5ms);
  }
  events_->take_all();
  Vec6 hit = kA;
  hit(3) += 3.0;
  ASSERT_TRUE(wait_for_event(wire_msgs::msg::Event_Constants::COLLISION, &ev, 5s, [&] {
    publish_state(hit);
    std::this_thread::sleep_for(5ms);
  })) << service_->stderr_text();
  const Vec6 jump = dds::from_array(ev.wrench_jump());
  EXPECT_NEAR(jump(3), 3.0, 1e-6) << jump.transpose();
  EXPECT_LT((jump - (hit - kA)).norm(), 1e-6);
  EXPECT_GT(ev.value(), 1.0);
}

/// A fast gripper motion whose wire states are the model's equilibria along it (weightless rod,
/// the published parameters), stamped on one clock with arm states every 10 ms: 300 ms of motion
/// changing the wrench by 0.3 normalised units per 50 ms window, then a step of `hit` (N) in f2
/// `hit_at_ms` after the motion's start (0 = none). Returns the COLLISION events received.
std::vector<wire_msgs::msg::Event> run_explained_motion(
    dds::Publisher<wire_msgs::msg::WireStatePubSubType>& states,
    dds::Publisher<wire_msgs::msg::ArmStatePubSubType>& arms,
    dds::Subscriber<wire_msgs::msg::EventPubSubType>& events, double hit, int hit_at_ms) {
  const rod::WireParams p = published_params();
  const Vec6 a0 = rod::denormalise(p, (Vec6() << 0.3, 1.0, -0.4, 1.5, 3.0, -1.0).finished());
  const control::ModelPoint m0 = control::evaluate_model(p, {}, a0, true, false);
  EXPECT_TRUE(m0.ok) << m0.error;
  // Twist rate V (body, rad/s and m/s) scaled so that 50 ms of motion moves a by 0.3 units.
  Vec6 V = m0.jacobian * rod::denormalise(p, (Vec6() << 0.2, -0.5, 0.3, 1.0, -1.0, 0.6).finished());
  V *= 0.3 / rod::distance(p, a0, a0 + m0.jacobian.lu().solve(V * 0.05));
  auto b_at = [&](double t) { return m0.tip * geometry::exp_se3(V * std::clamp(t, 0.0, 0.3)); };
  const std::int64_t t0 = dds::now_ns();
  Vec6 seed = a0;
  std::uint64_t seq = 1000;
  events.take_all();
  for (int ms = -100; ms <= 500; ms += 5) {
    const double t = 1e-3 * ms;
    std::string error;
    const auto a = control::model_equilibrium(p, {}, b_at(t), seed, &error);
    EXPECT_TRUE(a) << error;
    if (!a) break;
    seed = *a;
    Vec6 w = *a;
    if (hit_at_ms > 0 && ms >= hit_at_ms) w(4) += hit;
    wire_msgs::msg::WireState m;
    m.header().stamp(dds::to_msg_time(t0 + ms * 1'000'000LL));
    m.header().frame_id("base_wire");
    m.a(dds::to_array(w));
    m.source("test");
    m.seq(++seq);
    states.publish(m);
    if (ms % 10 == 0) {  // the arm state of this tick, after its wire state
      wire_msgs::msg::ArmState as;
      as.header().stamp(dds::to_msg_time(t0 + ms * 1'000'000LL));
      as.base_world(dds::to_msg(geometry::Pose::Identity()));
      as.b(dds::to_msg(b_at(t)));
      as.second_world(dds::to_msg(b_at(t)));
      as.moving(ms >= 0 && ms < 300);
      arms.publish(as);
    }
    std::this_thread::sleep_for(2ms);
  }
  std::this_thread::sleep_for(1s);
  std::vector<wire_msgs::msg::Event> out;
  for (auto& e : events.take_all())
    if (e.kind() == wire_msgs::msg::Event_Constants::COLLISION) {
      e.text(e.text() + " at " +
             std::to_string(1e-6 * static_cast<double>(dds::from_msg_time(e.header().stamp()) - t0)) +
             " ms of the motion");
      out.push_back(e);
    }
  return out;
}

TEST_F(ShapeService, CollisionDetectionSubtractsTheArmsMotion) {
  // threshold 0.1 / threshold_moving 0.2 (normalised; the states are noise-free): the motion alone
  // (0.3 units per window) crosses both, so only a correct J⁻¹·δb of the measured b keeps it quiet.
  publish_params(published_params());
  start_service(
      "  monitor: {enabled: false}\n"
      "  collision: {threshold: 0.1, threshold_moving: 0.2, average_samples: 1, holdoff_s: 0.2, "
      "noise_sigmas: 0}\n");
  ASSERT_TRUE(
      wait_until([&] { return service_->stderr_text().find("L = 0.63 m") != std::string::npos; }, 10s));
  ASSERT_TRUE(arm_->wait_for_readers(1, 20s));
  ASSERT_TRUE(events_->wait_for_writers(1, 20s));
  auto quiet = run_explained_motion(*states_, *arm_, *events_, 0.0, 0);
  EXPECT_TRUE(quiet.empty()) << quiet.size() << " event(s), first: " << (quiet.empty() ? "" : quiet[0].text())
                             << "\n"
                             << service_->stderr_text();
  // A contact of 0.14 N in f2 (0.2 units) 150 ms into the motion: one event, with the jump.
  auto hit = run_explained_motion(*states_, *arm_, *events_, 0.14, 150);
  ASSERT_EQ(hit.size(), 1U) << service_->stderr_text();
  EXPECT_NE(hit[0].text().find("motion subtracted"), std::string::npos) << hit[0].text();
  EXPECT_NEAR(dds::from_array(hit[0].wrench_jump())(4), 0.14, 0.02) << hit[0].text();
  EXPECT_NE(hit[0].text().find("at 150.0"), std::string::npos)
      << "the contact's first sample: " << hit[0].text();
}

TEST_F(ShapeService, WithoutMotionPredictionTheSameMotionRaisesACollision) {
  // The control case of the test above: the motion is not explained away by itself.
  publish_params(published_params());
  start_service(
      "  monitor: {enabled: false}\n"
      "  collision: {threshold: 0.1, threshold_moving: 0.2, average_samples: 1, holdoff_s: 0.2, "
      "noise_sigmas: 0, "
      "predict_motion: false}\n");
  ASSERT_TRUE(
      wait_until([&] { return service_->stderr_text().find("L = 0.63 m") != std::string::npos; }, 10s));
  ASSERT_TRUE(arm_->wait_for_readers(1, 20s));
  ASSERT_TRUE(events_->wait_for_writers(1, 20s));
  EXPECT_FALSE(run_explained_motion(*states_, *arm_, *events_, 0.0, 0).empty());
}

TEST_F(ShapeService, LoadedBackendFollowsTheBaseOrientation) {
  // Gravity in the base wire frame: from the configured base orientation (90° about world y)
  // until an ArmState carries base_world, then from that. Expected shapes: the same
  // LoadedBackend in this process with R_base_worldᵀ·g_world.
  constexpr double kRhoA = 0.024;
  const Vec3 g_world(0.0, 0.0, -9.80665);
  const Eigen::Quaterniond q_cfg(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));
  start_service("  backend: loaded\n  line_density_kg_m: 0.024\n  base_orientation_world: [" +
                std::to_string(q_cfg.w()) + ", 0, " + std::to_string(q_cfg.y()) +
                ", 0]\n  monitor: {enabled: false}\n");
  auto expected = [&](const geometry::Mat3& R) {
    estimation::ShapeOptions o;
    o.line_density_kg_m = kRhoA;
    o.gravity_base = R.transpose() * g_world;
    estimation::LoadedBackend b(rod::WireParams{}, o);
    return b.estimate(kA);
  };
  auto max_err = [](const WireShape& s, const estimation::ShapeEstimate& e) {
    double m = 0.0;
    for (std::size_t i = 0; i < e.points.size(); ++i)
      m = std::max(m, (dds::from_point(s.points()[i]) - e.points[i]).norm());
    return m;
  };
  // The service parsed the quaternion from 6 printed digits: compare with that orientation.
  const Eigen::Quaterniond q_parsed(std::stod(std::to_string(q_cfg.w())), 0.0,
                                    std::stod(std::to_string(q_cfg.y())), 0.0);
  const auto e_cfg = expected(q_parsed.normalized().toRotationMatrix());
  ASSERT_TRUE(e_cfg.ok) << e_cfg.error;
  const auto s = roundtrip(kA);
  ASSERT_TRUE(s.has_value()) << service_->stderr_text();
  EXPECT_EQ(s->model(), "kirchhoff-loaded");
  ASSERT_EQ(s->points().size(), e_cfg.points.size());
  EXPECT_LT(max_err(*s, e_cfg), kSameModel);

  // The base turns (world identity: gravity −z in the base frame): the shape follows.
  wire_msgs::msg::ArmState arm;
  arm.base_world(dds::to_msg(geometry::Pose::Identity()));
  arm.b(dds::to_msg(geometry::Pose::Identity()));
  const auto e_id = expected(geometry::Mat3::Identity());
  ASSERT_TRUE(e_id.ok) << e_id.error;
  ASSERT_GT(max_err(*s, e_id), 1e-3) << "the two orientations must give different shapes";
  ASSERT_TRUE(wait_until(
      [&] {
        arm.header().stamp(dds::to_msg_time(dds::now_ns()));
        arm_->publish(arm);
        const auto t = roundtrip(kA, 200ms);
        return t && max_err(*t, e_id) < kSameModel;
      },
      10s))
      << service_->stderr_text();
}

#ifdef FTWIRE_HAVE_LEARNING
/// A small FC-NN trained here on analytic shapes of published_params() (random a around kA), saved
/// to `path`; its metadata carries the wire, as `ftwire learn train` writes it.
void train_small_model(const std::string& path) {
  learning::TrainingSet data;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  rod::ForwardOptions fo = estimation::AnalyticBackend::to_forward_options(estimation::ShapeOptions{});
  fo.points = 20;
  fo.stability = false;
  while (data.a.size() < 150) {
    Vec6 a = kA;
    for (int i = 0; i < 6; ++i) a(i) += 0.2 * std::abs(kA(i)) * n01(rng);
    const rod::ForwardResult r = rod::forward(published_params(), a, fo);
    if (!r.ok) continue;
    data.a.push_back(a);
    data.shapes.push_back(r.points);
  }
  learning::TrainOptions o;
  o.seed = 1;
  o.epochs = 40;
  o.hidden = 32;
  const rod::WireParams p = published_params();
  const nlohmann::json meta = {{"wire", {{"c", {p.c(0), p.c(1), p.c(2)}}, {"L", p.L}, {"radius", p.radius}}},
                               {"physics", {{"backend", "analytic"}}}};
  learning::TrainReport report;
  std::string error;
  const auto model = learning::Model::train(data, o, meta, report, error);
  ASSERT_TRUE(model) << error;
  ASSERT_FALSE(model->save(path).has_value());
}

/// backend: learned: the service publishes the shape of the model file, the same as the
/// LearnedBackend in this process (100 points resampled from the model's 20), named by kind.
TEST_F(ShapeService, LearnedBackendPublishesTheModelsShape) {
  const std::string model_path = temp_dir("shape-learned") + "/fcnn.pt";
  ASSERT_NO_FATAL_FAILURE(train_small_model(model_path));
  start_service("  backend: learned\n  model_file: " + model_path +
                "\n  stability: false\n  monitor: {enabled: false}\n  fusion: {enabled: false}\n");
  estimation::ShapeOptions so;
  so.stability = false;
  std::string error;
  const auto here = learning::LearnedBackend::load(model_path, so, error);
  ASSERT_TRUE(here) << error;
  const auto e = here->estimate(kA);
  ASSERT_TRUE(e.ok) << e.error;
  const auto s = roundtrip(kA);
  ASSERT_TRUE(s.has_value()) << service_->stderr_text();
  EXPECT_EQ(s->model(), "learned-fcnn");
  ASSERT_EQ(s->points().size(), e.points.size());
  double max_err = 0.0;
  for (std::size_t i = 0; i < e.points.size(); ++i)
    max_err = std::max(max_err, (dds::from_point(s->points()[i]) - e.points[i]).norm());
  EXPECT_LT(max_err, 1e-9) << "the same model file, the same shape";
  EXPECT_TRUE(s->point_std().empty()) << "a network has no point Jacobians";
  // It learned the wire: its tip is much closer to the analytic one of kA than the analytic tip
  // of a wrench 20 % off kA is (one training σ), and its length is the model's L.
  const auto fo = estimation::AnalyticBackend::to_forward_options(so);
  const rod::ForwardResult r = rod::forward(published_params(), kA, fo);
  const rod::ForwardResult off = rod::forward(published_params(), 1.2 * kA, fo);
  ASSERT_TRUE(r.ok && off.ok) << r.error << off.error;
  const double learned_err = (dds::from_point(s->points().back()) - r.points.back()).norm();
  const double spread = (off.points.back() - r.points.back()).norm();
  EXPECT_LT(learned_err, 0.25 * spread)
      << "tip " << learned_err << " m off; 20 % in a moves it " << spread << " m";
  EXPECT_NEAR(polyline_length(*s), 0.63, 0.02);
  EXPECT_NE(service_->stderr_text().find("model " + model_path), std::string::npos)
      << service_->stderr_text();
}
#endif

TEST(ShapeServiceConfig, LearnedBackendNeedsAModelFile) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"ftwire-shape:\n  backend: learned\n", "ftwire-shape.model_file"},
           {"ftwire-shape:\n  model_file: /nowhere.pt\n", "ftwire-shape.model_file"},
#ifdef FTWIRE_HAVE_LEARNING
           {"ftwire-shape:\n  backend: learned\n  model_file: /nowhere.pt\n", "ftwire-shape.model_file"},
#else
           {"ftwire-shape:\n  backend: learned\n  model_file: /nowhere.pt\n", "ftwire-shape.backend"},
#endif
       }) {
    const std::string path = write_config("shape-learned-bad", text);
    const auto [rc, err] = run_to_exit({binary("ftwire-shape"), "--config", path});
    EXPECT_EQ(rc, 2) << text << err;
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << err;
  }
}

TEST(ShapeServiceConfig, BadConfigIsOneLineNamingTheKeyAndExit2) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"ftwire-shape:\n  nominal: {length: -1}\n", "ftwire-shape.nominal.length"},
           {"ftwire-shape:\n  nominal: {c: [1, 2]}\n", "ftwire-shape.nominal.c"},
           {"ftwire-shape:\n  points: 1\n", "ftwire-shape.points"},
           {"ftwire-shape:\n  backend: magic\n", "ftwire-shape.backend"},
           {"ftwire-shape:\n  backend: loaded\n", "ftwire-shape.line_density_kg_m"},
           {"ftwire-shape:\n  line_density_kg_m: -1\n", "ftwire-shape.line_density_kg_m"},
           {"ftwire-shape:\n  gravity_world: [0, -9.8]\n", "ftwire-shape.gravity_world"},
           {"ftwire-shape:\n  base_orientation_world: [2, 0, 0, 0]\n", "ftwire-shape.base_orientation_world"},
           {"ftwire-shape:\n  monitor: {sustain: 1}\n", "ftwire-shape.monitor.sustain"},
           {"ftwire-shape:\n  collision: {noise_sigmas: -1}\n", "ftwire-shape.collision.noise_sigmas"},
           {"ftwire-shape:\n  collision: {noise_warmup_samples: 2.5}\n",
            "ftwire-shape.collision.noise_warmup_samples"},
           {"ftwire-shape:\n  collision: {max_wait_s: 0}\n", "ftwire-shape.collision.max_wait_s"},
           {"ftwire-shape:\n  collision: {prediction_filter: {type: magic}}\n",
            "ftwire-shape.collision.prediction_filter.type"},
           {"ftwire-shape:\n  collision: {prediction_filter: {type: butterworth2, cutoff_hz: 60}}\n",
            "ftwire-shape.collision.prediction_filter"}}) {
    const std::string path = write_config("shape-bad", text);
    const auto [rc, err] = run_to_exit({binary("ftwire-shape"), "--config", path});
    EXPECT_EQ(rc, 2) << text << err;
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << err;
  }
}

TEST(ShapeServiceSignals, SigtermExitsZero) {
  const std::string path = write_config("shape-sig", "dds:\n  domain_id: " + std::to_string(kDomain) + "\n");
  ChildProcess p({binary("ftwire-shape"), "--config", path});
  ASSERT_TRUE(wait_until([&] { return p.stderr_text().find("on DDS domain") != std::string::npos; }, 20s))
      << p.stderr_text();
  p.signal(SIGTERM);
  const auto rc = p.wait(10s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << p.stderr_text();
}

}  // namespace
}  // namespace ftwire::test
