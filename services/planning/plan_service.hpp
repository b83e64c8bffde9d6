#pragma once
/// @file ftwire-plan: PlanRequest → PlanResult over DDS, on worker threads (DESIGN.md §1).
///
/// Consumes rt/wire/plan/request (wire_msgs/PlanRequest, reliable), the latched scene
/// rt/wire/scene (wire_msgs/Scene) and the latched wire parameters rt/wire/params
/// (wire_msgs/WireParams; nominal parameters from the configuration until they arrive).
/// Produces rt/wire/plan/result (wire_msgs/PlanResult, reliable), echoing request_id and client.
///
/// Requests are queued by the DDS callback and served by `max_concurrent` worker threads (never
/// on the middleware's thread); when `queue_size` requests are already waiting, a new one is
/// refused at once with the reason. Each request gets its own WirePlanner (scene and parameters
/// as of the moment it starts), so workers share nothing but the OMPL RNG (and the goal
/// encoder and pose model, whose calls are serialised).
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/collision/scene.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_log.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/planning/config.hpp"
#include "ftwire/planning/planner.hpp"
#include "ftwire/rod/wire_params.hpp"
#include "ftwire/service/service.hpp"

namespace ftwire::learning {
class GoalEncoder;
class PoseModel;
}  // namespace ftwire::learning

namespace ftwire::planning_service {

/// The `ftwire-plan:` section.
struct PlanServiceConfig {
  int max_concurrent = 1;  ///< worker threads (requests planned at the same time)
  int queue_size = 8;      ///< requests waiting for a worker beyond which new ones are refused
  /// Nominal wire parameters (used until WireParams arrive): c N·m², L m; radius m (always).
  rod::WireParams wire;
  int model_points = 50;  ///< centreline points of the model (shape in each waypoint)
  /// Wire model of the validity checker: "rod" (weightless Kirchhoff) or "loaded" (the
  /// gravity-loaded rod, planning::make_loaded_rod_model, with the two keys below).
  std::string model = "rod";
  double line_density_kg_m = 0.0;                   ///< ρA of the loaded model, kg/m
  geometry::Vec3 gravity_base{0.0, 0.0, -9.80665};  ///< g in the base wire frame, m/s²
  std::string scene_file;  ///< scene used when the request asks for the latched scene and none arrived
  /// A model file of kind sncae (`ftwire learn train --model sncae`): a GOAL_SHAPE goal is then
  /// encoded to its goal wrench by the model's encoder (learning/goal_encoder.hpp) instead of the shape fit
  /// of the wire model. Empty: the shape fit. Needs LibTorch.
  std::string goal_encoder;
  /// A model file of kind lambda (`ftwire learn train --model lambda`): the second gripper's pose
  /// b of every state is then Λ(a) (learning/pose_model.hpp, planning::with_pose_map) instead of
  /// the wire model's Γ(a), for the workspace test, the gripper shapes' collision test and the
  /// waypoints' b. Empty: Γ(a). Needs LibTorch.
  std::string pose_model;
  planning::PlannerConfig planner;  ///< planner defaults (planner, time_limit, margin, workspace, ...)
};

/// Parses and validates the section; throws config::ConfigError naming the key.
PlanServiceConfig parse_config(const config::Config& section);

class PlanService final : public service::Service {
 public:
  std::string name() const override { return "ftwire-plan"; }
  std::string describe() const override;
  void add_options(CLI::App& app) override;
  void configure(const config::Config& section) override;
  void start(service::Context& ctx) override;
  void stop() override;

 private:
  using Request = wire_msgs::msg::PlanRequest;
  using Result = wire_msgs::msg::PlanResult;

  void on_request(const Request& req);  // DDS thread: enqueue or refuse
  void worker();
  Result serve(const Request& req);
  /// goal_encoder: the goal wrench of a goal shape (points base first, base wire frame, m), after
  /// checking the model's decoded shape of it against `scene` (radius, pc.collision_margin).
  /// `source` names the encoder (and, on success, the decoded shape's RMS distance to the goal
  /// shape and its clearance); false and a one-line `why` when encoding fails or the decoded
  /// shape collides.
  bool encode_goal(const std::vector<geometry::Vec3>& shape, const planning::WireModel& model,
                   const collision::Scene& scene, const planning::PlannerConfig& pc, planning::GoalSpec& goal,
                   std::string& source, std::string& why) const;
  void reply(Result r, const Request& req);

  PlanServiceConfig cfg_;
  std::shared_ptr<const learning::GoalEncoder> encoder_;   // goal_encoder, nullptr without
  std::shared_ptr<const learning::PoseModel> pose_model_;  // pose_model, nullptr without
  std::optional<int> flag_max_concurrent_;
  service::Context* ctx_ = nullptr;

  std::mutex state_mutex_;  // latched scene and params
  std::shared_ptr<const collision::Scene> latched_scene_;
  std::shared_ptr<const collision::Scene> file_scene_;
  rod::WireParams params_;
  std::string params_source_ = "nominal (config)";

  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Request> queue_;
  int busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;

  std::mutex reply_mutex_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::PlanResultPubSubType>> results_;
  /// A resent request (same client and id: its result was lost during discovery) is planned once
  /// and answered again from here.
  dds::RequestLog<wire_msgs::msg::PlanResult> request_log_{32};
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ScenePubSubType>> scene_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>> params_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::PlanRequestPubSubType>> requests_;
};

}  // namespace ftwire::planning_service
