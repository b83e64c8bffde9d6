#include "plan_service.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include "ftwire/collision/checker.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/planning/planner_factory.hpp"
#include "ftwire/planning/pose_map.hpp"
#include "scene_msg.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include "ftwire/learning/goal_encoder.hpp"
#include "ftwire/learning/pose_model.hpp"
#endif

namespace ftwire::planning_service {

PlanServiceConfig parse_config(const config::Config& s) {
  s.allow_only({"max_concurrent", "queue_size", "wire_c", "wire_length", "wire_radius", "model_points",
                "scene_file", "planner", "time_limit", "refine_time", "margin", "motion_resolution",
                "workspace_radius", "seed", "model", "line_density_kg_m", "gravity_base", "goal_encoder",
                "pose_model"});
  PlanServiceConfig c;
  c.max_concurrent = static_cast<int>(s.number("max_concurrent", c.max_concurrent, 1, 16));
  c.queue_size = static_cast<int>(s.number("queue_size", c.queue_size, 0, 1000));
  const auto wc = s.numbers("wire_c", 3, {c.wire.c(0), c.wire.c(1), c.wire.c(2)});
  c.wire.c = geometry::Vec3(wc[0], wc[1], wc[2]);
  c.wire.L = s.number("wire_length", c.wire.L, 1e-3, 100.0);
  c.wire.radius = s.number("wire_radius", c.wire.radius, 1e-5, 0.1);
  if (auto e = c.wire.validate()) throw s.error("wire_c", *e);
  c.model_points = static_cast<int>(s.number("model_points", c.model_points, 10, 1000));
  c.model = s.get<std::string>("model", c.model);
  if (c.model != "rod" && c.model != "loaded")
    throw s.error("model", "must be 'rod' or 'loaded' (got '" + c.model + "')");
  c.line_density_kg_m = s.number("line_density_kg_m", c.line_density_kg_m, 0.0, 100.0);
  const auto g = s.numbers("gravity_base", 3, {c.gravity_base.x(), c.gravity_base.y(), c.gravity_base.z()});
  c.gravity_base = geometry::Vec3(g[0], g[1], g[2]);
  if (c.model == "loaded" && !(c.line_density_kg_m > 0.0))
    throw s.error("line_density_kg_m", "the loaded model needs the wire's line density (kg/m, > 0)");
  c.scene_file = s.get<std::string>("scene_file", "");
  if (!c.scene_file.empty()) {
    try {
      (void)collision::load_scene(c.scene_file);
    } catch (const collision::SceneError& e) {
      throw s.error("scene_file", e.what());
    }
  }
  c.goal_encoder = s.get<std::string>("goal_encoder", "");
  c.pose_model = s.get<std::string>("pose_model", "");
#ifndef FTWIRE_HAVE_LEARNING
  const char* learned = !c.goal_encoder.empty() ? "goal_encoder"
                        : !c.pose_model.empty() ? "pose_model"
                                                : nullptr;
  if (learned != nullptr)
    throw s.error(learned,
                  "not available in this build (configured without LibTorch: FTWIRE_WITH_TORCH=OFF)");
#endif
  auto& p = c.planner;
  p.planner = s.get<std::string>("planner", p.planner);
  bool known = false;
  for (const auto& n : planning::planner_names()) known = known || n == p.planner;
  if (!known) throw s.error("planner", "unknown planner '" + p.planner + "'");
  p.time_limit = s.number("time_limit", p.time_limit, 0.01, 3600.0);
  p.refine_time = s.number("refine_time", p.refine_time, 0.0, 3600.0);
  p.collision_margin = s.number("margin", p.collision_margin, 0.0, 1.0);
  p.motion_resolution = s.number("motion_resolution", p.motion_resolution, 1e-4, 10.0);
  const double ws = s.number("workspace_radius", 0.0, 0.0, 100.0);
  if (ws > 0.0) {
    p.workspace.kind = planning::Workspace::Kind::kSphere;
    p.workspace.radius = ws;
  }
  p.seed = static_cast<std::uint32_t>(s.number("seed", p.seed, 0, 4294967295.0));
  if (auto e = p.validate()) throw s.error("planner", *e);
  return c;
}

std::string PlanService::describe() const {
  return "consumes " + std::string(dds::topics::kPlanRequest) + ", " + std::string(dds::topics::kScene) +
         " (latched), " + std::string(dds::topics::kParams) + " (latched); produces " +
         std::string(dds::topics::kPlanResult) + "; " + std::to_string(cfg_.max_concurrent) +
         " worker(s), queue " + std::to_string(cfg_.queue_size) + ", default planner " +
         cfg_.planner.planner + ", goal shapes by " +
         (cfg_.goal_encoder.empty() ? "shape fit" : "encoder " + cfg_.goal_encoder) + ", gripper poses by " +
         (cfg_.pose_model.empty() ? "the wire model" : "lambda " + cfg_.pose_model);
}

void PlanService::add_options(CLI::App& app) {
  app.add_option_function<int>(
         "--max-concurrent", [this](int n) { flag_max_concurrent_ = n; },
         "requests planned concurrently (overrides ftwire-plan.max_concurrent)")
      ->check(CLI::Range(1, 16));
}

namespace {
/// A learned model trained on another wire than the configured one still works for that wire
/// only: said once at start.
[[maybe_unused]] void warn_other_wire(const char* key, const rod::WireParams& w, const rod::WireParams& cfg) {
  if ((w.c - cfg.c).cwiseAbs().maxCoeff() > 0.05 * cfg.c.maxCoeff() || std::abs(w.L - cfg.L) > 0.05 * cfg.L)
    spdlog::warn(
        "ftwire-plan: {} was trained on c = ({}, {}, {}) N·m², L = {} m, not the configured wire: "
        "its answers are for that wire",
        key, w.c(0), w.c(1), w.c(2), w.L);
}
}  // namespace

void PlanService::configure(const config::Config& section) {
  cfg_ = parse_config(section);
  if (flag_max_concurrent_) cfg_.max_concurrent = *flag_max_concurrent_;
  params_ = cfg_.wire;
  if (!cfg_.scene_file.empty()) {
    file_scene_ = std::make_shared<const collision::Scene>(collision::load_scene(cfg_.scene_file));
  }
#ifdef FTWIRE_HAVE_LEARNING
  encoder_.reset();
  if (!cfg_.goal_encoder.empty()) {
    std::string error;
    auto e = learning::GoalEncoder::load(cfg_.goal_encoder, error);
    if (!e) throw section.error("goal_encoder", error);
    warn_other_wire("goal_encoder", e->wire(), cfg_.wire);
    encoder_ = std::move(e);
  }
  pose_model_.reset();
  if (!cfg_.pose_model.empty()) {
    std::string error;
    auto m = learning::PoseModel::load(cfg_.pose_model, error);
    if (!m) throw section.error("pose_model", error);
    warn_other_wire("pose_model", m->wire(), cfg_.wire);
    pose_model_ = std::move(m);
  }
#endif
  // OMPL's seed is process-wide and must be set before any OMPL RNG exists (config.hpp).
  planning::seed_ompl(cfg_.planner.seed);
}

void PlanService::start(service::Context& ctx) {
  ctx_ = &ctx;
  auto p = ctx.participant;
  results_ = std::make_unique<dds::Publisher<wire_msgs::msg::PlanResultPubSubType>>(
      p, dds::topics::kPlanResult, dds::Role::kReliable);
  scene_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ScenePubSubType>>(
      p, dds::topics::kScene, dds::Role::kLatched,
      [this](const wire_msgs::msg::Scene& m, const dds::SampleMeta&) {
        try {
          auto s = std::make_shared<const collision::Scene>(
              from_msg(m, "scene revision " + std::to_string(m.revision())));
          spdlog::info("ftwire-plan: scene revision {} ({} obstacles)", m.revision(), s->obstacles.size());
          std::lock_guard lock(state_mutex_);
          latched_scene_ = std::move(s);
        } catch (const std::exception& e) {
          spdlog::warn("ftwire-plan: ignoring invalid scene: {}", e.what());
        }
      });
  params_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>>(
      p, dds::topics::kParams, dds::Role::kLatched,
      [this](const wire_msgs::msg::WireParams& m, const dds::SampleMeta&) {
        rod::WireParams w = cfg_.wire;  // radius is not identified: keep the configured one
        w.c = geometry::Vec3(m.c()[0], m.c()[1], m.c()[2]);
        w.L = m.length();
        if (auto e = w.validate()) {
          spdlog::warn("ftwire-plan: ignoring invalid WireParams ({}): {}", m.method(), *e);
          return;
        }
        std::lock_guard lock(state_mutex_);
        params_ = w;
        params_source_ = "WireParams (" + m.method() + ")";
      });
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = false;
  }
  for (int i = 0; i < cfg_.max_concurrent; ++i) workers_.emplace_back([this] { worker(); });
  requests_ = std::make_unique<dds::Subscriber<wire_msgs::msg::PlanRequestPubSubType>>(
      p, dds::topics::kPlanRequest, dds::Role::kReliable,
      [this](const Request& r, const dds::SampleMeta&) { on_request(r); });
}

void PlanService::stop() {
  requests_.reset();  // no new requests
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  for (auto& t : workers_) t.join();  // a running plan ends within its time limit
  workers_.clear();
  for (const auto& req : queue_) {
    Result r;
    r.success(false);
    r.reason("refused: ftwire-plan is shutting down");
    reply(std::move(r), req);
  }
  queue_.clear();
  params_sub_.reset();
  scene_sub_.reset();
  results_.reset();
}

void PlanService::on_request(const Request& req) {
  if (ctx_ != nullptr) ctx_->health->count_in();
  if (!request_log_.admit(req, *results_)) return;
  std::unique_lock lock(queue_mutex_);
  const int waiting = static_cast<int>(queue_.size());
  const int idle = cfg_.max_concurrent - busy_;
  if (stopping_ || waiting - idle >= cfg_.queue_size) {
    const std::string why = stopping_ ? "refused: ftwire-plan is shutting down"
                                      : "refused: queue full (" + std::to_string(busy_) + " planning, " +
                                            std::to_string(waiting) + " queued; max_concurrent " +
                                            std::to_string(cfg_.max_concurrent) + ", queue_size " +
                                            std::to_string(cfg_.queue_size) + ")";
    lock.unlock();
    spdlog::warn("ftwire-plan: request {} from {}: {}", req.request_id(), req.client(), why);
    Result r;
    r.success(false);
    r.reason(why);
    reply(std::move(r), req);
    return;
  }
  queue_.push_back(req);
  lock.unlock();
  queue_cv_.notify_one();
}

void PlanService::worker() {
  for (;;) {
    Request req;
    {
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      req = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
    }
    Result r;
    try {
      r = serve(req);
    } catch (const std::exception& e) {
      r = Result();
      r.success(false);
      r.reason(std::string("internal error: ") + e.what());
    }
    reply(std::move(r), req);
    std::lock_guard lock(queue_mutex_);
    --busy_;
  }
}

PlanService::Result PlanService::serve(const Request& req) {
  Result out;
  out.success(false);
  std::shared_ptr<const collision::Scene> scene;
  rod::WireParams params;
  std::string params_source;
  {
    std::lock_guard lock(state_mutex_);
    params = params_;
    params_source = params_source_;
    scene = req.use_latched_scene() ? (latched_scene_ ? latched_scene_ : file_scene_) : nullptr;
  }
  if (req.use_latched_scene() && !scene) {
    out.reason("invalid request: no scene received on " + std::string(dds::topics::kScene) +
               " and no ftwire-plan.scene_file configured");
    return out;
  }
  if (!req.use_latched_scene()) {
    try {
      scene = std::make_shared<const collision::Scene>(from_msg(req.scene(), "request scene"));
    } catch (const std::exception& e) {
      out.reason(std::string("invalid request: ") + e.what());
      return out;
    }
  }
  planning::PlannerConfig pc = cfg_.planner;
  if (req.waypoints() == 1) {
    out.reason("invalid request: waypoints must be 0 (dense) or >= 2");
    return out;
  }
  pc.waypoints = static_cast<int>(req.waypoints());
  planning::PlanRequest q;
  q.start = dds::from_array(req.start());
  q.planner = req.planner();
  q.time_limit = req.time_limit();
  const bool shape_goal = req.goal_kind() == wire_msgs::msg::PlanRequest_Constants::GOAL_SHAPE;
  auto model = cfg_.model == "loaded" ? planning::make_loaded_rod_model(params, cfg_.line_density_kg_m,
                                                                        cfg_.gravity_base, cfg_.model_points)
                                      : planning::make_rod_model(params, cfg_.model_points);
#ifdef FTWIRE_HAVE_LEARNING
  if (pose_model_) {
    std::shared_ptr<const learning::PoseModel> lambda = pose_model_;
    model = planning::with_pose_map(
        std::move(model),
        [lambda](const geometry::Vec6& a, geometry::Pose& b, std::string& why) {
          return lambda->pose(a, b, why);
        },
        lambda->name());
  }
#endif
  // Which goal a shape became: "shape fit" or "encoder sncae FILE" (PlanResult.reason, log).
  std::string goal_source;
  if (shape_goal) {
    std::vector<geometry::Vec3> pts;
    pts.reserve(req.goal_shape().size());
    for (const auto& p : req.goal_shape()) pts.push_back(dds::from_point(p));
    if (encoder_) {
      std::string why;
      if (!encode_goal(pts, *model, *scene, pc, q.goal, goal_source, why)) {
        out.reason("invalid goal: " + why + " (goal: " + goal_source + ")");
        spdlog::info("ftwire-plan: request {} failed: {}", req.request_id(), out.reason());
        return out;
      }
    } else {
      goal_source = "shape fit";
      q.goal = planning::GoalSpec::from_shape(std::move(pts));
    }
  } else if (req.goal_kind() == wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH) {
    q.goal = planning::GoalSpec::from_wrench(dds::from_array(req.goal_wrench()));
  } else {
    out.reason("invalid request: unknown goal_kind " + std::to_string(req.goal_kind()));
    return out;
  }
  spdlog::info("ftwire-plan: request {} from {}: planner {}, {} obstacles, params {}, goal {}",
               req.request_id(), req.client(), q.planner.empty() ? pc.planner : q.planner,
               scene->obstacles.size(), params_source, shape_goal ? goal_source : "wrench");
  planning::WirePlanner planner(std::move(model), *scene, pc);
  const planning::PlanResult r = planner.plan(q);
  out.planner(r.planner);
  out.planning_time(r.planning_time);
  out.path_length(r.path_length);
  if (!r.ok()) {
    out.reason(std::string(planning::to_string(r.status)) + ": " + r.reason +
               (shape_goal ? " (goal: " + goal_source + ")" : ""));
    spdlog::info("ftwire-plan: request {} failed in {:.3f} s: {}", req.request_id(), r.total_time,
                 out.reason());
    return out;
  }
  out.success(true);
  if (shape_goal) out.reason("goal: " + goal_source);  // a wrench goal keeps the empty reason
  out.waypoints().reserve(r.waypoints.size());
  for (const auto& w : r.waypoints) out.waypoints().push_back(to_msg(w));
  spdlog::info("ftwire-plan: request {} planned in {:.3f} s ({:.3f} s total): {} waypoints, length {:.2f}",
               req.request_id(), r.planning_time, r.total_time, r.waypoints.size(), r.path_length);
  return out;
}

bool PlanService::encode_goal(const std::vector<geometry::Vec3>& shape, const planning::WireModel& model,
                              const collision::Scene& scene, const planning::PlannerConfig& pc,
                              planning::GoalSpec& goal, std::string& source, std::string& why) const {
#ifdef FTWIRE_HAVE_LEARNING
  source = "encoder " + encoder_->name();
  geometry::Vec6 a;
  if (!encoder_->encode(shape, a, why)) {
    why = "goal encoder: " + why;
    return false;
  }
  // The shape the model decodes for its own goal wrench: checked against the scene (the planner
  // checks the wire model's shape of a), and compared with the goal shape at the model's points.
  std::vector<geometry::Vec3> decoded;
  if (!encoder_->decode(a, decoded, why)) {
    why = "goal decoder: " + why;
    return false;
  }
  std::string ignored;
  const auto target = geometry::resample_equal_arc(shape, encoder_->points(), ignored);
  double sq = 0.0;
  for (std::size_t k = 0; target && k < decoded.size(); ++k) sq += ((*target)[k] - decoded[k]).squaredNorm();
  const double rms = std::sqrt(sq / static_cast<double>(decoded.size()));
  const planning::ModelSample tip = model.evaluate(a);  // b places the second gripper's shapes
  collision::CheckerOptions co;
  co.radius = model.params().radius;
  co.margin = pc.collision_margin;
  collision::CollisionChecker fcl(scene, co);
  const collision::CheckResult c = fcl.check(decoded, tip.ok ? tip.tip : geometry::Pose::Identity());
  char buf[256];
  if (c.in_collision) {
    std::snprintf(buf, sizeof buf, "decoded goal shape: segment %d within margin of '%s' (%.1f mm < %.1f mm)",
                  c.nearest.segment, c.nearest.name.c_str(), 1e3 * c.nearest.distance,
                  1e3 * pc.collision_margin);
    why = buf;
    return false;
  }
  std::snprintf(buf, sizeof buf,
                ": a = [%.5g, %.5g, %.5g, %.5g, %.5g, %.5g], decoded shape %.1f mm RMS off the goal, "
                "clearance %.1f mm",
                a(0), a(1), a(2), a(3), a(4), a(5), 1e3 * rms, 1e3 * c.min_distance);
  source += buf;
  goal = planning::GoalSpec::from_wrench(a);
  return true;
#else
  (void)shape, (void)model, (void)scene, (void)pc, (void)goal, (void)source;
  why = "goal encoder not built";
  return false;
#endif
}

void PlanService::reply(Result r, const Request& req) {
  r.request_id(req.request_id());
  r.client(req.client());
  r.header().stamp(dds::to_msg_time(dds::now_ns()));
  r.header().frame_id("wire_base");
  std::lock_guard lock(reply_mutex_);
  request_log_.record(r);
  if (results_ && results_->publish(r)) {
    if (ctx_ != nullptr) ctx_->health->count_out();
  } else {
    spdlog::error("ftwire-plan: could not publish the result of request {}", req.request_id());
  }
}

}  // namespace ftwire::planning_service
