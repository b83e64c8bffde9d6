#pragma once
/// @file `ftwire-shape`: wires the shape backends (common/estimation), the model monitor and
/// the collision detector (common/sensing) to DDS.
///
/// Consumes: WireState (topics::kWireState), WireParams (topics::kParams, latched; until the
/// first one arrives the nominal parameters of the configuration are used), ArmState
/// (measured b, arm moving; base_world: with `backend: loaded` gravity in the base wire frame is
/// R_base_worldᵀ·gravity_world from the latest ArmState carrying a unit quaternion, else from the
/// configured `base_orientation_world`).
/// Produces: WireShape (topics::kShape) for every valid WireState the worker gets to (at rest,
/// with `fusion.enabled` (default), of the mean of the samples since the arm stopped (up to
/// kRestWindow) fused with the measured pose: WireShape.a);
/// visualization_msgs/Marker LINE_STRIP (topics::kShapeMarker, frame "base_wire", decimated);
/// model residual (topics::kModelResidual, geometry_msgs/PoseStamped: the pose
/// E = b_measured⁻¹ · b_predicted, i.e. the predicted second-gripper wire frame expressed in the
/// measured one, frame_id "second_wire"; identity = no residual); Events MODEL_RESIDUAL (alarm
/// raised) and COLLISION (wrench_jump = unexplained jump of a, N·m and N).
///
/// Collision detection: every valid WireState goes to the detector. With `collision.predict_motion`
/// (default) it first waits (≤ `collision.max_wait_s`) in a MotionAligner for the ArmState that
/// covers its stamp, and the ArmState callback evaluates J of the wire model (weightless, or
/// loaded with `backend: loaded`) at the model's equilibrium for the measured b while the arm
/// moves (control/motion_jacobian.hpp), so the wrench change the motion explains, J⁻¹·δb, is
/// subtracted and the still threshold applies during motion
/// (sensing/motion_alignment.hpp). The detector runs in whichever callback releases samples,
/// under its own mutex.
///
/// Threads: the WireState callback runs the collision detector (every valid sample, cheap) and
/// puts the state into a bounded mailbox (`max_backlog` states, default 128 = 128 ms at 1 kHz); a
/// worker computes the shapes in order. A burst is absorbed without loss; if the worker falls
/// further behind, the oldest states are skipped and counted, so the backlog (and the latency)
/// stays bounded.
#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>
#include <visualization_msgs/msg/MarkerPubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/control/motion_jacobian.hpp"
#include "ftwire/control/wrench_averager.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/estimation/latest_mailbox.hpp"
#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/model_monitor.hpp"
#include "ftwire/sensing/motion_alignment.hpp"
#include "ftwire/service/service.hpp"

namespace ftwire::services {

/// Default backlog of the shape worker, states. bench_latency at 1 kHz on the shared 2-core
/// machine saw the upstream stall for up to 56 ms and then deliver the stalled states as one
/// burst; with 16 the burst overflowed (0.32 % lost). At ≈ 50 µs per shape a full backlog of 128
/// drains in ≈ 6 ms, so latency stays bounded.
inline constexpr std::size_t kDefaultBacklog = 128;
/// The arm must be still this long before a wire state is fused with its pose, s: the sensing
/// low-pass (Butterworth, 20 Hz) takes ≈ 50 ms to settle on the new wrench after a motion.
inline constexpr double kFusionSettleS = 0.1;
/// Samples of the rest window fused with the pose (1 s at 100 Hz, 0.2 s at 1 kHz): the wrench's
/// noise in the directions the pose leaves loose shrinks ∝ 1/√n; drift over 1 s is far below it.
inline constexpr int kRestWindow = 100;

class ShapeService final : public service::Service {
 public:
  ShapeService() = default;
  ~ShapeService() override;

  std::string name() const override { return "ftwire-shape"; }
  std::string describe() const override;
  void configure(const config::Config& section) override;
  void start(service::Context& ctx) override;
  bool tick(service::Context& ctx) override;
  void stop() override;

 private:
  struct Arm {
    geometry::Pose b = geometry::Pose::Identity();
    bool moving = false;
    std::int64_t receive_ns = 0;           ///< local steady time of reception, ns
    std::int64_t stamp_ns = 0;             ///< ArmState header stamp (the samples' clock), ns
    std::optional<geometry::Mat3> base_R;  ///< base wire frame orientation in the world, if sent
    std::int64_t still_since_ns = 0;       ///< local steady time the arm stopped moving (0: moving)
  };

  void run();  ///< worker thread
  void on_state(const wire_msgs::msg::WireState& m);
  void on_params(const wire_msgs::msg::WireParams& m);
  void on_arm(const wire_msgs::msg::ArmState& m);
  /// Creates the detector for the current parameters (scales c2/L, c2/L²). collision_mutex_ held.
  void ensure_detector();
  /// Runs the detector on released samples and publishes its events. collision_mutex_ held.
  void detect(const std::vector<sensing::AlignedSample>& released);
  /// The wire state to estimate the shape of: with `fusion.enabled` and the arm at rest (a fresh
  /// ArmState, not moving), the sample fused with the measured pose b (control/fused_feedback.hpp,
  /// warm-started from the previous one); otherwise the sample itself. Worker thread.
  /// `cov` receives the covariance of that wire state ((N·m, N)²: the fusion's posterior, or the
  /// per-sample noise diag(fusion.sample_std²) plus the tracked bias's covariance).
  geometry::Vec6 wire_state_at_rest(const wire_msgs::msg::WireState& m, geometry::Mat6& cov);
  /// WireShape.a is `a`, the wire state the shape was computed from (fused or measured);
  /// WireShape.point_std its per-point standard deviation from `cov` (estimation/shape_uncertainty.hpp),
  /// empty with `uncertainty: false`.
  void publish_shape(const wire_msgs::msg::WireState& m, const estimation::ShapeEstimate& e,
                     const geometry::Vec6& a, const geometry::Mat6& cov);
  void publish_marker(const wire_msgs::msg::WireState& m, const estimation::ShapeEstimate& e);
  /// The model monitor on the tip predicted from the measured wrench (not the fused one, which
  /// the pose has pulled towards b).
  void monitor(const wire_msgs::msg::WireState& m, const geometry::Pose& predicted);
  /// Γ(a): the model's tip pose for a measured wire state (weight included with `backend: loaded`).
  geometry::Pose model_tip(const geometry::Vec6& a);

  // Configuration.
  std::string backend_name_ = "analytic";
  std::string model_file_;          ///< backend 'learned': the model of `ftwire learn train`
  double line_density_kg_m_ = 0.0;  ///< loaded backend: ρA, kg/m
  geometry::Vec3 gravity_world_{0.0, 0.0, -9.80665};  ///< m/s², world frame
  /// Base wire frame orientation in the world used until an ArmState carries base_world.
  geometry::Mat3 base_R_config_ = geometry::Mat3::Identity();
  rod::WireParams nominal_;
  estimation::ShapeOptions options_;
  std::string frame_id_ = "base_wire";
  double marker_rate_hz_ = 30.0;
  double marker_width_m_ = 0.004;
  bool monitor_enabled_ = true;
  sensing::ModelMonitorConfig monitor_config_;
  double arm_state_max_age_s_ = 0.5;
  bool collision_enabled_ = true;
  sensing::CollisionConfig collision_config_;  ///< scales are replaced from the current params
  /// Pass the ArmState stamp to the detector, so a still-threshold crossing in the first
  /// ≤ 1/truth_rate of a motion is held until an arm state covers it (collision_detector.hpp).
  bool collision_use_arm_stamp_ = true;
  /// Subtract the arm's motion J⁻¹·δb (MotionAligner); off: the `moving` flag and threshold_moving.
  bool collision_predict_motion_ = true;
  sensing::MotionAlignmentConfig alignment_config_;
  control::FusionConfig fusion_;  ///< `fusion:` section: pose–wrench fusion at rest

  // Runtime.
  service::Context* ctx_ = nullptr;
  std::unique_ptr<estimation::ShapeBackend> backend_;  ///< worker thread only
  estimation::LoadedBackend* loaded_ = nullptr;        ///< backend_ if it is the loaded one
  std::unique_ptr<sensing::ModelMonitor> monitor_;     ///< worker thread only
  std::mutex collision_mutex_;  ///< guards collision_, aligner_, released_, collision_generation_
  std::unique_ptr<sensing::CollisionDetector> collision_;
  std::unique_ptr<sensing::MotionAligner> aligner_;
  std::vector<sensing::AlignedSample> released_;
  // ArmState callback only: the motion Jacobian for the current parameters and gravity.
  bool prev_arm_moving_ = false;
  std::unique_ptr<control::MotionJacobian> motion_jacobian_;
  std::optional<std::uint64_t> motion_jacobian_generation_;  ///< params it was built for
  geometry::Vec3 motion_jacobian_gravity_ = geometry::Vec3::Zero();
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireShapePubSubType>> shape_pub_;
  std::unique_ptr<dds::Publisher<visualization_msgs::msg::MarkerPubSubType>> marker_pub_;
  std::unique_ptr<dds::Publisher<geometry_msgs::msg::PoseStampedPubSubType>> residual_pub_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::EventPubSubType>> event_pub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> state_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>> params_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>> arm_sub_;

  std::unique_ptr<estimation::LatestMailbox<wire_msgs::msg::WireState>> mailbox_ =
      std::make_unique<estimation::LatestMailbox<wire_msgs::msg::WireState>>(kDefaultBacklog);
  std::atomic<bool> stop_{false};
  std::thread thread_;

  std::mutex mutex_;  ///< guards the fields below
  std::optional<rod::WireParams> pending_params_;
  rod::WireParams current_params_;
  std::uint64_t params_generation_ = 0;
  std::optional<Arm> arm_;
  std::optional<geometry::Vec6> latest_a_;  ///< latest valid wire state, N·m and N (for J)

  std::uint64_t collision_generation_ = 0;
  std::int64_t last_marker_ns_ = 0;           ///< worker only
  std::optional<geometry::Vec6> fused_seed_;  ///< worker only: the last fused state (warm start)
  /// Worker only: samples since the arm came to rest (the first kRestWindow), reset on motion.
  control::WrenchAverager rest_{kRestWindow};
  bool rest_bias_updated_ = false;            ///< worker only: this rest updated the bias tracker
  std::optional<control::BiasTracker> bias_;  ///< worker only: the sensor's drift

  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> invalid_{0};
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> collisions_{0};
  std::atomic<std::uint64_t> jacobian_failures_{0};  ///< arm states whose interval got no prediction
  std::atomic<std::uint64_t> computed_{0};           ///< backend calls
  std::atomic<std::uint64_t> fused_{0};              ///< states fused with the arm's pose
  std::atomic<std::uint64_t> fusion_failures_{0};    ///< fusions that failed (sample used as is)
  std::atomic<std::uint64_t> inconsistent_{0};       ///< fused samples that disagreed with the pose
  std::atomic<std::uint64_t> compute_ns_total_{0};   ///< wall time in the backend, ns
  std::atomic<std::uint64_t> compute_ns_max_{0};     ///< ns
};

}  // namespace ftwire::services
