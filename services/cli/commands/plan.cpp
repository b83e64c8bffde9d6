/// `ftwire plan`: plans a wire motion with ftwire-plan over DDS (or in-process with --local) and
/// writes a plan file that `ftwire track` executes.
///
///   ftwire plan --scene FILE [--start a] [--goal a | --goal-shape FILE] [--planner NAME]
///               [--time-limit s] [--waypoints N] [--out plan.json] [--local] [--domain N]
///
/// a: τ1,τ2,τ3,f1,f2,f3 (N·m, N, base wire frame). Without --start/--goal the scene file's
/// `problem:` section supplies them (and, with --local, the wire parameters, margin and
/// workspace). Goal shape FILE: JSON {"points": [[x,y,z], …]} (m, base wire frame, base first).
/// Plan file: {"waypoints": [{"a": [6], "b": [[4×4]] (row-major), "shape": [[x,y,z], …]}, …],
/// "planner", "planning_time" (s), "path_length" (normalised A metric), "scene": FILE}.
/// Over DDS the request carries the scene file's obstacles; ftwire-plan uses its own wire
/// parameters (latched WireParams or its nominal ones). Exit 0 on success, 1 with the reason on
/// a planning failure or no answer, 2 on bad input.
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../planning/scene_msg.hpp"
#include "command_registry.hpp"
#include "dds_options.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/planning/planner.hpp"
#include "ftwire/planning/problem.hpp"

namespace ftwire::cli {
namespace {

using json = nlohmann::json;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PlanOptions {
  DdsOptions dds;
  std::string scene_file;
  std::vector<double> start;
  std::vector<double> goal;
  std::string goal_shape_file;
  std::string planner;
  double time_limit = 0.0;
  unsigned waypoints = 0;
  std::string out = "plan.json";
  bool local = false;
  double discover_s = 10.0;
  double timeout_s = 0.0;  ///< 0: time limit (or 5 s) + 30 s
};

geometry::Vec6 vec6(const std::vector<double>& v) {
  geometry::Vec6 a;
  for (int i = 0; i < 6; ++i) a(i) = v[static_cast<std::size_t>(i)];
  return a;
}

std::vector<geometry::Vec3> read_shape(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read goal shape '" + path + "'");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError("'" + path + "': malformed JSON: " + e.what());
  }
  const char* key = j.contains("points") ? "points" : "shape";
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_array()) {
    throw InputError("'" + path + "' needs \"points\": [[x, y, z], ...]");
  }
  std::vector<geometry::Vec3> pts;
  for (const auto& p : j.at(key)) {
    if (!p.is_array() || p.size() != 3) throw InputError("'" + path + "': every point must be [x, y, z]");
    pts.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  if (pts.size() < 3) throw InputError("'" + path + "': a goal shape needs at least 3 points");
  return pts;
}

json pose_json(const geometry::Pose& b) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(b.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

json waypoint_json(const geometry::Vec6& a, const geometry::Pose& b,
                   const std::vector<geometry::Vec3>& shape) {
  json w;
  w["a"] = std::vector<double>(a.data(), a.data() + 6);
  w["b"] = pose_json(b);
  json s = json::array();
  for (const auto& p : shape) s.push_back({p.x(), p.y(), p.z()});
  w["shape"] = s;
  return w;
}

int write_plan(const PlanOptions& o, const json& waypoints, const std::string& planner, double planning_time,
               double path_length) {
  json j;
  j["waypoints"] = waypoints;
  j["planner"] = planner;
  j["planning_time"] = planning_time;
  j["path_length"] = path_length;
  j["scene"] = o.scene_file;
  std::ofstream f(o.out);
  if (!f || !(f << j.dump(1) << '\n')) {
    std::fprintf(stderr, "ftwire plan: cannot write '%s'\n", o.out.c_str());
    return 1;
  }
  std::printf("plan: %zu waypoints, planner %s, planning time %.3f s, length %.3f -> %s\n", waypoints.size(),
              planner.c_str(), planning_time, path_length, o.out.c_str());
  return 0;
}

int run_plan(const PlanOptions& o) {
  // Scene (+ problem section when start or goal are not given).
  collision::Scene scene;
  std::optional<planning::Problem> problem;
  const bool need_problem = o.start.empty() || (o.goal.empty() && o.goal_shape_file.empty()) || o.local;
  try {
    scene = collision::load_scene(o.scene_file);
    if (need_problem) {
      try {
        problem = planning::load_problem(o.scene_file);
      } catch (const collision::SceneError& e) {
        if (o.start.empty() || (o.goal.empty() && o.goal_shape_file.empty())) throw;
      }
    }
  } catch (const collision::SceneError& e) {
    std::fprintf(stderr, "ftwire plan: %s\n", e.what());
    return 2;
  }
  planning::PlanRequest q;
  q.start = o.start.empty() ? problem->start : vec6(o.start);
  std::vector<geometry::Vec3> goal_shape;
  try {
    if (!o.goal_shape_file.empty()) {
      goal_shape = read_shape(o.goal_shape_file);
      q.goal = planning::GoalSpec::from_shape(goal_shape);
    } else {
      q.goal = planning::GoalSpec::from_wrench(o.goal.empty() ? problem->goal : vec6(o.goal));
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "ftwire plan: %s\n", e.what());
    return 2;
  }
  q.planner = o.planner;
  q.time_limit = o.time_limit;

  if (o.local) {
    planning::PlannerConfig cfg = problem ? problem->config : planning::PlannerConfig{};
    cfg.waypoints = static_cast<int>(o.waypoints);
    rod::WireParams wire = problem ? problem->wire : rod::WireParams{};
    try {
      planning::WirePlanner planner(planning::make_rod_model(wire, 50), scene, cfg);
      const planning::PlanResult r = planner.plan(q);
      if (!r.ok()) {
        std::fprintf(stderr, "ftwire plan: %s: %s\n", planning::to_string(r.status), r.reason.c_str());
        return 1;
      }
      json ws = json::array();
      for (const auto& w : r.waypoints) ws.push_back(waypoint_json(w.a, w.b, w.shape));
      return write_plan(o, ws, r.planner, r.planning_time, r.path_length);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "ftwire plan: %s\n", e.what());
      return 2;
    }
  }

  wire_msgs::msg::PlanRequest req;
  req.start(dds::to_array(q.start));
  if (!goal_shape.empty()) {
    req.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_SHAPE);
    for (const auto& p : goal_shape) req.goal_shape().push_back(dds::to_point(p));
  } else {
    req.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
    req.goal_wrench(dds::to_array(q.goal.wrench));
  }
  req.use_latched_scene(false);
  req.scene(planning_service::to_msg(scene));
  req.time_limit(o.time_limit);
  req.planner(o.planner);
  req.waypoints(o.waypoints);
  auto participant = o.dds.make_participant("ftwire-cli-plan");
  dds::Requester<wire_msgs::msg::PlanRequestPubSubType, wire_msgs::msg::PlanResultPubSubType> requester(
      participant, dds::topics::kPlanRequest, dds::topics::kPlanResult, "ftwire-plan-cli");
  const auto discover = std::chrono::milliseconds(static_cast<long long>(1000 * o.discover_s));
  if (!requester.wait_for_peer(discover)) {
    std::fprintf(stderr, "ftwire plan: no ftwire-plan on DDS domain %d within %.1f s\n", o.dds.domain,
                 o.discover_s);
    return 1;
  }
  // Our reader matching ftwire-plan's writer does not mean its writer has matched our reader yet:
  // a fast answer (an invalid goal) could be lost. ftwire-plan answers a resend from its log.
  requester.set_resend_interval(std::chrono::seconds(1));
  const double wait_s = o.timeout_s > 0.0 ? o.timeout_s : (o.time_limit > 0.0 ? o.time_limit : 5.0) + 30.0;
  const auto reply = requester.call(req, std::chrono::milliseconds(static_cast<long long>(1000 * wait_s)));
  if (!reply) {
    std::fprintf(stderr, "ftwire plan: no answer from ftwire-plan within %.1f s\n", wait_s);
    return 1;
  }
  if (!reply->success()) {
    std::fprintf(stderr, "ftwire plan: %s\n", reply->reason().c_str());
    return 1;
  }
  json ws = json::array();
  for (const auto& w : reply->waypoints()) {
    std::vector<geometry::Vec3> shape;
    for (const auto& p : w.shape()) shape.push_back(dds::from_point(p));
    ws.push_back(waypoint_json(dds::from_array(w.a()), dds::from_msg(w.b()), shape));
  }
  return write_plan(o, ws, reply->planner(), reply->planning_time(), reply->path_length());
}

FTWIRE_COMMAND("plan", [](CLI::App& app) -> std::function<int()> {
  app.description("Plan a wire motion (ftwire-plan over DDS, or --local) and write a plan file");
  auto o = std::make_shared<PlanOptions>();
  o->dds.add_to(app);
  app.add_option("--scene", o->scene_file, "scene YAML (obstacles; its problem: section gives start/goal)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--start", o->start, "start wrench τ1,τ2,τ3,f1,f2,f3 (N·m, N, base wire frame)")
      ->delimiter(',')
      ->expected(6);
  auto* goal = app.add_option("--goal", o->goal, "goal wrench τ1,τ2,τ3,f1,f2,f3 (N·m, N, base wire frame)")
                   ->delimiter(',')
                   ->expected(6);
  app.add_option("--goal-shape", o->goal_shape_file, "JSON {\"points\": [[x,y,z],...]} (m, base wire frame)")
      ->excludes(goal);
  app.add_option("--planner", o->planner, "RRTstar (default), RRTConnect, PRMstar, BITstar");
  app.add_option("--time-limit", o->time_limit, "planning time limit, s (default: the planner's, 5 s)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--waypoints", o->waypoints, "number of waypoints (0: dense, every checked state)");
  app.add_option("--out", o->out, "plan file to write (default plan.json)");
  app.add_flag("--local", o->local, "plan in this process (no DDS) with the scene file's wire parameters");
  app.add_option("--discover", o->discover_s, "seconds to wait for ftwire-plan to appear")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--timeout", o->timeout_s, "seconds to wait for the answer (default: time limit + 30)")
      ->check(CLI::Range(0.0, 1e5));
  return [o] {
    try {
      return run_plan(*o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ftwire plan: %s\n", e.what());
      return 1;
    }
  };
});

}  // namespace
}  // namespace ftwire::cli
