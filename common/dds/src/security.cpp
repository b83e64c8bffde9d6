#include "ftwire/dds/security.hpp"

#include <filesystem>
#include <utility>
#include <vector>

namespace ftwire::dds {

std::optional<std::string> SecurityConfig::validate() const {
  if (!enabled) return std::nullopt;
  const std::vector<std::pair<const char*, const std::string*>> files = {
      {"identity_ca", &identity_ca}, {"identity_certificate", &identity_certificate},
      {"private_key", &private_key}, {"permissions_ca", &permissions_ca},
      {"governance", &governance},   {"permissions", &permissions}};
  for (const auto& [key, path] : files) {
    if (path->empty() || !std::filesystem::is_regular_file(*path)) {
      return std::string("security.") + key + " file '" + *path + "' does not exist";
    }
  }
  return std::nullopt;
}

SecurityConfig security_from_dir(const std::string& dir, const std::string& identity) {
  const std::filesystem::path d(dir);
  const std::filesystem::path id = d / identity;
  SecurityConfig s;
  s.enabled = true;
  s.identity_ca = (d / "ca.pem").string();
  s.permissions_ca = s.identity_ca;
  s.governance = (d / "governance.p7s").string();
  s.identity_certificate = (id / "cert.pem").string();
  s.private_key = (id / "key.pem").string();
  s.permissions = (id / "permissions.p7s").string();
  return s;
}

}  // namespace ftwire::dds
