#include "ftwire/dataset/meta.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "ftwire/version.hpp"

namespace ftwire::dataset {

nlohmann::ordered_json make_meta(const Layout& layout, const nlohmann::ordered_json& fields) {
  using nlohmann::ordered_json;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  ordered_json m;
  m["format"] = "ftwire-samples/1 (shared/data layout + bus columns)";
  m["ftwire_version"] = kVersion;
  m["written_utc"] = stamp;
  m["frames"] = {
      {"wrench",
       "tau_x..f_z: WireState.a, base gripper's wire frame (x along the wire's tangent at the base), "
       "torque first, the wrench the wire exerts on the base gripper"},
      {"raw", "raw_tau_x..raw_f_z: the F/T sensor's own frame"},
      {"markers", "m*, p*, s*: base gripper's wire frame, origin at the wire's base point"},
      {"b", "b_*: second gripper's wire frame in the base gripper's wire frame"},
      {"world", "base_*, second_*: both grippers' wire frames in the world"}};
  m["units"] = {{"torque", "N·m"},
                {"force", "N"},
                {"position", "m"},
                {"time", "s"},
                {"quaternion", "w, x, y, z (unit)"},
                {"std", "m"}};
  m["layout"] = {{"markers", layout.markers},         {"poly_points", layout.poly_points},
                 {"poly_degree", layout.poly_degree}, {"shape_points", layout.shape_points},
                 {"columns", layout.columns()},       {"extra", layout.extra}};
  for (const auto& [k, v] : fields.items()) m[k] = v;
  return m;
}

std::optional<std::string> write_meta(const std::string& dir, const nlohmann::ordered_json& meta) {
  const std::filesystem::path final_path = std::filesystem::path(dir) / "meta.json";
  const std::filesystem::path tmp = std::filesystem::path(dir) / ".meta.json.tmp";
  {
    std::ofstream f(tmp);
    if (!f) return "meta.json: cannot write '" + tmp.string() + "'";
    f << meta.dump(2) << '\n';
    if (!f) return "meta.json: write to '" + tmp.string() + "' failed";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) return "meta.json: cannot rename into '" + final_path.string() + "': " + ec.message();
  return std::nullopt;
}

}  // namespace ftwire::dataset
