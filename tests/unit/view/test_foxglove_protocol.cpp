/// The Foxglove protocol pieces against the spec (docs/spec.md of foxglove/ws-protocol).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ftwire/view/foxglove_protocol.hpp"

namespace ftwire::view::foxglove {
namespace {

TEST(FoxgloveProtocol, MessageDataHeaderIsLittleEndian) {
  const auto h = message_data_header(0x04030201U, 0x0807060504030201ULL);
  EXPECT_EQ(h[0], 0x01);  // opcode MESSAGE_DATA
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h[1 + i], i + 1) << i;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(h[5 + i], i + 1) << i;
}

TEST(FoxgloveProtocol, AdvertiseListsEveryField) {
  const auto j =
      nlohmann::json::parse(advertise({{7, "/a", "json", "foxglove.SceneUpdate", "{}", "jsonschema"}}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 1U);
  EXPECT_EQ(j["channels"][0]["id"], 7);
  EXPECT_EQ(j["channels"][0]["topic"], "/a");
  EXPECT_EQ(j["channels"][0]["schemaName"], "foxglove.SceneUpdate");
  EXPECT_EQ(j["channels"][0]["schemaEncoding"], "jsonschema");
  const auto info = nlohmann::json::parse(server_info("x", "1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_TRUE(info["capabilities"].empty());  // no client publish, parameters, services
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  std::string error;
  auto op = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":9,"channelId":1}]})", &error);
  ASSERT_TRUE(op) << error;
  EXPECT_EQ(op->kind, ClientOp::Kind::kSubscribe);
  ASSERT_EQ(op->subscribe.size(), 2U);
  EXPECT_EQ(op->subscribe[1].first, 9U);
  EXPECT_EQ(op->subscribe[1].second, 1U);
  op = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[4294967295]})", &error);
  ASSERT_TRUE(op) << error;
  EXPECT_EQ(op->unsubscribe.at(0), 4294967295U);
  op = parse_client_message(R"({"op":"getParameters","parameterNames":[]})", &error);
  ASSERT_TRUE(op);
  EXPECT_EQ(op->kind, ClientOp::Kind::kUnsupported);
  EXPECT_EQ(op->op, "getParameters");
}

TEST(FoxgloveProtocol, RejectsMalformedMessagesWithAReason) {
  for (const char* bad :
       {"", "not json", "[1]", R"({"op":1})", R"({"op":"subscribe"})",
        R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
        R"({"op":"subscribe","subscriptions":[3]})", R"({"op":"unsubscribe","subscriptionIds":["a"]})"}) {
    std::string error;
    EXPECT_FALSE(parse_client_message(bad, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line";
  }
}

TEST(FoxgloveProtocol, StatusSurvivesInvalidUtf8) {
  const auto j = nlohmann::json::parse(status(Level::kWarning, "bad \xff byte"));
  EXPECT_EQ(j["level"], 1);
  EXPECT_EQ(j["op"], "status");
}

}  // namespace
}  // namespace ftwire::view::foxglove
