#pragma once
/// @file A per-process scratch file for harnesses whose parser takes a path: the input bytes are
/// written to it before each call (tmpfs when available, so a run does not wear a disk).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace ftwire::fuzz {

/// Writes `data` to this process's scratch file `<stem>-<pid><ext>` and returns its path.
inline std::string write_temp_file(const std::string& stem, const std::string& ext, const std::uint8_t* data,
                                   std::size_t size) {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path = std::string(dir) + "/ftwire-fuzz-" + stem + "-" + std::to_string(getpid()) + ext;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// True when `m` is one non-empty line (no CR or LF).
inline bool one_line(const std::string& m) {
  return !m.empty() && m.find('\n') == std::string::npos && m.find('\r') == std::string::npos;
}

}  // namespace ftwire::fuzz
