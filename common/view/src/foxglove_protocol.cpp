#include "ftwire/view/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace ftwire::view::foxglove {
namespace {

using nlohmann::json;

/// An unsigned 32-bit id from a JSON value, or nothing.
std::optional<std::uint32_t> as_id(const json& v) {
  if (!v.is_number_integer() && !v.is_number_unsigned()) return std::nullopt;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max()) return std::nullopt;
    return static_cast<std::uint32_t>(u);
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) return std::nullopt;
  return static_cast<std::uint32_t>(i);
}

/// The unsigned 32-bit id in field `key` of object `s`; false if absent or not such an id.
bool field_id(const json& s, const char* key, std::uint32_t* out) {
  if (!s.is_object() || !s.contains(key)) return false;
  const auto v = as_id(s[key]);
  if (!v.has_value()) return false;
  *out = v.value();
  return true;
}

}  // namespace

std::string server_info(std::string_view name, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", std::string(name)},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", std::string(session_id)}}
      .dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(Level level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::array<std::uint8_t, 13> message_data_header(std::uint32_t subscription_id, std::uint64_t stamp_ns) {
  std::array<std::uint8_t, 13> h{};
  h[0] = 0x01;
  for (int i = 0; i < 4; ++i) h[1 + i] = static_cast<std::uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) h[5 + i] = static_cast<std::uint8_t>(stamp_ns >> (8 * i));
  return h;
}

std::optional<ClientOp> parse_client_message(std::string_view text, std::string* error) {
  const json m = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (m.is_discarded()) {
    if (error != nullptr) *error = "message is not valid JSON";
    return std::nullopt;
  }
  if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
    if (error != nullptr) *error = "message has no string field \"op\"";
    return std::nullopt;
  }
  ClientOp op;
  op.op = m["op"].get<std::string>();
  if (op.op == "subscribe") {
    op.kind = ClientOp::Kind::kSubscribe;
    if (!m.contains("subscriptions") || !m["subscriptions"].is_array()) {
      if (error != nullptr) *error = "subscribe: \"subscriptions\" must be an array";
      return std::nullopt;
    }
    for (const auto& s : m["subscriptions"]) {
      std::uint32_t id = 0;
      std::uint32_t ch = 0;
      if (!field_id(s, "id", &id) || !field_id(s, "channelId", &ch)) {
        if (error != nullptr)
          *error = "subscribe: each subscription needs unsigned 32-bit \"id\" and \"channelId\"";
        return std::nullopt;
      }
      op.subscribe.emplace_back(id, ch);
    }
  } else if (op.op == "unsubscribe") {
    op.kind = ClientOp::Kind::kUnsubscribe;
    if (!m.contains("subscriptionIds") || !m["subscriptionIds"].is_array()) {
      if (error != nullptr) *error = "unsubscribe: \"subscriptionIds\" must be an array";
      return std::nullopt;
    }
    for (const auto& s : m["subscriptionIds"]) {
      const auto id = as_id(s);
      if (!id) {
        if (error != nullptr) *error = "unsubscribe: subscription ids must be unsigned 32-bit integers";
        return std::nullopt;
      }
      op.unsubscribe.push_back(*id);
    }
  }
  return op;
}

}  // namespace ftwire::view::foxglove
