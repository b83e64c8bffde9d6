#include "ftwire/view/live_view.hpp"

#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"

namespace ftwire::view {

struct LiveView::Readers {
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>> shape;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireTruthPubSubType>> truth;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::MarkerSetPubSubType>> markers;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ScenePubSubType>> scene;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>> plan;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::TaskRequestPubSubType>> task;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> state;
};

std::vector<foxglove::Channel> LiveView::channels() {
  const std::string scene = scene_update_schema();
  auto sc = [&](ChannelId id, const char* topic) {
    return foxglove::Channel{id, topic, "json", "foxglove.SceneUpdate", scene, "jsonschema"};
  };
  return {sc(kChannelShape, "/wire/shape"),
          sc(kChannelTruth, "/wire/truth"),
          sc(kChannelMarkers, "/wire/markers"),
          sc(kChannelObstacles, "/wire/obstacles"),
          sc(kChannelPlan, "/wire/plan"),
          sc(kChannelWrench, "/wire/wrench"),
          foxglove::Channel{kChannelWireState, "/wire/ft", "json", "wire_msgs/WireState", wire_state_schema(),
                            "jsonschema"}};
}

LiveView::LiveView(std::shared_ptr<dds::Participant> participant, Server& server, LiveViewOptions options)
    : server_(server), options_(options), readers_(std::make_unique<Readers>()) {
  using dds::Role;
  namespace t = dds::topics;
  auto& r = *readers_;
  r.shape = std::make_unique<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>>(
      participant, t::kShape, Role::kSensorStream,
      [this](const wire_msgs::msg::WireShape& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        if (admit(kChannelShape)) send(kChannelShape, shape_update(m, options_.style), m.header().stamp());
      });
  r.truth = std::make_unique<dds::Subscriber<wire_msgs::msg::WireTruthPubSubType>>(
      participant, t::kTruth, Role::kSensorStream,
      [this](const wire_msgs::msg::WireTruth& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        if (admit(kChannelTruth)) send(kChannelTruth, truth_update(m, options_.style), m.header().stamp());
      });
  r.markers = std::make_unique<dds::Subscriber<wire_msgs::msg::MarkerSetPubSubType>>(
      participant, t::kMarkers, Role::kSensorStream,
      [this](const wire_msgs::msg::MarkerSet& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        if (admit(kChannelMarkers))
          send(kChannelMarkers, markers_update(m, options_.style), m.header().stamp());
      });
  r.scene = std::make_unique<dds::Subscriber<wire_msgs::msg::ScenePubSubType>>(
      participant, t::kScene, Role::kLatched, [this](const wire_msgs::msg::Scene& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        send(kChannelObstacles, obstacles_update(m), m.header().stamp());
      });
  r.plan = std::make_unique<dds::Subscriber<wire_msgs::msg::PlanResultPubSubType>>(
      participant, t::kPlanResult, Role::kReliable,
      [this](const wire_msgs::msg::PlanResult& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        if (m.success())
          send(kChannelPlan, plan_update(m.waypoints(), m.header().stamp(), options_.style),
               m.header().stamp());
      });
  r.task = std::make_unique<dds::Subscriber<wire_msgs::msg::TaskRequestPubSubType>>(
      participant, t::kTaskRequest, Role::kCommand,
      [this](const wire_msgs::msg::TaskRequest& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        const bool has_path = m.kind() == wire_msgs::msg::TaskRequest_Constants::TRACK ||
                              m.kind() == wire_msgs::msg::TaskRequest_Constants::OPEN_LOOP;
        if (has_path && !m.path().empty()) {
          send(kChannelPlan, plan_update(m.path(), m.header().stamp(), options_.style), m.header().stamp());
        }
      });
  r.state = std::make_unique<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>>(
      participant, t::kWireState, Role::kSensorStream,
      [this](const wire_msgs::msg::WireState& m, const dds::SampleMeta&) {
        received_.fetch_add(1);
        if (admit(kChannelWireState)) {
          send(kChannelWireState, wire_state_json(m), m.header().stamp());
          send(kChannelWrench, wrench_update(m, options_.style), m.header().stamp());
        }
      });
}

LiveView::~LiveView() = default;

bool LiveView::admit(ChannelId channel) {
  if (options_.max_rate_hz <= 0) return true;
  const auto period_ns = static_cast<std::int64_t>(1e9 / options_.max_rate_hz);
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch())
                               .count();
  auto& last = last_sent_ns_.at(channel);
  std::int64_t prev = last.load();
  if (prev != 0 && now - prev < period_ns) return false;
  return last.compare_exchange_strong(prev, now);
}

void LiveView::send(ChannelId channel, const nlohmann::json& message,
                    const builtin_interfaces::msg::Time& stamp) {
  std::int64_t ns = dds::from_msg_time(stamp);
  if (ns <= 0) ns = dds::now_ns();
  server_.publish(channel, message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  static_cast<std::uint64_t>(ns));
  forwarded_.fetch_add(1);
}

}  // namespace ftwire::view
