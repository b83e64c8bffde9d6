/// `ftwire goto | track | stop`: task requests to ftwire-arm (TaskRequest on rt/wire/task/request,
/// TaskStatus back on rt/wire/task/status), with a progress line per step.
///
///   ftwire goto --wrench τ1,τ2,τ3,f1,f2,f3 [--gain K] [--tolerance ε] [--max-steps N] [--open-loop]
///   ftwire goto --shape FILE          FILE: {"points"|"markers": [[x,y,z],…], "ordered": b,
///                                           "c": [3], "L": x} (c, L optional: --wire-c, --wire-length)
///   ftwire track --plan FILE [--open-loop]
///                                     FILE: {"waypoints": [{"a": [6], "b": [[4×4]], "shape": [[x,y,z],…]},
///                                     …]}
///                                     ("b" row-major, base wire frame, m; "b" and "shape" optional,
///                                     the layout of `ftwire model forward`'s "tip" and "points")
///   ftwire stop
///
/// Exit codes: 0 task succeeded; 1 task stopped, failed or rejected (the reason is printed);
/// 2 bad arguments or input file; 3 no ftwire-arm answered on the domain (or middleware error).
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "command_registry.hpp"
#include "dds_options.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/rod/shape_fit.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::json;
namespace C = wire_msgs::msg::TaskRequest_Constants;
namespace S = wire_msgs::msg::TaskStatus_Constants;
using Requester = dds::Requester<wire_msgs::msg::TaskRequestPubSubType, wire_msgs::msg::TaskStatusPubSubType>;

constexpr int kExitTask = 1;
constexpr int kExitInput = 2;
constexpr int kExitNoPeer = 3;

/// Bad argument or input file: exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TaskOptions {
  DdsOptions dds;
  std::vector<double> wrench;  ///< N·m, N (torque first)
  std::string shape_file;
  std::string plan_file;
  std::vector<double> wire_c{0.042, 0.055, 0.055};  ///< N·m² (shape fit only)
  double wire_length = 0.82;                        ///< m (shape fit only)
  double gain = 0.0;                                ///< 0 = ftwire-arm's default
  double tolerance = 0.0;                           ///< 0 = default
  unsigned max_steps = 0;                           ///< 0 = default
  bool open_loop = false;
  double timeout_s = 600.0;  ///< whole task
  double discover_s = 10.0;  ///< waiting for ftwire-arm to appear
  bool quiet = false;
};

const char* state_name(std::uint8_t s) {
  switch (s) {
    case S::ACCEPTED:
      return "accepted";
    case S::RUNNING:
      return "running";
    case S::SUCCEEDED:
      return "succeeded";
    case S::STOPPED:
      return "stopped";
    case S::FAILED:
      return "failed";
    case S::REJECTED:
      return "rejected";
    default:
      return "?";
  }
}

bool terminal(std::uint8_t s) {
  return s == S::SUCCEEDED || s == S::STOPPED || s == S::FAILED || s == S::REJECTED;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw InputError("'" + path + "' is not valid JSON: " + e.what());
  }
}

double finite_number(const json& j, const std::string& what) {
  if (!j.is_number()) throw InputError(what + " must be a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InputError(what + " must be finite");
  return x;
}

std::vector<double> numbers(const json& j, std::size_t n, const std::string& what) {
  if (!j.is_array() || (n != 0 && j.size() != n)) {
    throw InputError(what + " must be an array of " + std::to_string(n) + " numbers");
  }
  std::vector<double> v;
  v.reserve(j.size());
  for (const auto& x : j) v.push_back(finite_number(x, what));
  return v;
}

std::vector<geometry::Vec3> points(const json& j, const std::string& what) {
  if (!j.is_array()) throw InputError(what + " must be an array of [x, y, z]");
  std::vector<geometry::Vec3> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const auto p = numbers(j[k], 3, what + "[" + std::to_string(k) + "]");
    out.emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

std::array<double, 6> to_array6(const std::vector<double>& v) {
  std::array<double, 6> a{};
  for (std::size_t i = 0; i < 6; ++i) a[i] = v.at(i);
  return a;
}

/// Goal wrench from a shape file by rod::fit_shape.
std::array<double, 6> wrench_from_shape(const TaskOptions& o) {
  const json j = read_json(o.shape_file);
  const bool has_points = j.contains("points");
  if (!has_points && !j.contains("markers"))
    throw InputError("'" + o.shape_file + "' needs \"points\" or \"markers\"");
  const auto pts = points(j.at(has_points ? "points" : "markers"), has_points ? "points" : "markers");
  if (pts.size() < 3) throw InputError("a shape needs at least 3 points");
  rod::WireParams p;
  const auto c = j.contains("c") ? numbers(j.at("c"), 3, "c") : o.wire_c;
  if (c.size() != 3) throw InputError("--wire-c needs 3 numbers");
  p.c = geometry::Vec3(c[0], c[1], c[2]);
  p.L = j.contains("L") ? finite_number(j.at("L"), "L") : o.wire_length;
  if (auto e = p.validate()) throw InputError("wire parameters: " + *e);
  rod::FitOptions fo;
  fo.ordered = j.contains("ordered") ? j.at("ordered").get<bool>() : has_points;
  const rod::FitResult fit = rod::fit_shape(p, pts, fo);
  if (!fit.ok) throw InputError("shape fit failed: " + fit.error);
  if (!o.quiet) {
    std::printf(
        "shape fit: rms %.2f mm over %zu points in %.2f s, goal a = [%.5g, %.5g, %.5g, %.5g, %.5g, %.5g]\n",
        fit.rms * 1e3, pts.size(), fit.seconds, fit.a(0), fit.a(1), fit.a(2), fit.a(3), fit.a(4), fit.a(5));
  }
  return dds::to_array(fit.a);
}

/// Waypoints of a plan file.
std::vector<wire_msgs::msg::Waypoint> read_plan(const std::string& path) {
  const json j = read_json(path);
  if (!j.contains("waypoints") || !j.at("waypoints").is_array() || j.at("waypoints").empty()) {
    throw InputError("'" + path + "' needs a non-empty \"waypoints\" array");
  }
  std::vector<wire_msgs::msg::Waypoint> out;
  const auto& ws = j.at("waypoints");
  for (std::size_t k = 0; k < ws.size(); ++k) {
    const std::string w = "waypoints[" + std::to_string(k) + "]";
    if (!ws[k].contains("a")) throw InputError(w + " needs \"a\"");
    wire_msgs::msg::Waypoint wp;
    wp.a(to_array6(numbers(ws[k].at("a"), 6, w + ".a")));
    if (ws[k].contains("b")) {
      const auto& b = ws[k].at("b");
      if (!b.is_array() || b.size() != 4) throw InputError(w + ".b must be a 4x4 matrix (row-major rows)");
      geometry::Pose T = geometry::Pose::Identity();
      for (std::size_t r = 0; r < 4; ++r) {
        const auto row = numbers(b[r], 4, w + ".b");
        for (std::size_t c = 0; c < 4; ++c) T.matrix()(static_cast<int>(r), static_cast<int>(c)) = row[c];
      }
      wp.b(dds::to_msg(T));
    } else {
      wp.b().orientation().w(1.0);
    }
    if (ws[k].contains("shape")) {
      for (const auto& p : points(ws[k].at("shape"), w + ".shape")) wp.shape().push_back(dds::to_point(p));
    }
    out.push_back(std::move(wp));
  }
  return out;
}

/// Sends one request and prints its progress; returns the exit code.
int call(const TaskOptions& o, wire_msgs::msg::TaskRequest req, const std::string& what) {
  auto participant = o.dds.make_participant("ftwire-cli");
  Requester requester(participant, dds::topics::kTaskRequest, dds::topics::kTaskStatus, "ftwire-cli",
                      dds::Role::kCommand);
  if (!requester.wait_for_peer(std::chrono::milliseconds(static_cast<long>(o.discover_s * 1000)))) {
    std::fprintf(stderr, "ftwire %s: no ftwire-arm on DDS domain %d within %.1f s\n", what.c_str(),
                 o.dds.domain, o.discover_s);
    return kExitNoPeer;
  }
  // Our side has matched ftwire-arm's endpoints; give its side (its status writer discovering our
  // reader) a moment too, or a reply sent at once (a rejection) could miss this volatile reader.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  req.header().stamp(dds::to_msg_time(dds::now_ns()));
  req.gain(o.gain);
  req.tolerance(o.tolerance);
  req.max_steps(o.max_steps);
  const auto observer = [&](const wire_msgs::msg::TaskStatus& s) {
    if (o.quiet || terminal(s.state())) return;
    std::printf("%-9s step %4u  waypoint %3u  progress %5.1f %%  error %.4f\n", state_name(s.state()),
                s.step(), s.waypoint(), 100.0 * s.progress(), s.error());
    std::fflush(stdout);
  };
  const auto reply = requester.call(
      req, std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1000)),
      [](const wire_msgs::msg::TaskStatus& s) { return terminal(s.state()); }, observer);
  if (!reply) {
    std::fprintf(stderr, "ftwire %s: no final status within %.0f s\n", what.c_str(), o.timeout_s);
    return kExitNoPeer;
  }
  if (reply->state() == S::SUCCEEDED) {
    if (std::isfinite(reply->error())) {
      std::printf("succeeded: error %.4f after %u steps\n", reply->error(), reply->step());
    } else {
      std::printf("succeeded%s%s\n", reply->reason().empty() ? "" : ": ", reply->reason().c_str());
    }
    return 0;
  }
  std::fprintf(stderr, "ftwire %s: %s: %s (error %.4f, step %u)\n", what.c_str(), state_name(reply->state()),
               reply->reason().c_str(), reply->error(), reply->step());
  return kExitTask;
}

int run_goto(const TaskOptions& o) {
  wire_msgs::msg::TaskRequest req;
  req.kind(o.open_loop ? C::OPEN_LOOP : C::GOTO);
  try {
    if (!o.wrench.empty() == !o.shape_file.empty())
      throw InputError("give exactly one of --wrench and --shape");
    if (!o.wrench.empty()) {
      if (o.wrench.size() != 6) throw InputError("--wrench needs 6 numbers τ1,τ2,τ3,f1,f2,f3 (N·m, N)");
      for (double x : o.wrench) {
        if (!std::isfinite(x)) throw InputError("--wrench values must be finite");
      }
      req.goal_wrench(to_array6(o.wrench));
    } else {
      req.goal_wrench(wrench_from_shape(o));
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "ftwire goto: %s\n", e.what());
    return kExitInput;
  }
  return call(o, req, "goto");
}

int run_track(const TaskOptions& o) {
  wire_msgs::msg::TaskRequest req;
  req.kind(o.open_loop ? C::OPEN_LOOP : C::TRACK);
  try {
    req.path(read_plan(o.plan_file));
    req.goal_wrench(req.path().back().a());
  } catch (const InputError& e) {
    std::fprintf(stderr, "ftwire track: %s\n", e.what());
    return kExitInput;
  }
  return call(o, req, "track");
}

int run_stop(const TaskOptions& o) {
  wire_msgs::msg::TaskRequest req;
  req.kind(C::STOP);
  return call(o, req, "stop");
}

void add_common(CLI::App& app, TaskOptions& o) {
  o.dds.add_to(app);
  app.add_option("--timeout", o.timeout_s, "seconds to wait for the task's end")->check(CLI::Range(0.1, 1e6));
  app.add_option("--discover", o.discover_s, "seconds to wait for ftwire-arm to appear")
      ->check(CLI::Range(0.1, 600.0));
  app.add_flag("-q,--quiet", o.quiet, "no progress lines");
}

void add_controller(CLI::App& app, TaskOptions& o) {
  app.add_option("--gain", o.gain, "controller gain K, 0 < K < 2 (default: ftwire-arm's, 0.2)");
  app.add_option("--tolerance", o.tolerance,
                 "success tolerance ε, normalised A metric (default: ftwire-arm's)");
  app.add_option("--max-steps", o.max_steps, "step budget (default: ftwire-arm's)");
  app.add_flag("--open-loop", o.open_loop, "execute the model's predicted poses without feedback (baseline)");
}

FTWIRE_COMMAND("goto", [](CLI::App& app) -> std::function<int()> {
  app.description("Reach a goal wrench (or a goal shape) in closed loop with ftwire-arm");
  auto o = std::make_shared<TaskOptions>();
  add_common(app, *o);
  add_controller(app, *o);
  app.add_option("--wrench", o->wrench, "goal wrench τ1,τ2,τ3,f1,f2,f3 (N·m, N, base wire frame)")
      ->delimiter(',')
      ->expected(6);
  app.add_option("--shape", o->shape_file, "JSON file with \"points\" or \"markers\" (m, base wire frame)");
  app.add_option("--wire-c", o->wire_c, "stiffness c1,c2,c3 for the shape fit (N·m²)")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--wire-length", o->wire_length, "length L for the shape fit (m)");
  return [o] { return run_goto(*o); };
});

FTWIRE_COMMAND("track", [](CLI::App& app) -> std::function<int()> {
  app.description("Track a planned path of waypoints in A with ftwire-arm");
  auto o = std::make_shared<TaskOptions>();
  add_common(app, *o);
  add_controller(app, *o);
  app.add_option("--plan", o->plan_file,
                 "plan JSON: {\"waypoints\": [{\"a\": [6], \"b\": [[4x4]], \"shape\": …}]}")
      ->required();
  return [o] { return run_track(*o); };
});

FTWIRE_COMMAND("stop", [](CLI::App& app) -> std::function<int()> {
  app.description("Halt ftwire-arm at once (the arm holds its current pose)");
  auto o = std::make_shared<TaskOptions>();
  add_common(app, *o);
  return [o] { return run_stop(*o); };
});

}  // namespace
}  // namespace ftwire::cli
