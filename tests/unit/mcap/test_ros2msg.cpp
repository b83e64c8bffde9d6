/// ros2msg schemas from idl/: every IDL file of the repository parses (the compiled-in copy is the
/// same set), WireState's schema is the rosidl text with its dependencies, rosidl type names,
/// topic mapping, and IDL the parser must refuse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ftwire/mcap/ros2_profile.hpp"
#include "ftwire/mcap/ros2msg.hpp"

namespace ftwire::mcap {
namespace {

TEST(Ros2Msg, EveryIdlFileParsesAndIsCompiledIn) {
  std::size_t files = 0;
  MsgLibrary fresh;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(FTWIRE_SOURCE_DIR) + "/idl")) {
    if (e.path().extension() != ".idl") continue;
    ++files;
    std::ifstream f(e.path());
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(fresh.add_idl(ss.str(), e.path().string()), std::nullopt);
  }
  EXPECT_GT(files, 25u);
  const auto& lib = project_messages();
  ASSERT_EQ(lib.types().size(), fresh.types().size());
  for (const auto& [name, d] : fresh.types()) {
    ASSERT_TRUE(lib.types().count(name)) << name;
    EXPECT_EQ(lib.types().at(name).text, d.text) << name << ": the compiled-in IDL is stale";
    EXPECT_TRUE(lib.schema(name)) << name << ": a type it uses is missing";
  }
}

TEST(Ros2Msg, WireStateSchema) {
  const auto s = project_messages().schema("wire_msgs/msg/WireState");
  ASSERT_TRUE(s);
  const std::string sep = std::string(80, '=') + "\n";
  const std::string expected =
      "uint32 FLAG_NAN=1\nuint32 FLAG_SATURATED=2\nuint32 FLAG_SPIKE=4\nuint32 FLAG_STALE=8\n"
      "uint32 FLAG_UNCALIBRATED=16\nuint32 FLAG_LOST=32\nuint32 FLAG_DEVICE_STATUS=65536\n"
      "uint32 FLAG_NO_ORIENTATION=131072\nuint32 FLAG_MALFORMED=262144\nuint32 FLAG_TARING=524288\n"
      "uint32 INVALID_MASK=196623\n"
      "std_msgs/Header header\nfloat64[6] a\nstring source\nuint32 flags\nuint64 seq\n"
      "builtin_interfaces/Time raw_stamp\n" +
      sep + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + sep +
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(*s, expected);
}

TEST(Ros2Msg, SequencesAndOctets) {
  const auto& t = project_messages().types();
  const auto& shape = t.at("wire_msgs/msg/WireShape").text;
  EXPECT_NE(shape.find("geometry_msgs/Point[] points\n"), std::string::npos) << shape;
  EXPECT_NE(shape.find("float64[] point_std\n"), std::string::npos) << shape;
  EXPECT_NE(t.at("sensor_msgs/msg/CompressedImage").text.find("uint8[] data\n"), std::string::npos);
  std::string err;
  const auto d =
      parse_idl("module p { module msg { struct S { sequence<double, 4> v; string<8> n; }; }; };", err);
  ASSERT_EQ(d.size(), 1u) << err;
  EXPECT_EQ(d[0].text, "float64[<=4] v\nstring<=8 n\n");
}

TEST(Ros2Msg, RefusesWhatItDoesNotKnow) {
  std::string err;
  EXPECT_TRUE(parse_idl("module p { module msg { struct S { long double x; }; }; };", err).empty());
  EXPECT_NE(err.find("line 1"), std::string::npos) << err;
  EXPECT_TRUE(parse_idl("module p { module msg {\n struct S { double x; };\n", err).empty());
  EXPECT_NE(err.find("not closed"), std::string::npos) << err;
  EXPECT_TRUE(parse_idl("struct S { double x; };", err).empty());
  EXPECT_TRUE(parse_idl("module p { module msg { union U { }; }; };", err).empty());
  EXPECT_TRUE(parse_idl("module p { module msg { struct S { foo::Bar b; }; }; };", err).empty());
  EXPECT_EQ(err.find('\n'), std::string::npos);
  MsgLibrary lib;
  ASSERT_EQ(lib.add_idl("module p { module msg { struct S { q::msg::Missing m; }; }; };", "s.idl"),
            std::nullopt);
  EXPECT_FALSE(lib.schema("p/msg/S"));  // a type it uses is unknown
  EXPECT_FALSE(lib.schema("p/msg/Nope"));
}

TEST(Ros2Profile, Names) {
  EXPECT_EQ(ros2::type_name("wire_msgs::msg::dds_::WireState_"), "wire_msgs/msg/WireState");
  EXPECT_EQ(ros2::type_name("geometry_msgs::msg::WrenchStamped"), "geometry_msgs/msg/WrenchStamped");
  EXPECT_EQ(ros2::ros_topic("rt/wire/ft"), "/wire/ft");
  EXPECT_EQ(ros2::dds_topic("/wire/ft"), "rt/wire/ft");
  EXPECT_EQ(ros2::dds_topic("rt/wire/ft"), "rt/wire/ft");
  const auto y = ros2::offered_qos_yaml(false, false, 8);
  EXPECT_NE(y.find("reliability: 2"), std::string::npos);
  EXPECT_NE(y.find("depth: 8"), std::string::npos);
}

}  // namespace
}  // namespace ftwire::mcap
