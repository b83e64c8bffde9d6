#include "shape_service.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftwire/control/fusion_config_reader.hpp"
#include "ftwire/control/motion_jacobian.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/loaded_backend.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include "ftwire/learning/learned_backend.hpp"
#endif
#include "ftwire/estimation/shape_uncertainty.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/service/logging.hpp"

namespace ftwire::services {
namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

geometry::Vec3 vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

ShapeService::~ShapeService() { stop(); }

std::string ShapeService::describe() const {
  using namespace dds::topics;
  return "consumes " + std::string(kWireState) + ", " + std::string(kParams) + " (latched), " +
         std::string(kArmState) + "; produces " + std::string(kShape) + ", " + std::string(kShapeMarker) +
         ", " + std::string(kModelResidual) + ", " + std::string(kEvents) + " (backend " + backend_name_ +
         (loaded_ != nullptr ? ", rho_a " + std::to_string(line_density_kg_m_) + " kg/m" : "") +
         (model_file_.empty() ? "" : ", model " + model_file_) + ")";
}

void ShapeService::configure(const config::Config& s) {
  s.allow_only({"backend", "model_file", "line_density_kg_m", "gravity_world", "base_orientation_world",
                "nominal", "points", "stability", "frames", "self_intersection", "steps", "frame_id",
                "marker_rate_hz", "marker_width_m", "monitor", "collision", "max_backlog", "fusion",
                "uncertainty"});
  fusion_ = control::read_fusion_config(s.section("fusion"), fusion_);
  backend_name_ = s.get<std::string>("backend", "analytic");
  if (backend_name_ != "analytic" && backend_name_ != "loaded" && backend_name_ != "learned")
    throw s.error("backend", "must be 'analytic', 'loaded' or 'learned' (got '" + backend_name_ + "')");
  // Learned: a model file of `ftwire learn train`; it carries its wire parameters (nominal: is
  // then not read) and, for the hybrid, its physics backend.
  model_file_ = s.get<std::string>("model_file", "");
  if (backend_name_ == "learned" && model_file_.empty())
    throw s.error("model_file", "backend 'learned' needs model_file: a model of `ftwire learn train`");
  if (backend_name_ != "learned" && !model_file_.empty())
    throw s.error("model_file", "is for backend 'learned' (backend is '" + backend_name_ + "')");
#ifndef FTWIRE_HAVE_LEARNING
  if (backend_name_ == "learned")
    throw s.error("backend",
                  "'learned' is not available in this build (configured without LibTorch: "
                  "FTWIRE_WITH_TORCH=OFF)");
#endif
  // Loaded backend: weight per length ρA·g_world, seen in the base wire frame through the base
  // gripper's orientation (ArmState.base_world when it carries one, else the configured one).
  line_density_kg_m_ = s.number("line_density_kg_m", 0.0, 0.0, 1e3);
  if (backend_name_ == "loaded" && !(line_density_kg_m_ > 0.0))
    throw s.error("line_density_kg_m", "must be > 0 (kg/m) with backend 'loaded'");
  gravity_world_ = vec3(s.numbers("gravity_world", 3, {0.0, 0.0, -9.80665}));
  if (!gravity_world_.allFinite() || gravity_world_.norm() > 1e3)
    throw s.error("gravity_world", "must be finite, |g| <= 1000 m/s²");
  const auto q = s.numbers("base_orientation_world", 4, {1.0, 0.0, 0.0, 0.0});  // w, x, y, z
  const Eigen::Quaterniond bq(q[0], q[1], q[2], q[3]);
  if (!std::isfinite(bq.norm()) || std::abs(bq.norm() - 1.0) > 1e-3)
    throw s.error("base_orientation_world", "must be a unit quaternion [w, x, y, z]");
  base_R_config_ = bq.normalized().toRotationMatrix();

  const auto n = s.section("nominal");
  n.allow_only({"c", "length", "radius"});
  nominal_ = rod::WireParams{};
  nominal_.c = vec3(n.numbers("c", 3, {nominal_.c(0), nominal_.c(1), nominal_.c(2)}));
  for (int i = 0; i < 3; ++i) {
    if (!(nominal_.c(i) > 0.0)) throw n.error("c", "stiffness must be > 0");
  }
  nominal_.L = n.number("length", nominal_.L, 1e-4, 1e3);
  nominal_.radius = n.number("radius", nominal_.radius, 0.0, 1.0);
  if (auto e = nominal_.validate()) throw n.error("", *e);

  options_ = estimation::ShapeOptions{};
  const double points = s.number("points", 100, 2, 10000);
  if (std::floor(points) != points) throw s.error("points", "must be an integer");
  options_.points = static_cast<int>(points);
  options_.stability = s.get<bool>("stability", true);
  options_.frames = s.get<bool>("frames", false);
  options_.self_intersection = s.get<bool>("self_intersection", false);
  options_.steps = static_cast<int>(s.number("steps", 0, 0, 1e6));
  // Per-point standard deviation in WireShape.point_std (needs the point Jacobians ∂p_k/∂a).
  options_.point_jacobians = s.get<bool>("uncertainty", true);
  options_.line_density_kg_m = line_density_kg_m_;
  options_.gravity_base = base_R_config_.transpose() * gravity_world_;
  frame_id_ = s.get<std::string>("frame_id", "base_wire");
  marker_rate_hz_ = s.number("marker_rate_hz", 30.0, 0.0, 1000.0);
  mailbox_ = std::make_unique<estimation::LatestMailbox<wire_msgs::msg::WireState>>(
      static_cast<std::size_t>(s.number("max_backlog", kDefaultBacklog, 1, 10000)));
  marker_width_m_ = s.number("marker_width_m", 0.004, 1e-5, 1.0);

  const auto m = s.section("monitor");
  m.allow_only({"enabled", "rotation_threshold_rad", "translation_threshold_m", "sustain_s", "clear_s",
                "hysteresis", "max_gap_s", "arm_state_max_age_s"});
  monitor_enabled_ = m.get<bool>("enabled", true);
  monitor_config_ = sensing::ModelMonitorConfig{};
  monitor_config_.rotation_threshold_rad =
      m.number("rotation_threshold_rad", monitor_config_.rotation_threshold_rad, 0.0, 10.0);
  monitor_config_.translation_threshold_m =
      m.number("translation_threshold_m", monitor_config_.translation_threshold_m, 0.0, 100.0);
  monitor_config_.sustain_s = m.number("sustain_s", monitor_config_.sustain_s, 0.0, 3600.0);
  monitor_config_.clear_s = m.number("clear_s", monitor_config_.clear_s, 0.0, 3600.0);
  monitor_config_.hysteresis = m.number("hysteresis", monitor_config_.hysteresis, 1e-6, 1.0);
  monitor_config_.max_gap_s = m.number("max_gap_s", monitor_config_.max_gap_s, 1e-6, 3600.0);
  arm_state_max_age_s_ = m.number("arm_state_max_age_s", 0.5, 1e-6, 3600.0);
  if (auto e = monitor_config_.validate()) throw m.error("", *e);

  const auto c = s.section("collision");
  c.allow_only({"enabled", "window_s", "threshold", "threshold_moving", "rearm_fraction", "holdoff_s",
                "average_samples", "max_hold_s", "use_arm_stamp", "predict_motion", "max_wait_s",
                "noise_sigmas", "noise_time_s", "noise_warmup_samples", "prediction_filter"});
  collision_enabled_ = c.get<bool>("enabled", true);
  collision_config_ = sensing::CollisionConfig{};
  // Service defaults tuned with tests/bench/sensing/collision_study (30 simulated minutes each on
  // nitinol-2mm-820 and nitinol-3mm-820 with a firm contact, default sensor noise, the arm's
  // motion predicted with the loaded model): thresholds relative to the measured noise (z = 4
  // over a floor of 1, k = 3) find 41/54 contacts on the 2 mm wire with no false alarm in 0.47 h
  // and 210/345 on the 3 mm wire with 1 in 0.29 h; the fixed 3 / 6 of before found 43/54 and
  // 10/345 (README of common/sensing).
  collision_config_.threshold = 1.0;
  collision_config_.threshold_moving = 2.0;
  collision_config_.average_samples = 3;
  collision_config_.noise_sigmas = 4.0;
  collision_config_.window_s = c.number("window_s", collision_config_.window_s, 1e-6, 60.0);
  collision_config_.threshold = c.number("threshold", collision_config_.threshold, 1e-9, 1e9);
  collision_config_.threshold_moving =
      c.number("threshold_moving", collision_config_.threshold_moving, 1e-9, 1e9);
  collision_config_.rearm_fraction = c.number("rearm_fraction", collision_config_.rearm_fraction, 1e-6, 1.0);
  collision_config_.holdoff_s = c.number("holdoff_s", collision_config_.holdoff_s, 0.0, 3600.0);
  auto integer = [&](const char* key, double fallback, double lo, double hi) {
    const double v = c.number(key, fallback, lo, hi);
    if (std::floor(v) != v) throw c.error(key, "must be an integer");
    return static_cast<int>(v);
  };
  collision_config_.average_samples = integer("average_samples", collision_config_.average_samples, 1, 1000);
  collision_config_.max_hold_s = c.number("max_hold_s", collision_config_.max_hold_s, 0.0, 60.0);
  collision_config_.noise_sigmas = c.number("noise_sigmas", collision_config_.noise_sigmas, 0.0, 1e3);
  collision_config_.noise_time_s = c.number("noise_time_s", collision_config_.noise_time_s, 1e-3, 1e5);
  collision_config_.noise_warmup_samples =
      integer("noise_warmup_samples", collision_config_.noise_warmup_samples, 1, 1e6);
  collision_use_arm_stamp_ = c.get<bool>("use_arm_stamp", true);
  if (auto e = collision_config_.validate()) throw c.error("", *e);
  collision_predict_motion_ = c.get<bool>("predict_motion", true);
  alignment_config_ = sensing::MotionAlignmentConfig{};
  alignment_config_.max_wait_s = c.number("max_wait_s", alignment_config_.max_wait_s, 1e-3, 10.0);
  // The sensing pipeline's low-pass filter, so the prediction lags like the measurement.
  const auto f = c.section("prediction_filter");
  f.allow_only({"type", "cutoff_hz", "rate_hz"});
  const std::string ftype = f.get<std::string>("type", "none");
  const auto type = sensing::filter_type_from_string(ftype);
  if (!type) throw f.error("type", "must be none, first_order or butterworth2 (got '" + ftype + "')");
  alignment_config_.filter.type = *type;
  alignment_config_.filter.cutoff_hz = f.number("cutoff_hz", alignment_config_.filter.cutoff_hz, 1e-6, 1e6);
  alignment_config_.filter.rate_hz = f.number("rate_hz", alignment_config_.filter.rate_hz, 1e-6, 1e6);
  if (auto e = alignment_config_.filter.validate()) throw c.error("prediction_filter", *e);
  if (auto e = alignment_config_.validate()) throw c.error("max_wait_s", *e);

  std::string error;
#ifdef FTWIRE_HAVE_LEARNING
  if (backend_name_ == "learned") {
    options_.point_jacobians = false;  // a network has none (WireShape.point_std stays empty)
    backend_ = learning::LearnedBackend::load(model_file_, options_, error);
    if (!backend_) throw s.error("model_file", error);
    nominal_ = backend_->params();
  }
#endif
  if (!backend_) backend_ = estimation::make_backend(backend_name_, nominal_, options_, error);
  if (!backend_) throw s.error("", error);
  loaded_ = dynamic_cast<estimation::LoadedBackend*>(backend_.get());
  current_params_ = nominal_;
}

void ShapeService::start(service::Context& ctx) {
  ctx_ = &ctx;
  auto& p = ctx.participant;
  using namespace dds::topics;
  shape_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::WireShapePubSubType>>(
      p, kShape, dds::Role::kSensorStream);
  marker_pub_ = std::make_unique<dds::Publisher<visualization_msgs::msg::MarkerPubSubType>>(
      p, kShapeMarker, dds::Role::kSensorStream);
  residual_pub_ = std::make_unique<dds::Publisher<geometry_msgs::msg::PoseStampedPubSubType>>(
      p, kModelResidual, dds::Role::kSensorStream);
  event_pub_ =
      std::make_unique<dds::Publisher<wire_msgs::msg::EventPubSubType>>(p, kEvents, dds::Role::kReliable);
  if (monitor_enabled_) monitor_ = std::make_unique<sensing::ModelMonitor>(monitor_config_);

  thread_ = std::thread([this] { run(); });

  params_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>>(
      p, kParams, dds::Role::kLatched,
      [this](const wire_msgs::msg::WireParams& m, const dds::SampleMeta&) { on_params(m); });
  arm_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>>(
      p, kArmState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::ArmState& m, const dds::SampleMeta&) { on_arm(m); });
  state_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>>(
      p, kWireState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::WireState& m, const dds::SampleMeta&) { on_state(m); });
}

void ShapeService::on_arm(const wire_msgs::msg::ArmState& m) {
  Arm a;
  a.b = dds::from_msg(m.b());
  const auto& o = m.base_world().orientation();
  const double qn = std::sqrt(o.w() * o.w() + o.x() * o.x() + o.y() * o.y() + o.z() * o.z());
  if (std::isfinite(qn) && std::abs(qn - 1.0) < 1e-3) a.base_R = dds::from_msg(m.base_world()).linear();
  a.moving = m.moving();
  a.receive_ns = steady_ns();
  a.stamp_ns = dds::from_msg_time(m.header().stamp());
  rod::WireParams params;
  std::uint64_t generation = 0;
  std::optional<geometry::Vec6> a_latest;
  {
    std::lock_guard lock(mutex_);
    a.still_since_ns =
        a.moving ? 0 : (arm_ && arm_->still_since_ns != 0 ? arm_->still_since_ns : a.receive_ns);
    arm_ = a;
    params = current_params_;
    generation = params_generation_;
    a_latest = latest_a_;
  }
  if (!collision_enabled_ || !collision_predict_motion_) return;
  sensing::ArmMotionState st;
  st.stamp_ns = a.stamp_ns;
  st.b = a.b;
  st.moving = a.moving;
  // J only while the arm moves (a still arm explains nothing): at the model's equilibrium for the
  // measured b, warm-started along the motion (control/motion_jacobian.hpp); a few ms when loaded.
  if (a_latest && (a.moving || prev_arm_moving_)) {
    control::Loading load;
    if (loaded_ != nullptr) {
      load.line_density_kg_m = line_density_kg_m_;
      load.gravity_base = (a.base_R ? *a.base_R : base_R_config_).transpose() * gravity_world_;
    }
    if (motion_jacobian_generation_ != generation || load.gravity_base != motion_jacobian_gravity_) {
      try {
        motion_jacobian_ = std::make_unique<control::MotionJacobian>(params, load);
      } catch (const std::invalid_argument& e) {  // params and gravity are validated: not expected
        motion_jacobian_.reset();
        ctx_->health->set_error(std::string("motion prediction off: ") + e.what());
      }
      motion_jacobian_generation_ = generation;
      motion_jacobian_gravity_ = load.gravity_base;
    }
    if (motion_jacobian_) st.jacobian = motion_jacobian_->at(a.b, *a_latest);
    if (!st.jacobian) jacobian_failures_.fetch_add(1, std::memory_order_relaxed);
  } else if (motion_jacobian_) {
    motion_jacobian_->reset();
  }
  prev_arm_moving_ = a.moving;
  std::lock_guard lock(collision_mutex_);
  ensure_detector();
  released_.clear();
  aligner_->add_arm_state(st, released_);
  detect(released_);
}

void ShapeService::ensure_detector() {
  std::uint64_t generation = 0;
  rod::WireParams params;
  {
    std::lock_guard lock(mutex_);
    generation = params_generation_;
    params = current_params_;
  }
  if (!aligner_) aligner_ = std::make_unique<sensing::MotionAligner>(alignment_config_);
  if (collision_ && generation == collision_generation_) return;
  sensing::CollisionConfig cc = collision_config_;
  const auto scales = sensing::CollisionConfig::for_wire(params.c(1), params.L);
  cc.torque_scale_nm = scales.torque_scale_nm;
  cc.force_scale_n = scales.force_scale_n;
  collision_ = std::make_unique<sensing::CollisionDetector>(cc);
  collision_generation_ = generation;
}

void ShapeService::detect(const std::vector<sensing::AlignedSample>& released) {
  for (const auto& r : released) {
    auto ev = collision_->update(r.sample, r.hint);
    if (!ev) continue;
    collisions_.fetch_add(1, std::memory_order_relaxed);
    wire_msgs::msg::Event e;
    e.header().stamp(dds::to_msg_time(ev->stamp_ns));
    e.header().frame_id(frame_id_);
    e.kind(wire_msgs::msg::Event_Constants::COLLISION);
    e.source(name());
    std::ostringstream text;
    text << "collision: unexplained wrench jump " << ev->magnitude << " (normalised) > " << ev->threshold
         << " over " << (ev->stamp_ns - ev->reference_stamp_ns) * 1e-6 << " ms"
         << (r.hint.arm_moving
                 ? (r.hint.predicted_delta ? ", arm moving (motion subtracted)" : ", arm moving")
                 : "");
    e.text(text.str());
    e.wrench_jump(dds::to_array(ev->wrench_jump));
    e.value(ev->magnitude);
    event_pub_->publish(e);
    spdlog::warn("{}: {}", name(), e.text());
  }
}

void ShapeService::on_params(const wire_msgs::msg::WireParams& m) {
  rod::WireParams p;
  {
    std::lock_guard lock(mutex_);
    p = current_params_;
  }
  p.c = geometry::Vec3(m.c()[0], m.c()[1], m.c()[2]);
  p.L = m.length();
  p.radius = nominal_.radius;
  if (auto e = p.validate()) {
    ctx_->health->set_error("wire params refused: " + *e);
    spdlog::warn("{}: wire params refused: {}", name(), *e);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    pending_params_ = p;
    current_params_ = p;
    ++params_generation_;
  }
  spdlog::info("{}: wire params c = [{}, {}, {}] N·m², L = {} m ({})", name(), p.c(0), p.c(1), p.c(2), p.L,
               m.method());
}

void ShapeService::on_state(const wire_msgs::msg::WireState& m) {
  received_.fetch_add(1, std::memory_order_relaxed);
  ctx_->health->count_in();
  const geometry::Vec6 a = dds::from_array(m.a());
  if (!estimation::wire_flags::is_valid(m.flags()) || !a.allFinite()) {
    invalid_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (collision_enabled_) {
    sensing::ProcessedSample ps;
    ps.stamp_ns = dds::from_msg_time(m.header().stamp());
    ps.sequence = m.seq();
    ps.wrench = a;
    sensing::AlignedSample direct{ps, {}};
    {
      std::lock_guard lock(mutex_);
      latest_a_ = a;
      direct.hint.arm_moving = arm_ && arm_->moving;
      if (arm_ && collision_use_arm_stamp_) direct.hint.state_stamp_ns = arm_->stamp_ns;
    }
    std::lock_guard lock(collision_mutex_);
    ensure_detector();
    released_.clear();
    if (collision_predict_motion_) {
      aligner_->add_sample(ps, released_);
    } else {
      released_.push_back(direct);
    }
    detect(released_);
  }
  mailbox_->put(m);
}

void ShapeService::run() {
  while (!stop_.load()) {
    auto m = mailbox_->take(std::chrono::milliseconds(50));
    if (!m) continue;
    {
      std::lock_guard lock(mutex_);
      if (pending_params_) {
        if (auto e = backend_->set_params(*pending_params_)) ctx_->health->set_error(*e);
        pending_params_.reset();
      }
    }
    if (loaded_ != nullptr) {
      geometry::Mat3 R = base_R_config_;
      {
        std::lock_guard lock(mutex_);
        if (arm_ && arm_->base_R) R = *arm_->base_R;
      }
      (void)loaded_->set_gravity_base(R.transpose() * gravity_world_);  // finite: R orthonormal
    }
    const std::int64_t t0 = steady_ns();
    const geometry::Vec6 measured = dds::from_array(m->a());
    geometry::Mat6 cov = estimation::diagonal_covariance(fusion_.sample_std);
    const geometry::Vec6 a = wire_state_at_rest(*m, cov);
    const estimation::ShapeEstimate e = backend_->estimate(a);
    const auto dt = static_cast<std::uint64_t>(steady_ns() - t0);
    compute_ns_total_.fetch_add(dt, std::memory_order_relaxed);
    if (dt > compute_ns_max_.load(std::memory_order_relaxed))
      compute_ns_max_.store(dt, std::memory_order_relaxed);
    computed_.fetch_add(1, std::memory_order_relaxed);
    if (!e.ok) {
      failed_.fetch_add(1, std::memory_order_relaxed);
      ctx_->health->set_error("shape failed for seq " + std::to_string(m->seq()) + ": " + e.error);
      continue;
    }
    publish_shape(*m, e, a, cov);
    publish_marker(*m, e);
    if (monitor_) monitor(*m, a == measured ? e.tip : model_tip(measured));
  }
}

geometry::Vec6 ShapeService::wire_state_at_rest(const wire_msgs::msg::WireState& m, geometry::Mat6& cov) {
  geometry::Vec6 measured = dds::from_array(m.a());
  cov = estimation::diagonal_covariance(fusion_.sample_std);  // one sample's sensor noise
  if (!fusion_.enabled) return measured;
  std::optional<geometry::Pose> b;
  {
    std::lock_guard lock(mutex_);
    const std::int64_t now = steady_ns();
    // Still for kFusionSettleS: the sensing filter's output has caught up with the pose.
    if (arm_ && !arm_->moving && static_cast<double>(now - arm_->receive_ns) < arm_state_max_age_s_ * 1e9 &&
        arm_->still_since_ns != 0 && static_cast<double>(now - arm_->still_since_ns) >= kFusionSettleS * 1e9)
      b = arm_->b;
  }
  if (!b) {
    fused_seed_.reset();  // moving or no fresh pose: the wrench alone (less the tracked bias)
    rest_.reset();
    rest_bias_updated_ = false;
    if (!bias_) return measured;
    cov += bias_->covariance();  // the subtracted bias is itself uncertain
    return measured - bias_->bias();
  }
  // At rest the wire does not move: the running mean of the samples since it stopped (its
  // covariance from the samples, AR(1)-corrected) is fused, so the estimate sharpens with rest.
  // A sample 5 σ off the window's mean (a contact at rest) starts the window again.
  if (const auto w = rest_.so_far();
      w && ((measured - w->first).cwiseAbs().array() > 5.0 * fusion_.sample_std.array()).any()) {
    rest_.reset();
    rest_bias_updated_ = false;
  }
  rest_.add(measured);
  const auto window = rest_.so_far();
  const geometry::Vec6 wrench = window ? window->first : measured;
  const std::optional<geometry::Mat6> wrench_cov =
      window ? std::optional<geometry::Mat6>(window->second) : std::nullopt;
  control::Loading load;
  if (loaded_ != nullptr) {
    load.line_density_kg_m = loaded_->line_density();
    load.gravity_base = loaded_->gravity_base();
  }
  control::BiasTracker* bias = nullptr;
  bool update_bias = false;
  if (fusion_.track_bias) {
    if (!bias_) bias_.emplace(fusion_.bias_std, fusion_.drift_std);
    bias_->predict(steady_ns());
    bias = &*bias_;
    // Once per rest, with the full window: the same samples must not count twice.
    update_bias = rest_.ready() && !rest_bias_updated_;
    rest_bias_updated_ = rest_bias_updated_ || update_bias;
  }
  const auto f = control::fused_feedback(backend_->params(), load, fusion_, wrench, wrench_cov,
                                         std::max(1, rest_.count()), *b, fused_seed_, bias, update_bias);
  if (!f.ok) {
    fusion_failures_.fetch_add(1, std::memory_order_relaxed);
    fused_seed_.reset();
    return measured;
  }
  if (!f.fused) {  // the wrench disagrees with the pose (contact, model error): as measured
    inconsistent_.fetch_add(1, std::memory_order_relaxed);
    fused_seed_.reset();
    rest_.reset();  // a contact changes the wrench: start the window again
    rest_bias_updated_ = false;
    if (f.covariance.allFinite() && f.covariance.trace() > 0.0) cov = f.covariance;
    return f.a;
  }
  fused_.fetch_add(1, std::memory_order_relaxed);
  fused_seed_ = f.a;
  if (f.covariance.allFinite() && f.covariance.trace() > 0.0) cov = f.covariance;  // the posterior
  return f.a;
}

void ShapeService::publish_shape(const wire_msgs::msg::WireState& m, const estimation::ShapeEstimate& e,
                                 const geometry::Vec6& a, const geometry::Mat6& cov) {
  wire_msgs::msg::WireShape s;
  s.header().stamp(m.header().stamp());
  s.header().frame_id(frame_id_);
  s.points().reserve(e.points.size());
  for (const auto& p : e.points) s.points().push_back(dds::to_point(p));
  for (const auto& R : e.frames) {
    const Eigen::Quaterniond q(R);
    geometry_msgs::msg::Quaternion mq;
    mq.w(q.w());
    mq.x(q.x());
    mq.y(q.y());
    mq.z(q.z());
    s.frames().push_back(mq);
  }
  s.stable(e.stable);
  s.singular(e.singular);
  s.predicted_b(dds::to_msg(e.tip));
  s.model(backend_->model());
  s.source_sequence(m.seq());
  s.raw_stamp(m.raw_stamp());
  s.a(dds::to_array(a));
  if (!e.point_jacobians.empty()) s.point_std(estimation::point_std(e.point_jacobians, cov));
  shape_pub_->publish(s);
  ctx_->health->count_out();
  published_.fetch_add(1, std::memory_order_relaxed);
}

void ShapeService::publish_marker(const wire_msgs::msg::WireState& m, const estimation::ShapeEstimate& e) {
  if (marker_rate_hz_ <= 0.0) return;
  const std::int64_t now = steady_ns();
  if (last_marker_ns_ != 0 && static_cast<double>(now - last_marker_ns_) < 1e9 / marker_rate_hz_) return;
  last_marker_ns_ = now;
  namespace MC = visualization_msgs::msg::Marker_Constants;
  visualization_msgs::msg::Marker mk;
  mk.header().stamp(m.header().stamp());
  mk.header().frame_id(frame_id_);
  mk.ns("ftwire_shape");
  mk.id(0);
  mk.type(MC::LINE_STRIP);
  mk.action(MC::ADD);
  mk.pose().orientation().w(1.0);
  mk.scale().x(marker_width_m_);  // LINE_STRIP: line width, m
  mk.color().a(1.0F);
  // Green when stable, red when unstable (or not tested).
  mk.color().r(e.stable ? 0.1F : 0.9F);
  mk.color().g(e.stable ? 0.8F : 0.1F);
  mk.color().b(0.1F);
  mk.points().reserve(e.points.size());
  for (const auto& p : e.points) mk.points().push_back(dds::to_point(p));
  marker_pub_->publish(mk);
}

geometry::Pose ShapeService::model_tip(const geometry::Vec6& a) {
  rod::ForwardOptions fo = loaded_ != nullptr ? loaded_->forward_options() : rod::ForwardOptions{};
  fo.points = 2;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  const auto f = rod::forward(backend_->params(), a, fo);
  return f.ok ? f.tip : geometry::Pose(geometry::Pose::Identity());
}

void ShapeService::monitor(const wire_msgs::msg::WireState& m, const geometry::Pose& predicted) {
  std::optional<Arm> arm;
  {
    std::lock_guard lock(mutex_);
    arm = arm_;
  }
  if (!arm || static_cast<double>(steady_ns() - arm->receive_ns) > arm_state_max_age_s_ * 1e9) return;
  const std::int64_t stamp = dds::from_msg_time(m.header().stamp());
  const sensing::ModelResidual r = monitor_->update(stamp, predicted, arm->b);
  if (!r.valid) return;
  geometry_msgs::msg::PoseStamped ps;
  ps.header().stamp(m.header().stamp());
  ps.header().frame_id("second_wire");
  ps.pose(dds::to_msg(arm->b.inverse() * predicted));
  residual_pub_->publish(ps);
  if (r.raised) {
    wire_msgs::msg::Event ev;
    ev.header().stamp(m.header().stamp());
    ev.header().frame_id(frame_id_);
    ev.kind(wire_msgs::msg::Event_Constants::MODEL_RESIDUAL);
    ev.source(name());
    std::ostringstream text;
    text << "model residual above threshold for " << r.above_for_s << " s: rotation " << r.rotation_rad
         << " rad, translation " << r.translation_m << " m (wrong parameters or slipping grasp?)";
    ev.text(text.str());
    ev.value(r.translation_m);
    event_pub_->publish(ev);
    spdlog::warn("{}: {}", name(), ev.text());
  } else if (r.cleared) {
    spdlog::info("{}: model residual back below threshold", name());
  }
}

bool ShapeService::tick(service::Context& /*ctx*/) { return true; }

void ShapeService::stop() {
  state_sub_.reset();
  params_sub_.reset();
  arm_sub_.reset();
  {
    // Samples still waiting for an arm state are judged without a prediction, not dropped.
    std::lock_guard lock(collision_mutex_);
    if (aligner_ && collision_ && event_pub_) {
      released_.clear();
      aligner_->flush(released_);
      detect(released_);
    }
  }
  stop_.store(true);
  mailbox_->close();
  if (thread_.joinable()) {
    thread_.join();
    const std::uint64_t n = computed_.load();
    const double mean_us =
        n > 0 ? 1e-3 * static_cast<double>(compute_ns_total_.load()) / static_cast<double>(n) : 0.0;
    spdlog::info(
        "{}: {} wire state(s) received, {} invalid, {} skipped (newer waiting), {} failed, {} shape(s) "
        "published ({} fused with the arm's pose at rest, {} disagreeing with it, {} fusion failure(s)), {} "
        "collision(s), {} arm "
        "state(s) without a motion prediction; time per shape (fusion included) mean {:.1f} us, max {:.1f} "
        "us",
        name(), received_.load(), invalid_.load(), mailbox_->skipped(), failed_.load(), published_.load(),
        fused_.load(), inconsistent_.load(), fusion_failures_.load(), collisions_.load(),
        jacobian_failures_.load(), mean_us, 1e-3 * static_cast<double>(compute_ns_max_.load()));
  }
  shape_pub_.reset();
  marker_pub_.reset();
  residual_pub_.reset();
  event_pub_.reset();
}

}  // namespace ftwire::services
