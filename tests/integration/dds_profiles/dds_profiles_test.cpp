/// Fast DDS XML profiles take effect in real processes over real DDS (issue 16): ftwire-sensing
/// and a peer process (ftwire_profile_peer, playing the simulator) are started with a profile,
/// a raw wrench goes from the peer to ftwire-sensing and a WireState back, and then the
/// processes' own resources are inspected in /proc: with profiles-udp-only.xml nothing under
/// /dev/shm is mapped or open (no shared-memory transport, no data sharing); with
/// profiles-localhost.xml every socket is a UDPv4 socket bound to 127.0.0.1. A profile that
/// cannot be applied stops the service with one line and exit code 3 (2 for a missing
/// dds.profiles_file, a configuration error). This test process itself has no participant.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr int kDomain = domain::kDdsProfiles;
constexpr const char* kEnv = "FASTRTPS_DEFAULT_PROFILES_FILE";

std::string profile(const std::string& name) {
  return std::string(FTWIRE_SOURCE_DIR) + "/deploy/dds/" + name;
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// Inodes of the sockets the process holds open (/proc/<pid>/fd → "socket:[inode]").
std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(e.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

/// "a.b.c.d:port" from the kernel's little-endian hex "0100007F:1CE8" (/proc/net/udp).
std::string ipv4_endpoint(const std::string& hex) {
  const auto colon = hex.find(':');
  const unsigned long addr = std::stoul(hex.substr(0, colon), nullptr, 16);
  const unsigned long port = std::stoul(hex.substr(colon + 1), nullptr, 16);
  std::ostringstream s;
  s << (addr & 0xff) << "." << ((addr >> 8) & 0xff) << "." << ((addr >> 16) & 0xff) << "."
    << ((addr >> 24) & 0xff) << ":" << port;
  return s.str();
}

/// The process's sockets per protocol table of its network namespace: table → local addresses
/// (IPv4 tables decoded, IPv6 as the kernel writes them).
std::map<std::string, std::vector<std::string>> sockets_of(pid_t pid) {
  const auto inodes = socket_inodes(pid);
  std::map<std::string, std::vector<std::string>> out;
  for (const std::string table : {"udp", "udp6", "tcp", "tcp6", "raw", "raw6"}) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/net/" + table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string sl, local, remote, st, queues, timer, retr, uid, timeout, inode;
      f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
      if (inodes.count(inode) == 0) continue;
      const bool v4 = table.back() != '6';
      out[table].push_back(v4 ? ipv4_endpoint(local) : local);
    }
  }
  return out;
}

/// What the process has of /dev/shm: mapped segments (/proc/<pid>/maps) and open files (fd).
std::vector<std::string> shm_usage(pid_t pid) {
  std::vector<std::string> found;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) found.push_back("mapped " + line.substr(at));
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(e.path(), ec).string();
    if (target.rfind("/dev/shm/", 0) == 0) found.push_back("open " + target);
  }
  return found;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x + "\n";
  return s;
}

/// ftwire-sensing and the peer on kDomain, both with the given extra environment; the service's
/// YAML gets `profiles_file` when `config_profile` is set.
class Profiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::unsetenv(kEnv); }  // children get only what a test gives them

  void TearDown() override {
    for (auto* p : {&peer_, &sensing_}) {
      if (*p) {
        EXPECT_EQ((*p)->terminate(), 0) << "SIGTERM must give exit 0\n" << (*p)->stderr_text();
      }
    }
  }

  void start(const std::vector<std::string>& env, const std::string& config_profile = "") {
    dir_ = temp_dir("dds-profiles");
    std::string yaml = "dds:\n  domain_id: " + std::to_string(kDomain) + "\n";
    if (!config_profile.empty()) yaml += "  profiles_file: " + config_profile + "\n";
    yaml += "ftwire-sensing:\n  fault_event_interval_s: 0.0\n";
    const std::string config = write_file(dir_, "sensing.yaml", yaml);
    sensing_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{binary("ftwire-sensing"), "--config", config}, env, dir_, "sensing");
    std::vector<std::string> peer_argv{binary("ftwire_profile_peer"), std::to_string(kDomain), "120"};
    if (!config_profile.empty()) peer_argv.push_back(config_profile);
    peer_ = std::make_unique<ChildProcess>(peer_argv, env, dir_, "peer");
  }

  /// True once the peer saw a WireState carrying one of its raw stamps.
  bool wait_roundtrip(std::chrono::seconds timeout = 30s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (peer_->stdout_text().find("roundtrip ") != std::string::npos) return true;
      if (!peer_->running() || !sensing_->running()) return false;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

  std::string logs() const {
    return "--- ftwire-sensing stderr:\n" + sensing_->stderr_text() + "--- peer stderr:\n" +
           peer_->stderr_text();
  }

  std::string dir_;
  std::unique_ptr<ChildProcess> sensing_;
  std::unique_ptr<ChildProcess> peer_;
};

/// The checks below would pass vacuously if /proc showed nothing: without a profile Fast DDS's
/// built-in transports (shared memory + UDPv4 on every interface) must be visible.
TEST_F(Profiles, WithoutProfileSharedMemoryIsVisible) {
  start({});
  ASSERT_TRUE(wait_roundtrip()) << logs();
  for (auto* p : {sensing_.get(), peer_.get()}) {
    EXPECT_FALSE(shm_usage(p->pid()).empty()) << "pid " << p->pid() << " shows no /dev/shm use";
    EXPECT_FALSE(sockets_of(p->pid())["udp"].empty()) << "pid " << p->pid() << " shows no UDPv4 socket";
  }
}

TEST_F(Profiles, UdpOnlyProfileFromEnvironmentOpensNoSharedMemory) {
  start({std::string(kEnv) + "=" + profile("profiles-udp-only.xml")});
  ASSERT_TRUE(wait_roundtrip()) << logs();
  for (auto* p : {sensing_.get(), peer_.get()}) {
    const auto shm = shm_usage(p->pid());
    EXPECT_TRUE(shm.empty()) << "pid " << p->pid() << " uses shared memory:\n" << join(shm);
    EXPECT_FALSE(sockets_of(p->pid())["udp"].empty());
  }
}

TEST_F(Profiles, UdpOnlyProfileFromConfigKeyOpensNoSharedMemory) {
  start({}, profile("profiles-udp-only.xml"));
  ASSERT_TRUE(wait_roundtrip()) << logs();
  for (auto* p : {sensing_.get(), peer_.get()}) {
    const auto shm = shm_usage(p->pid());
    EXPECT_TRUE(shm.empty()) << "pid " << p->pid() << " uses shared memory:\n" << join(shm);
  }
}

/// One file named twice (environment and dds.profiles_file, spelled differently) is one file,
/// not two that clash.
TEST_F(Profiles, SameFileFromEnvironmentAndConfigKeyIsLoadedOnce) {
  start({std::string(kEnv) + "=" + profile("profiles-udp-only.xml")},
        profile("../dds/profiles-udp-only.xml"));
  ASSERT_TRUE(wait_roundtrip()) << logs();
  for (auto* p : {sensing_.get(), peer_.get()}) {
    const auto shm = shm_usage(p->pid());
    EXPECT_TRUE(shm.empty()) << "pid " << p->pid() << " uses shared memory:\n" << join(shm);
  }
}

/// Every socket of the process is UDPv4 on 127.0.0.1, and nothing under /dev/shm is used.
void expect_loopback_only(pid_t pid) {
  const auto sockets = sockets_of(pid);
  ASSERT_TRUE(sockets.count("udp") == 1 && !sockets.at("udp").empty())
      << "pid " << pid << ": no UDPv4 socket";
  for (const auto& [table, locals] : sockets) {
    for (const auto& local : locals) {
      EXPECT_TRUE(table == "udp" && local.rfind("127.0.0.1:", 0) == 0)
          << "pid " << pid << " has a " << table << " socket on " << local
          << " (only UDPv4 on 127.0.0.1 allowed)";
    }
  }
  const auto shm = shm_usage(pid);
  EXPECT_TRUE(shm.empty()) << "pid " << pid << " uses shared memory:\n" << join(shm);
}

TEST_F(Profiles, LocalhostProfileKeepsEverySocketOnLoopbackAndProcessesStillTalk) {
  start({std::string(kEnv) + "=" + profile("profiles-localhost.xml")});
  ASSERT_TRUE(wait_roundtrip()) << logs();
  expect_loopback_only(sensing_->pid());
  expect_loopback_only(peer_->pid());
}

/// dds.profiles_file is loaded after the environment's file, so its default profile applies.
TEST_F(Profiles, ConfigKeyProfileWinsOverTheEnvironmentsOne) {
  start({std::string(kEnv) + "=" + profile("profiles-udp-only.xml")}, profile("profiles-localhost.xml"));
  ASSERT_TRUE(wait_roundtrip()) << logs();
  expect_loopback_only(sensing_->pid());
  expect_loopback_only(peer_->pid());
}

/// A service that cannot apply its profile stops at once: one line naming the file, exit 3
/// (middleware), or 2 when dds.profiles_file names no file (configuration).
TEST(ProfileErrors, UnusableProfileStopsTheServiceWithOneLine) {
  ::unsetenv(kEnv);
  const std::string dir = temp_dir("dds-profiles-errors");
  const std::string broken =
      write_file(dir, "broken.xml", "<dds><profiles><participant profile_name=\"x\">\n");
  const std::string missing = dir + "/missing.xml";
  const std::string clashing = write_file(dir, "clashing.xml", R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor><transport_id>ftwire_udp</transport_id><type>UDPv4</type></transport_descriptor>
    </transport_descriptors>
    <participant profile_name="clashing" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>ftwire_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
)");
  struct Case {
    std::string what;
    std::vector<std::string> env;
    std::string config_profile;
    int code;
    std::string must_name;
  };
  const std::vector<Case> cases = {
      {"malformed dds.profiles_file", {}, broken, 3, broken},
      {"malformed env file", {std::string(kEnv) + "=" + broken}, "", 3, broken},
      {"missing env file", {std::string(kEnv) + "=" + missing}, "", 3, missing},
      {"missing dds.profiles_file", {}, missing, 2, missing},
      // profiles.xml defined the transport "ftwire_udp" first: Fast DDS would skip this file's.
      {"clash with the environment's file",
       {std::string(kEnv) + "=" + profile("profiles.xml")},
       clashing,
       3,
       "ftwire_udp"},
  };
  for (const auto& c : cases) {
    std::string yaml = "dds:\n  domain_id: " + std::to_string(kDomain) + "\n";
    if (!c.config_profile.empty()) yaml += "  profiles_file: " + c.config_profile + "\n";
    const std::string config = write_file(dir, "sensing.yaml", yaml);
    ChildProcess p({binary("ftwire-sensing"), "--config", config}, c.env);
    const auto rc = p.wait(20s);
    EXPECT_TRUE(rc.has_value()) << c.what << ": the service did not stop";
    if (!rc) continue;
    const std::string err = p.stderr_text();
    EXPECT_EQ(*rc, c.code) << c.what << "\n" << err;
    EXPECT_EQ(count_lines(err), 1) << c.what << "\n" << err;
    EXPECT_NE(err.find(c.must_name), std::string::npos) << c.what << "\n" << err;
  }
}

}  // namespace
}  // namespace ftwire::test
