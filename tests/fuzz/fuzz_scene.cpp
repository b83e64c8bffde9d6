// Fuzz harness: scene files (collision::parse_scene; `ftwire plan --scene`, ftwire-plan, the sim).
//
// Input: YAML text. Invariants (scene.hpp's contract): every refusal is a SceneError with one line
// starting with the source name; an accepted scene validates, and to_yaml → parse_scene gives the
// same obstacles and gripper shapes back (names, types, sizes, poses).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "ftwire/collision/scene.hpp"
#include "fuzz_check.hpp"
#include "fuzz_temp_file.hpp"

namespace col = ftwire::collision;

namespace {
bool same(const col::Obstacle& x, const col::Obstacle& y) {
  return x.name == y.name && x.type == y.type && (x.size - y.size).cwiseAbs().maxCoeff() <= 1e-12 &&
         std::abs(x.radius - y.radius) <= 1e-12 && std::abs(x.length - y.length) <= 1e-12 &&
         (x.pose.matrix() - y.pose.matrix()).cwiseAbs().maxCoeff() <= 1e-9;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  col::Scene scene;
  try {
    scene = col::parse_scene(text, "fuzz.yaml");
  } catch (const col::SceneError& e) {
    const std::string m = e.what();
    FTWIRE_FUZZ_CHECK(ftwire::fuzz::one_line(m), "message is not one line: " + m);
    FTWIRE_FUZZ_CHECK(m.rfind("fuzz.yaml", 0) == 0, "message does not name the source: " + m);
    return 0;
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("parse_scene threw a non-SceneError: ") + e.what());
  }
  const auto invalid = scene.validate();
  FTWIRE_FUZZ_CHECK(!invalid, "accepted scene does not validate: " + invalid.value_or(""));
  col::Scene back;
  try {
    back = col::parse_scene(col::to_yaml(scene), "again.yaml");
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("to_yaml does not load again: ") + e.what());
  }
  FTWIRE_FUZZ_CHECK(
      back.obstacles.size() == scene.obstacles.size() && back.grippers.size() == scene.grippers.size(),
      "round trip changed the counts");
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    FTWIRE_FUZZ_CHECK(same(back.obstacles[i], scene.obstacles[i]),
                      "round trip changed obstacle " + std::to_string(i));
  for (std::size_t i = 0; i < scene.grippers.size(); ++i)
    FTWIRE_FUZZ_CHECK(same(back.grippers[i].shape, scene.grippers[i].shape) &&
                          back.grippers[i].attach == scene.grippers[i].attach,
                      "round trip changed gripper shape " + std::to_string(i));
  return 0;
}
