#pragma once
/// @file The Foxglove WebSocket protocol (`foxglove.websocket.v1`, server side): the JSON
/// messages a server sends (serverInfo, advertise, status), the header of a binary message-data
/// frame, and the parsing of what a client sends (subscribe, unsubscribe; everything else is
/// reported as unsupported). Spec: github.com/foxglove/ws-protocol, docs/spec.md.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ftwire::view::foxglove {

/// The WebSocket subprotocol a Foxglove client offers and the server must select.
inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

/// One advertised channel: a topic with the schema its messages follow.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;                           ///< e.g. "/wire/shape"
  std::string encoding = "json";               ///< message encoding
  std::string schema_name;                     ///< e.g. "foxglove.SceneUpdate"
  std::string schema;                          ///< the schema text (a JSON Schema document)
  std::string schema_encoding = "jsonschema";  ///< how `schema` is written
};

/// Status levels of the `status` message.
enum class Level : int { kInfo = 0, kWarning = 1, kError = 2 };

/// `serverInfo`: sent first on every connection (no capabilities: the server only publishes).
std::string server_info(std::string_view name, std::string_view session_id);
/// `advertise` of the given channels.
std::string advertise(const std::vector<Channel>& channels);
/// `status`: how the server answers a client message it cannot act on.
std::string status(Level level, std::string_view message);

/// Opcode 0x01 (message data), subscription id (uint32) and receive time (uint64 ns since the
/// epoch), little endian: what precedes a message's payload in a binary frame.
std::array<std::uint8_t, 13> message_data_header(std::uint32_t subscription_id, std::uint64_t stamp_ns);

/// A parsed client text message.
struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe, kUnsupported };
  Kind kind = Kind::kUnsupported;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscribe;  ///< (subscription id, channel id)
  std::vector<std::uint32_t> unsubscribe;                          ///< subscription ids
  std::string op;                                                  ///< the op name as sent
};

/// Parses a client's text message. Malformed (not JSON, no "op", ids not unsigned 32-bit
/// integers): nothing, and a one-line reason in *error.
std::optional<ClientOp> parse_client_message(std::string_view text, std::string* error);

}  // namespace ftwire::view::foxglove
