#pragma once
/// @file The live view: subscribes to ftwire's DDS topics and publishes them on a Foxglove
/// server as the channels below (SceneUpdate JSON; the wire state as JSON for plots).
/// Sensor streams are thinned to at most `max_rate_hz` per channel (newest sample wins);
/// latched and reliable topics (scene, plan, task path) are always forwarded. The DDS callbacks
/// only convert and hand over (Server::publish never blocks).
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "ftwire/dds/participant.hpp"
#include "ftwire/view/foxglove_server.hpp"
#include "ftwire/view/scene_json.hpp"

namespace ftwire::view {

/// Channel ids (and topics) advertised by the live view.
enum ChannelId : std::uint32_t {
  kChannelShape = 1,  ///< /wire/shape: estimated shape (rt/wire/shape)
  kChannelTruth,      ///< /wire/truth: simulator's true shape (rt/wire/sim/truth)
  kChannelMarkers,    ///< /wire/markers: mocap markers (rt/wire/markers)
  kChannelObstacles,  ///< /wire/obstacles: the scene (rt/wire/scene)
  kChannelPlan,       ///< /wire/plan: planned path and goal shape (rt/wire/plan/result, task paths)
  kChannelWrench,     ///< /wire/wrench: force and torque arrows (rt/wire/ft)
  kChannelWireState,  ///< /wire/ft: the wire state a for plots (rt/wire/ft)
};

struct LiveViewOptions {
  double max_rate_hz = 60.0;  ///< per sensor-stream channel; ≤ 0: every sample
  SceneStyle style;
};

class LiveView {
 public:
  /// The channels, with schemas, that LiveView publishes.
  static std::vector<foxglove::Channel> channels();

  /// Subscribes on `participant` and publishes on `server` (which must outlive this).
  LiveView(std::shared_ptr<dds::Participant> participant, Server& server, LiveViewOptions options = {});
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  /// DDS samples received, and those forwarded, over all topics.
  std::uint64_t received() const { return received_.load(); }
  std::uint64_t forwarded() const { return forwarded_.load(); }

 private:
  /// True if a sample on `channel` may be forwarded now (rate limit); updates the gate.
  bool admit(ChannelId channel);
  void send(ChannelId channel, const nlohmann::json& message, const builtin_interfaces::msg::Time& stamp);

  struct Readers;
  Server& server_;
  LiveViewOptions options_;
  std::array<std::atomic<std::int64_t>, 8> last_sent_ns_{};
  std::atomic<std::uint64_t> received_{0}, forwarded_{0};
  std::unique_ptr<Readers> readers_;  // last: destroyed first, so no callback runs on a dead object
};

}  // namespace ftwire::view
