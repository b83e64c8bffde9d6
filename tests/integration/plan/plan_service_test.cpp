/// ftwire-plan in its own process over real DDS: a narrow-passage plan whose every waypoint
/// re-validates with a fresh model and FCL checker; an invalid goal fails fast with its reason;
/// two concurrent requests with max_concurrent 1 are both answered (the second queued) and a
/// third is refused while the queue is full; the latched scene published before the service
/// started is used; a bad configuration exits 2 with one line; SIGTERM exits 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include "ftwire/collision/checker.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/planning/problem.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"
#include "ftwire/test/time_scale.hpp"
#include "scene_msg.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using wire_msgs::msg::PlanRequest;
using wire_msgs::msg::PlanResult;

std::string scene_path(const std::string& name) {
  return std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/" + name + ".yaml";
}

std::string write_config(const std::string& body) {
  const std::string path = temp_dir("plan") + "/plan.yaml";
  std::ofstream(path) << "dds:\n  domain_id: " << domain::kPlan << "\n" << body;
  return path;
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// The test's side of the wire: raw request writer and result reader (so the test controls the
/// request ids and sees every reply).
struct Client {
  std::shared_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::PlanRequestPubSubType>> requests;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>> results;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ScenePubSubType>> scene;

  Client() {
    dds::ParticipantConfig pc;
    pc.domain_id = domain::kPlan;
    pc.name = "plan-test";
    std::string error;
    participant = dds::Participant::create(pc, &error);
    if (!participant) throw std::runtime_error(error);
    scene = std::make_unique<dds::Publisher<wire_msgs::msg::ScenePubSubType>>(
        participant, dds::topics::kScene, dds::Role::kLatched);
    requests = std::make_unique<dds::Publisher<wire_msgs::msg::PlanRequestPubSubType>>(
        participant, dds::topics::kPlanRequest, dds::Role::kReliable);
    results = std::make_unique<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>>(
        participant, dds::topics::kPlanResult, dds::Role::kReliable);
  }
  /// Waits for the result of `id` (collecting others in `seen`).
  std::optional<PlanResult> wait(std::uint64_t id, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      for (auto& r : results->take_all()) {
        if (r.client() == "plan-test") seen[r.request_id()] = r;
      }
      if (auto it = seen.find(id); it != seen.end()) return it->second;
      std::this_thread::sleep_for(20ms);
    }
    return std::nullopt;
  }
  std::map<std::uint64_t, PlanResult> seen;
};

PlanRequest request(std::uint64_t id, const planning::Problem& p, const geometry::Vec6& goal) {
  PlanRequest q;
  q.request_id(id);
  q.client("plan-test");
  q.start(dds::to_array(p.start));
  q.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
  q.goal_wrench(dds::to_array(goal));
  q.use_latched_scene(true);
  q.time_limit(5.0 * time_scale());  // a sanitizer build plans several times slower
  return q;
}

/// Independent re-validation of every waypoint: the rod model and a fresh FCL checker.
void expect_waypoints_valid(const planning::Problem& p, const PlanResult& r) {
  ASSERT_GE(r.waypoints().size(), 2u);
  collision::CollisionChecker fcl(p.scene, {p.wire.radius, p.config.collision_margin});
  rod::ForwardOptions opt;
  opt.points = 50;
  opt.jacobian = true;
  opt.stability = true;
  opt.self_intersection = true;
  for (std::size_t k = 0; k < r.waypoints().size(); ++k) {
    const auto& w = r.waypoints()[k];
    const geometry::Vec6 a = dds::from_array(w.a());
    const auto f = rod::forward(p.wire, a, opt);
    ASSERT_TRUE(f.ok) << k;
    EXPECT_TRUE(f.stable) << "waypoint " << k;
    EXPECT_FALSE(f.singular) << "waypoint " << k;
    EXPECT_FALSE(f.self_intersecting) << "waypoint " << k;
    EXPECT_FALSE(fcl.in_collision(f.points, f.tip)) << "waypoint " << k;
    EXPECT_TRUE(p.config.workspace.contains(f.tip.translation())) << "waypoint " << k;
    EXPECT_LT((dds::from_msg(w.b()).matrix() - f.tip.matrix()).norm(), 1e-6) << "predicted b, waypoint " << k;
    ASSERT_EQ(w.shape().size(), f.points.size()) << k;
    EXPECT_LT((dds::from_point(w.shape().back()) - f.points.back()).norm(), 1e-9) << k;
  }
  EXPECT_LT(rod::distance(p.wire, dds::from_array(r.waypoints().front().a()), p.start), 1e-6);
  EXPECT_LT(rod::distance(p.wire, dds::from_array(r.waypoints().back().a()), p.goal), 1e-4);
}

const char* kServiceConfig =
    "ftwire-plan:\n"
    "  max_concurrent: 1\n"
    "  queue_size: 1\n"
    "  wire_c: [0.042, 0.055, 0.055]\n"
    "  wire_length: 0.82\n"
    "  wire_radius: 0.001\n"
    "  margin: 0.005\n"
    "  workspace_radius: 0.8036\n";  // the narrow-passage scene's: the arm's reach, 0.98 L

TEST(PlanService, LatchedSceneNarrowPassageInvalidGoalQueueAndSigterm) {
  const planning::Problem narrow = planning::load_problem(scene_path("narrow_passage"));
  const planning::Problem open = planning::load_problem(scene_path("open"));
  Client client;
  // The latched scene exists before the service starts: it must get it as a late joiner.
  ASSERT_TRUE(client.scene->publish(planning_service::to_msg(narrow.scene, 7)));

  ChildProcess service({binary("ftwire-plan"), "--config", write_config(kServiceConfig)});
  ASSERT_TRUE(client.requests->wait_for_readers(1, scaled(20s))) << service.stderr_text();
  ASSERT_TRUE(client.results->wait_for_writers(1, scaled(20s))) << service.stderr_text();
  // The scene reader is created before the request reader; give the latched sample a moment
  // (longer in a sanitizer build).
  std::this_thread::sleep_for(500ms * time_scale());

  // 1. A goal through post_left of the latched scene: a clear, fast failure, not a timeout.
  {
    const geometry::Vec6 bad = (geometry::Vec6() << 0, 0, 1.5 * narrow.wire.c(2), 0, 0, 0).finished();
    const auto t0 = std::chrono::steady_clock::now();
    client.requests->publish(request(11, narrow, bad));
    const auto r = client.wait(11, scaled(10s));
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(r.has_value()) << service.stderr_text();
    EXPECT_FALSE(r->success());
    EXPECT_NE(r->reason().find("invalid goal"), std::string::npos) << r->reason();
    EXPECT_NE(r->reason().find("post_left"), std::string::npos) << "latched scene not used: " << r->reason();
    EXPECT_EQ(r->reason().find("timeout"), std::string::npos) << r->reason();
    EXPECT_LT(dt, 3.0);
  }
  // 2. The narrow passage (default RRT*, dense waypoints): every waypoint re-validated here.
  {
    client.requests->publish(request(12, narrow, narrow.goal));
    const auto r = client.wait(12, scaled(30s));
    ASSERT_TRUE(r.has_value()) << service.stderr_text();
    ASSERT_TRUE(r->success()) << r->reason();
    EXPECT_EQ(r->planner(), "RRTstar");
    EXPECT_GT(r->planning_time(), 0.0);
    EXPECT_LT(r->planning_time(), 5.5 * time_scale());
    std::printf("narrow passage over DDS: %zu waypoints re-validated, planning time %.3f s\n",
                r->waypoints().size(), r->planning_time());
    expect_waypoints_valid(narrow, *r);
  }
  // 3. max_concurrent 1, queue_size 1: of three requests sent at once, the first (the narrow
  //    passage, ~0.5 s or more) is planned, the second queued and answered after it, the third
  //    refused at once.
  {
    PlanRequest first = request(21, narrow, narrow.goal);
    first.waypoints(20);
    client.requests->publish(first);
    for (std::uint64_t id : {22, 23}) {
      PlanRequest q = request(id, open, open.goal);
      q.use_latched_scene(false);
      q.scene(planning_service::to_msg(open.scene));
      q.planner("RRTConnect");
      q.waypoints(20);
      client.requests->publish(q);
    }
    const auto r23 = client.wait(23, scaled(10s));
    ASSERT_TRUE(r23.has_value());
    EXPECT_FALSE(r23->success());
    EXPECT_NE(r23->reason().find("queue full"), std::string::npos) << r23->reason();
    const auto r21 = client.wait(21, scaled(30s));
    const auto r22 = client.wait(22, scaled(30s));
    ASSERT_TRUE(r21.has_value() && r22.has_value()) << service.stderr_text();
    EXPECT_TRUE(r21->success()) << r21->reason();
    EXPECT_TRUE(r22->success()) << r22->reason();
    EXPECT_EQ(r21->request_id(), 21u);
    EXPECT_EQ(r22->request_id(), 22u);
    EXPECT_EQ(r21->client(), "plan-test");
    EXPECT_GE(r21->waypoints().size(), 20u);  // 20, or the dense fallback
    EXPECT_EQ(r22->waypoints().size(), 20u);
    expect_waypoints_valid(narrow, *r21);
    expect_waypoints_valid(open, *r22);
  }
  // 4. SIGTERM: clean exit 0.
  service.signal(SIGTERM);
  const auto rc = service.wait(scaled(20s));
  ASSERT_TRUE(rc.has_value()) << "ftwire-plan did not stop on SIGTERM";
  EXPECT_EQ(*rc, 0) << service.stderr_text();
}

TEST(PlanService, BadConfigurationExits2WithOneLine) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"ftwire-plan:\n  max_concurrent: 0\n", "ftwire-plan.max_concurrent"},
           {"ftwire-plan:\n  planner: AStar\n", "ftwire-plan.planner"},
           {"ftwire-plan:\n  max_concurent: 2\n", "ftwire-plan.max_concurent"},
           {"ftwire-plan:\n  scene_file: /nonexistent.yaml\n", "ftwire-plan.scene_file"},
           {"ftwire-plan:\n  model: heavy\n", "ftwire-plan.model"},
           {"ftwire-plan:\n  model: loaded\n", "ftwire-plan.line_density_kg_m"},
           {"ftwire-plan:\n  model: loaded\n  line_density_kg_m: 0.02\n  gravity_base: [0, 0]\n",
            "ftwire-plan.gravity_base"}}) {
    ChildProcess p({binary("ftwire-plan"), "--config", write_config(text)});
    const auto rc = p.wait(scaled(20s));
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2) << text;
    EXPECT_EQ(count_lines(p.stderr_text()), 1) << p.stderr_text();
    EXPECT_NE(p.stderr_text().find(key), std::string::npos) << p.stderr_text();
  }
}

TEST(PlanService, CliPlansOverDds) {
  if (!std::ifstream(binary("ftwire"))) GTEST_SKIP() << "ftwire CLI not built";
  ChildProcess service({binary("ftwire-plan"), "--config", write_config(kServiceConfig)});
  const std::string out = temp_dir("plan-cli") + "/plan.json";
  ChildProcess cli({binary("ftwire"), "plan", "--scene", scene_path("open"), "--planner", "RRTConnect",
                    "--waypoints", "10", "--out", out, "--domain", std::to_string(domain::kPlan)});
  ASSERT_EQ(cli.wait(scaled(60s)), 0) << cli.stderr_text() << service.stderr_text();
  std::ifstream f(out);
  ASSERT_TRUE(f.good());
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"waypoints\""), std::string::npos);
  EXPECT_NE(text.find("\"planning_time\""), std::string::npos);
  // An invalid goal: exit 1 with the reason.
  ChildProcess bad({binary("ftwire"), "plan", "--scene", scene_path("narrow_passage"), "--goal",
                    "0,0,0.0825,0,0,0", "--out", out, "--domain", std::to_string(domain::kPlan)});
  ASSERT_EQ(bad.wait(scaled(60s)), 1);
  EXPECT_NE(bad.stderr_text().find("invalid goal"), std::string::npos) << bad.stderr_text();
}

}  // namespace
}  // namespace ftwire::test
