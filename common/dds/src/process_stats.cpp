#include "ftwire/dds/process_stats.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <string>

namespace ftwire::dds {

namespace {
/// Resident pages of /proc/<who>/statm in MiB, or `fallback` when the file cannot be read.
double statm_resident_mib(const std::string& who, double fallback) {
  std::ifstream in("/proc/" + who + "/statm");
  long pages_total = 0;
  long pages_resident = 0;
  if (!(in >> pages_total >> pages_resident)) return fallback;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}
}  // namespace

double resident_mib() { return statm_resident_mib("self", 0.0); }

double resident_mib(int pid) { return statm_resident_mib(std::to_string(pid), std::nan("")); }

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

}  // namespace ftwire::dds
