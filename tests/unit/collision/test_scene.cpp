// Scene YAML: round trip and one-line errors for malformed files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "ftwire/collision/scene.hpp"

namespace ftwire::collision {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "test.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& yaml, const std::string& fragment) {
  const std::string err = error_of(yaml);
  ASSERT_FALSE(err.empty()) << "accepted: " << yaml;
  EXPECT_NE(err.find(fragment), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << "not one line: " << err;
  EXPECT_EQ(err.rfind("test.yaml", 0), 0u) << err;
}

TEST(Scene, ParsesAllShapesAndPoses) {
  const Scene s = parse_scene(R"(
name: demo
problem: {ignored: true}
obstacles:
  - {name: a, type: box, size: [0.1, 0.2, 0.3], position: [1, 2, 3]}
  - {name: b, type: box, half_size: [0.05, 0.1, 0.15], rpy: [0, 0, 1.5707963267948966]}
  - {name: c, type: cylinder, radius: 0.02, length: 0.5, quaternion: [0.7071067811865476, 0.7071067811865476, 0, 0]}
  - {name: d, type: sphere, radius: 0.03}
grippers:
  - {name: g, attach: tip, type: sphere, radius: 0.01}
)");
  EXPECT_EQ(s.name, "demo");
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].size, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.obstacles[0].pose.translation(), Vec3(1, 2, 3));
  EXPECT_NEAR((s.obstacles[1].size - Vec3(0.1, 0.2, 0.3)).norm(), 0.0, 1e-15);  // half sizes doubled
  // yaw 90°: x → y
  EXPECT_NEAR((s.obstacles[1].pose.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  // quaternion 90° about x: the cylinder's z goes to −y
  EXPECT_NEAR((s.obstacles[2].pose.linear() * Vec3::UnitZ() + Vec3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.obstacles[3].type, ShapeType::kSphere);
  ASSERT_EQ(s.grippers.size(), 1u);
  EXPECT_EQ(s.grippers[0].attach, Attachment::kTip);
}

TEST(Scene, SaveLoadRoundTrip) {
  Scene s;
  s.name = "rt";
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Vec3(0.1, -0.2, 0.3);
  s.obstacles.push_back(Obstacle::box("b", {0.1, 0.2, 0.3}, p));
  s.obstacles.push_back(Obstacle::cylinder("c", 0.02, 0.4, p));
  s.obstacles.push_back(Obstacle::sphere("s", 0.05));
  s.grippers.push_back({Obstacle::sphere("g", 0.01), Attachment::kTip});
  const auto path = std::filesystem::temp_directory_path() / "ftwire_scene_roundtrip.yaml";
  save_scene(s, path.string());
  const Scene r = load_scene(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(r.obstacles.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.obstacles[i].name, s.obstacles[i].name);
    EXPECT_EQ(r.obstacles[i].type, s.obstacles[i].type);
    EXPECT_NEAR((r.obstacles[i].size - s.obstacles[i].size).norm(), 0.0, 1e-15);
    EXPECT_DOUBLE_EQ(r.obstacles[i].radius, s.obstacles[i].radius);
    EXPECT_DOUBLE_EQ(r.obstacles[i].length, s.obstacles[i].length);
    EXPECT_NEAR((r.obstacles[i].pose.matrix() - s.obstacles[i].pose.matrix()).norm(), 0.0, 1e-12);
  }
  ASSERT_EQ(r.grippers.size(), 1u);
  EXPECT_EQ(r.grippers[0].attach, Attachment::kTip);
}

TEST(Scene, MalformedFilesGiveOneLineErrors) {
  expect_error("obstacles: [", "YAML syntax error");
  expect_error("just a string", "must be a YAML map");
  expect_error("name: x\n", "missing 'obstacles'");
  expect_error("obstacles: {a: 1}", "'obstacles' must be a list");
  expect_error("obstacles:\n  - {type: cube}", "unknown type 'cube'");
  expect_error("obstacles:\n  - {name: p}", "missing 'type'");
  expect_error("obstacles:\n  - {name: p, type: box}", "box needs 'size'");
  expect_error("obstacles:\n  - {type: box, size: [1, 2]}", "list of 3 numbers");
  expect_error("obstacles:\n  - {type: box, size: [1, two, 3]}", "must be a number, got 'two'");
  expect_error("obstacles:\n  - {type: sphere, radius: -0.1}", "radius must be > 0");
  expect_error("obstacles:\n  - {type: sphere, radius: 0.1, raduis: 2}", "unknown key 'raduis'");
  expect_error("obstacles:\n  - {type: sphere, radius: 0.1, size: [1, 1, 1]}", "does not apply");
  expect_error("obstacles:\n  - {type: sphere, radius: 0.1, quaternion: [2, 0, 0, 0]}", "unit norm");
  expect_error("obstacles: []\ngrippers:\n  - {type: sphere, radius: 0.1, attach: elbow}",
               "attach must be 'base' or 'tip'");
  // The YAML line is reported: the bad obstacle is on line 4.
  expect_error("name: x\nobstacles:\n  - {type: sphere, radius: 0.1}\n  - {type: sphere, radius: 0}\n",
               "test.yaml:4:");
}

TEST(Scene, MissingFile) {
  try {
    load_scene("/nonexistent/scene.yaml");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.yaml: cannot open scene file");
  }
}

}  // namespace
}  // namespace ftwire::collision
