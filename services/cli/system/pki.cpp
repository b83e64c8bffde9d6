#include "system/pki.hpp"

#include <filesystem>

#include "ftwire/process/child_process.hpp"
#include "system/system.hpp"

namespace ftwire::cli::system {

std::string make_pki_script() {
  namespace fs = std::filesystem;
  const fs::path installed = fs::path(process::executable_dir()) / "../share/ftwire/security/make-pki.sh";
  if (fs::is_regular_file(installed)) return installed.lexically_normal().string();
#ifdef FTWIRE_SOURCE_DIR
  const fs::path source = fs::path(FTWIRE_SOURCE_DIR) / "deploy/security/make-pki.sh";
  if (fs::is_regular_file(source)) return source.string();
#endif
  throw Abort("make-pki.sh not found (looked in " + installed.lexically_normal().string() +
              " and the source tree's deploy/security)");
}

void make_pki(const std::string& dir) {
  process::ChildProcess p({"/bin/bash", make_pki_script(), dir});
  const auto rc = p.wait(std::chrono::seconds(120));
  if (!rc) p.terminate();
  if (rc != 0) {
    std::string err = p.stderr_text();
    while (!err.empty() && err.back() == '\n') err.pop_back();
    const auto nl = err.rfind('\n');
    throw Abort("make-pki.sh " + dir + " failed: " + (nl == std::string::npos ? err : err.substr(nl + 1)));
  }
}

}  // namespace ftwire::cli::system
