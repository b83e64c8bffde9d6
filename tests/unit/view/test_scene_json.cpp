/// ftwire messages → Foxglove SceneUpdate JSON: geometry kept exactly, non-finite points left
/// out, obstacle sizes per Foxglove's conventions, arrows along the wrench.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "ftwire/view/scene_json.hpp"

namespace ftwire::view {
namespace {

geometry_msgs::msg::Point pt(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

TEST(SceneJson, ShapeIsALineStripOfTheFinitePoints) {
  wire_msgs::msg::WireShape m;
  m.header().stamp().sec(12);
  m.header().stamp().nanosec(34);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.points({pt(0, 0, 0), pt(0.1, 0.2, 0.3), pt(nan, 0, 0), pt(0.4, -0.5, 0.6)});
  const auto j = shape_update(m);
  const auto& e = j["entities"].at(0);
  EXPECT_EQ(e["frame_id"], kFrameId);
  EXPECT_EQ(e["id"], "estimate");
  EXPECT_EQ(e["timestamp"]["sec"], 12);
  EXPECT_EQ(e["timestamp"]["nsec"], 34);
  const auto& line = e["lines"].at(0);
  EXPECT_EQ(line["type"], 0);  // LINE_STRIP
  ASSERT_EQ(line["points"].size(), 3U);
  EXPECT_EQ(line["points"][2]["y"], -0.5);
  EXPECT_EQ(line["color"]["g"], colors::kEstimate.g);
  EXPECT_EQ(j.dump().find("null"), std::string::npos);
}

TEST(SceneJson, ObstaclesFollowFoxgloveSizes) {
  wire_msgs::msg::Scene s;
  wire_msgs::msg::Obstacle o;
  o.id("c");
  o.kind(wire_msgs::msg::Obstacle_Constants::CYLINDER);
  o.radius(0.05);
  o.length(0.4);
  o.pose().orientation().z(2.0);  // not normalised: sent normalised
  wire_msgs::msg::Obstacle bad = o;
  bad.kind(42);
  s.obstacles({o, bad});
  const auto j = obstacles_update(s);
  EXPECT_EQ(j["deletions"].at(0)["type"], 1);  // ALL: the scene replaces the previous one
  ASSERT_EQ(j["entities"].size(), 1U);         // the unknown kind is not drawn
  const auto& c = j["entities"][0]["cylinders"].at(0);
  EXPECT_DOUBLE_EQ(c["size"]["x"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(c["size"]["z"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(c["pose"]["orientation"]["z"].get<double>(), 1.0);
}

TEST(SceneJson, ArrowsPointAlongForceAndTorque) {
  wire_msgs::msg::WireState m;
  m.a({0.0, 0.3, 0.0, 3.0, -4.0, 0.0});  // τ along y, f = (3, -4, 0) N, |f| = 5 N
  SceneStyle style;
  const auto j = wrench_update(m, style);
  const auto& arrows = j["entities"][0]["arrows"];
  ASSERT_EQ(arrows.size(), 2U);
  for (int k = 0; k < 2; ++k) {
    const auto& q = arrows[k]["pose"]["orientation"];
    const Eigen::Quaterniond quat(q["w"].get<double>(), q["x"].get<double>(), q["y"].get<double>(),
                                  q["z"].get<double>());
    const Eigen::Vector3d dir = quat * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d want = k == 0 ? Eigen::Vector3d(0.6, -0.8, 0) : Eigen::Vector3d(0, 1, 0);
    EXPECT_NEAR((dir - want).norm(), 0.0, 1e-12) << k;
    const double len = arrows[k]["shaft_length"].get<double>() + arrows[k]["head_length"].get<double>();
    EXPECT_NEAR(len, k == 0 ? 5.0 * style.force_scale_m_per_n : 0.3 * style.torque_scale_m_per_nm, 1e-12);
  }
  m.a({0, 0, 0, 0, 0, 0});  // no wrench: no arrows (a zero-length arrow has no direction)
  EXPECT_TRUE(wrench_update(m)["entities"][0]["arrows"].empty());
  m.a({std::nan(""), 0, 0, 0, 0, 0});
  const auto ws = wire_state_json(m);
  EXPECT_TRUE(ws["a"][0].is_null());
  EXPECT_TRUE(ws["torque"]["x"].is_null());
}

TEST(SceneJson, PlanIsPathOfTheSecondGripperAndTheLastShape) {
  std::vector<wire_msgs::msg::Waypoint> w(3);
  for (int i = 0; i < 3; ++i) w[static_cast<std::size_t>(i)].b().position(pt(i, 2 * i, 3 * i));
  w[2].shape({pt(1, 1, 1), pt(2, 2, 2)});
  builtin_interfaces::msg::Time t;
  const auto j = plan_update(w, t);
  ASSERT_EQ(j["entities"].size(), 2U);
  EXPECT_EQ(j["entities"][0]["id"], "path");
  EXPECT_EQ(j["entities"][0]["lines"][0]["points"][2]["z"], 6.0);
  EXPECT_EQ(j["entities"][1]["id"], "goal");
  EXPECT_EQ(j["entities"][1]["lines"][0]["points"].size(), 2U);
  EXPECT_TRUE(plan_update({}, t)["entities"].empty());
}

TEST(SceneJson, SchemasAreJsonSchemaObjects) {
  for (const auto& text : {scene_update_schema(), wire_state_schema()}) {
    const auto j = nlohmann::json::parse(text);
    EXPECT_EQ(j["type"], "object");
    EXPECT_TRUE(j["properties"].is_object());
  }
}

}  // namespace
}  // namespace ftwire::view
