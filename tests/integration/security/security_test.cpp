/// DDS Security end to end (issue 17): a PKI made by deploy/security/make-pki.sh in a temporary
/// folder, ftwire-sim, ftwire-sensing and ftwire-arm as real processes with their own
/// identities (`--secure DIR`), this test process as the operator (its identity, to watch the
/// robot), and ftwire_security_peer processes as the strangers:
///   (a) without credentials: no ftwire endpoint discovered, no sample of rt/wire/ft;
///   (b) an identity issued by another CA (claiming to be ftwire-operator): not authenticated;
///   (c) a valid identity without the right to command: the robot's last command id stays where
///       it was and ftwire-arm answers none of its task requests, both when its own access
///       control refuses the writers and when it forges permissions (signed by another CA) so
///       that it can make them; the same peer with the operator's identity does move the robot;
///   (d) a tampered or foreign permissions file or governance: the service refuses to start with
///       one line on stderr, exit code 3.
/// Every check that something does NOT arrive is paired with one that it arrives at the same time
/// for the operator, so the negative results cannot come from a dead system.
#include <gtest/gtest.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/handshake_watch.hpp"
#include "ftwire/dds/participant.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr int kDomain = domain::kSecurity;
const std::vector<std::string> kServices = {"ftwire-sim", "ftwire-sensing", "ftwire-arm"};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// key=value pairs of the peer's "summary …" line (empty when it printed none).
std::map<std::string, std::string> summary_of(const std::string& out) {
  std::map<std::string, std::string> kv;
  const auto at = out.rfind("summary ");
  if (at == std::string::npos) return kv;
  std::istringstream line(out.substr(at + 8, out.find('\n', at) - at - 8));
  std::string item;
  while (line >> item) {
    const auto eq = item.find('=');
    if (eq != std::string::npos) kv[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return kv;
}
int as_int(const std::map<std::string, std::string>& kv, const std::string& key) {
  const auto it = kv.find(key);
  return it == kv.end() ? -1 : std::stoi(it->second);
}

/// The PKI and the secured services, shared by every test of the suite (started once).
class Secured : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(temp_dir("security"));
    pki_ = new std::string(*dir_ + "/pki");
    ChildProcess make(
        {"/bin/bash", std::string(FTWIRE_SOURCE_DIR) + "/deploy/security/make-pki.sh", "--test", *pki_}, {},
        *dir_, "make-pki");
    const auto rc = make.wait(120s);
    ASSERT_TRUE(rc.has_value() && *rc == 0) << make.stderr_text();
    const std::string config = *dir_ + "/ftwire.yaml";
    write(config, "dds: {domain_id: " + std::to_string(kDomain) + ", security: {dir: " + *pki_ +
                      "}}\n"
                      "ftwire-sim:\n  mode: realtime\n  tick: 0.01\n  truth_rate_hz: 50\n"
                      "  world: {seed: 1, wire: {preset: nitinol-3mm-820}}\n"
                      "ftwire-sensing:\n  driver: sim\n"
                      "ftwire-arm: {samples: 5}\n");
    config_ = new std::string(config);
    services_ = new std::vector<std::unique_ptr<ChildProcess>>;
    for (std::size_t i = 0; i < kServices.size(); ++i) services_->push_back(start(i));
    // The operator: this process, with the operator's identity.
    dds::ParticipantConfig pc;
    pc.domain_id = kDomain;
    pc.name = "security-test-operator";
    pc.security = dds::security_from_dir(*pki_, dds::kOperatorIdentity);
    std::string error;
    operator_ = new std::shared_ptr<dds::Participant>(dds::Participant::create(pc, &error));
    ASSERT_TRUE(*operator_) << error;
    state_ = new dds::Subscriber<wire_msgs::msg::WireStatePubSubType>(*operator_, dds::topics::kWireState,
                                                                      dds::Role::kSensorStream);
    arm_ = new dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>(*operator_, dds::topics::kArmState,
                                                                   dds::Role::kSensorStream);
    status_ = new dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>(
        *operator_, dds::topics::kTaskStatus, dds::Role::kReliable,
        dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>::Callback{}, dds::QosOptions{}, 1024);
    authenticate_all();
  }

  static std::unique_ptr<ChildProcess> start(std::size_t i) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{binary(kServices[i]), "--config", *config_}, std::vector<std::string>{},
        *dir_, kServices[i]);
  }

  /// What `ftwire demo --secure` does before it starts (dds::HandshakeWatch, the same policy):
  /// waits until every service has authenticated every other and the operator, restarting the
  /// service the watch names when a handshake stalls (Fast DDS 2.9 leaves a pair stalled now and
  /// then on a loaded machine; at most 3 restarts).
  static void authenticate_all() {
    dds::Subscriber<wire_msgs::msg::HealthPubSubType> health(*operator_, dds::topics::kHealth,
                                                             dds::Role::kHealth);
    dds::HandshakeWatch watch(kServices, "security-test-operator");
    auto end = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < end) {
      for (const auto& h : health.take_all()) watch.add(h);
      if (watch.complete(std::chrono::steady_clock::now())) return;
      if (const auto stall = watch.stalled()) {
        ASSERT_LT(restarts_, 3) << "the handshake of " << stall->reporter << " with " << stall->peer
                                << " stalled again\n"
                                << logs();
        std::cerr << "handshake of " << stall->reporter << " with " << stall->peer << " stalled: restarting "
                  << stall->restart << "\n";
        const auto i = static_cast<std::size_t>(
            std::find(kServices.begin(), kServices.end(), stall->restart) - kServices.begin());
        EXPECT_EQ((*services_)[i]->terminate(), 0) << "SIGTERM must give exit 0";
        (*services_)[i] = start(i);
        ++restarts_;
        watch.reset();
        end = std::chrono::steady_clock::now() + 60s;
      }
      std::this_thread::sleep_for(100ms);
    }
    FAIL() << "services not all authenticated with each other within 60 s\n" << logs();
  }

  static void TearDownTestSuite() {
    delete status_;
    delete arm_;
    delete state_;
    delete operator_;
    if (services_ != nullptr) {
      for (auto& s : *services_) {
        const int rc = s->terminate();
        EXPECT_EQ(rc, 0) << "SIGTERM must give exit 0\n" << s->stderr_text();
      }
      delete services_;
    }
    delete pki_;
    delete config_;
    delete dir_;
  }

  void SetUp() override {
    ASSERT_TRUE(operator_ != nullptr && *operator_) << "suite setup failed";
    // The secured system runs: the operator gets the wire state and the robot's state.
    ASSERT_TRUE(state_->wait_for_count(1, 60s)) << "the operator receives no WireState\n" << logs();
    ASSERT_TRUE(arm_->wait_for_count(1, 20s)) << "the operator receives no ArmState\n" << logs();
  }

  static std::string logs() {
    std::string s;
    for (std::size_t i = 0; i < services_->size(); ++i)
      s += "--- " + kServices[i] + " stderr:\n" + (*services_)[i]->stderr_text();
    return s;
  }

  /// Runs the peer to its end (`seconds` of activity) and returns its stdout; `extra` are its
  /// credential flags. While it runs, counts the WireStates the operator receives.
  static std::string run_peer(const std::string& mode, double seconds, const std::vector<std::string>& extra,
                              std::uint64_t* operator_states = nullptr, std::string* err = nullptr) {
    std::vector<std::string> argv{binary("ftwire_security_peer"), mode, std::to_string(kDomain),
                                  std::to_string(seconds)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const std::uint64_t before = state_->received();
    ChildProcess peer(argv, {}, *dir_, "peer");
    const auto rc = peer.wait(std::chrono::seconds(static_cast<int>(seconds) + 30));
    if (!rc) peer.terminate();
    if (operator_states != nullptr) *operator_states = state_->received() - before;
    if (err != nullptr) *err = peer.stderr_text();
    EXPECT_TRUE(rc.has_value() && *rc == 0) << "peer exit " << rc.value_or(-1) << "\n" << peer.stderr_text();
    return peer.stdout_text();
  }

  static std::string* dir_;
  static std::string* pki_;
  static std::string* config_;
  static int restarts_;
  static std::vector<std::unique_ptr<ChildProcess>>* services_;
  static std::shared_ptr<dds::Participant>* operator_;
  static dds::Subscriber<wire_msgs::msg::WireStatePubSubType>* state_;
  static dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>* arm_;
  static dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>* status_;
};
std::string* Secured::dir_ = nullptr;
std::string* Secured::pki_ = nullptr;
std::string* Secured::config_ = nullptr;
int Secured::restarts_ = 0;
std::vector<std::unique_ptr<ChildProcess>>* Secured::services_ = nullptr;
std::shared_ptr<dds::Participant>* Secured::operator_ = nullptr;
dds::Subscriber<wire_msgs::msg::WireStatePubSubType>* Secured::state_ = nullptr;
dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>* Secured::arm_ = nullptr;
dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>* Secured::status_ = nullptr;

/// A valid, permitted identity sees the system: the peer's own positive control.
TEST_F(Secured, ValidIdentityDiscoversAndReceives) {
  const std::string out = run_peer("listen", 8.0, {"--secure", *pki_, "--identity", "test/observer"});
  const auto kv = summary_of(out);
  std::cerr << out;
  EXPECT_GE(as_int(kv, "authorized"), 3) << "sim, sensing and arm must authenticate the observer";
  EXPECT_GT(as_int(kv, "writers"), 0);
  EXPECT_GT(as_int(kv, "ft"), 10) << "rt/wire/ft at 100 Hz for 8 s";
}

/// Discovery's view under security: the operator's Participant::peers() lists every service as
/// authenticated, and every service's Health counts the others and the operator as peers with
/// none left unauthenticated (the suite's setup waited for it, as `ftwire demo --secure` does).
TEST_F(Secured, PeersAuthenticatedInDiscoveryAndHealth) {
  dds::Subscriber<wire_msgs::msg::HealthPubSubType> health(*operator_, dds::topics::kHealth,
                                                           dds::Role::kHealth);
  std::map<std::string, wire_msgs::msg::Health> last;
  const auto end = std::chrono::steady_clock::now() + 15s;
  const auto complete = [&] {
    for (const auto& name : kServices) {
      const auto it = last.find(name);
      if (it == last.end() || it->second.peers() < kServices.size() ||
          !it->second.peers_unauthenticated().empty())
        return false;
    }
    return true;
  };
  while (!complete() && std::chrono::steady_clock::now() < end) {
    for (auto& h : health.take_all()) last[h.service()] = h;
    std::this_thread::sleep_for(100ms);
  }
  for (const auto& name : kServices) {
    ASSERT_TRUE(last.count(name) == 1) << "no Health from " << name;
    EXPECT_GE(last[name].peers(), kServices.size()) << name << ": the other services and the operator";
    EXPECT_TRUE(last[name].peers_unauthenticated().empty())
        << name << " reports a stalled handshake with " << last[name].peers_unauthenticated().front() << "\n"
        << logs();
  }
  RecordProperty("handshake_restarts", restarts_);
  std::map<std::string, bool> seen;
  for (const auto& p : (*operator_)->peers()) {
    if (std::find(kServices.begin(), kServices.end(), p.name) == kServices.end()) continue;
    EXPECT_TRUE(p.authenticated) << p.name << " discovered " << p.age_s << " s ago, not authenticated";
    EXPECT_FALSE(p.refused) << p.name;
    EXPECT_EQ(p.guid_prefix.size(), 35u) << "12 bytes as Fast DDS prints them: " << p.guid_prefix;
    seen[p.name] = true;
  }
  EXPECT_EQ(seen.size(), kServices.size()) << "the operator must discover every service";
}

/// (a) No credentials at all.
TEST_F(Secured, ParticipantWithoutCredentialsDiscoversNoEndpointAndReceivesNothing) {
  std::uint64_t operator_states = 0;
  const auto kv = summary_of(run_peer("listen", 5.0, {}, &operator_states));
  ASSERT_FALSE(kv.empty());
  EXPECT_EQ(as_int(kv, "writers"), 0) << "discovered ftwire writers";
  EXPECT_EQ(as_int(kv, "readers"), 0) << "discovered ftwire readers";
  EXPECT_EQ(as_int(kv, "ft"), 0) << "received WireStates";
  EXPECT_EQ(as_int(kv, "health"), 0) << "received Health";
  EXPECT_GT(operator_states, 20u)
      << "meanwhile the operator must receive WireStates (a loaded machine halves the rate)";
}

/// (b) A certificate for CN=ftwire-operator from another CA, with the real (public) governance
/// and the operator's real permissions document: locally consistent, so the peer starts, but no
/// service authenticates it.
TEST_F(Secured, IdentityFromAnotherCaIsRejected) {
  std::uint64_t operator_states = 0;
  const auto kv =
      summary_of(run_peer("listen", 5.0,
                          {"--secure", *pki_, "--identity", dds::kOperatorIdentity, "--identity-ca",
                           *pki_ + "/test/foreign-ca.pem", "--cert", *pki_ + "/test/impostor/cert.pem",
                           "--key", *pki_ + "/test/impostor/key.pem"},
                          &operator_states));
  ASSERT_FALSE(kv.empty());
  EXPECT_EQ(as_int(kv, "authorized"), 0);
  EXPECT_EQ(as_int(kv, "writers"), 0);
  EXPECT_EQ(as_int(kv, "readers"), 0);
  EXPECT_EQ(as_int(kv, "ft"), 0);
  EXPECT_EQ(as_int(kv, "health"), 0);
  EXPECT_GT(operator_states, 20u);
}

/// (c) A valid identity (ftwire-observer: may read rt/wire/ft and health only) tries to command.
class CommandAttempt : public Secured {
 protected:
  struct Outcome {
    std::map<std::string, std::string> summary;
    std::uint64_t last_command_id_before = 0, last_command_id_after = 0;
    int peer_statuses = 0;  ///< TaskStatus messages ftwire-arm sent to the peer's client
    bool moved = false;     ///< ArmState said moving at some point during the attempt
  };
  Outcome attempt(const std::vector<std::string>& credentials) {
    Outcome o;
    status_->take_all();
    arm_->take_all();
    o.last_command_id_before = arm_->latest()->last_command_id();
    o.summary = summary_of(run_peer("command", 4.0, credentials));
    std::this_thread::sleep_for(500ms);  // anything in flight arrives
    for (const auto& s : arm_->take_all()) o.moved = o.moved || s.moving();
    o.last_command_id_after = arm_->latest()->last_command_id();
    for (const auto& s : status_->take_all()) o.peer_statuses += s.client() == "ftwire-security-peer" ? 1 : 0;
    return o;
  }
};

TEST_F(CommandAttempt, ValidIdentityWithoutCommandPermissionCannotMoveTheArm) {
  // 1. Its own (genuine) permissions: its access control refuses both writers.
  const auto own = attempt({"--secure", *pki_, "--identity", "test/observer"});
  EXPECT_EQ(own.summary.at("task_writer"), "denied");
  EXPECT_EQ(own.summary.at("gripper_writer"), "denied");
  EXPECT_EQ(own.last_command_id_after, own.last_command_id_before) << "the robot received a command";
  EXPECT_FALSE(own.moved);
  EXPECT_EQ(own.peer_statuses, 0) << "ftwire-arm received a task request";

  // 2. Forged permissions granting every topic and a governance without access control, both
  //    signed by another CA: the writers exist, but the services' access control (their own
  //    governance, the ftwire permissions CA) matches none of them.
  const std::string forged = *pki_ + "/test/forged";
  const auto lie = attempt({"--secure", *pki_, "--identity", "test/observer", "--permissions-ca",
                            *pki_ + "/test/foreign-ca.pem", "--governance", forged + "/governance.p7s",
                            "--permissions", forged + "/permissions.p7s"});
  EXPECT_EQ(lie.summary.at("task_writer"), "ok");
  EXPECT_EQ(lie.summary.at("gripper_writer"), "ok");
  EXPECT_GT(as_int(lie.summary, "published"), 50);
  EXPECT_EQ(as_int(lie.summary, "task_matched"), 0);
  EXPECT_EQ(as_int(lie.summary, "gripper_matched"), 0);
  EXPECT_EQ(lie.last_command_id_after, lie.last_command_id_before) << "the robot received a command";
  EXPECT_FALSE(lie.moved);
  EXPECT_EQ(lie.peer_statuses, 0) << "ftwire-arm received a task request";

  // 3. Control: the same peer with the operator's identity reaches both the robot and ftwire-arm.
  const auto op = attempt({"--secure", *pki_, "--identity", dds::kOperatorIdentity});
  EXPECT_EQ(op.summary.at("task_writer"), "ok");
  EXPECT_GE(as_int(op.summary, "task_matched"), 1);
  EXPECT_GE(as_int(op.summary, "gripper_matched"), 1);
  EXPECT_GE(op.last_command_id_after, 7000000u) << "the robot took none of the operator's commands";
  EXPECT_GT(op.peer_statuses, 0) << "ftwire-arm answered none of the operator's task requests";
}

/// (d) Files that do not verify stop a service at start: one line, exit code 3.
TEST(SecurityFiles, TamperedOrForeignFilesAreRefusedAtStartWithOneLine) {
  const std::string dir = temp_dir("security-files");
  const std::string pki = dir + "/pki";
  ChildProcess make(
      {"/bin/bash", std::string(FTWIRE_SOURCE_DIR) + "/deploy/security/make-pki.sh", "--test", pki}, {}, dir,
      "make-pki");
  ASSERT_EQ(make.wait(120s).value_or(-1), 0) << make.stderr_text();
  // The signed text grants rt/wire/ft_raw to ftwire-sensing: grant it the gripper commands instead.
  const std::string perms = read(pki + "/ftwire-sensing/permissions.p7s");
  const std::string grant = "<topic>rt/wire/ft_raw</topic>";
  ASSERT_NE(perms.find(grant), std::string::npos);
  write(dir + "/tampered-permissions.p7s",
        std::regex_replace(perms, std::regex(grant), "<topic>rt/wire/gripper_command</topic>"));
  const std::string gov = read(pki + "/governance.p7s");
  const std::string closed = "<allow_unauthenticated_participants>false";
  ASSERT_NE(gov.find(closed), std::string::npos);
  write(dir + "/tampered-governance.p7s",
        std::regex_replace(gov, std::regex(closed), "<allow_unauthenticated_participants>true"));
  struct Case {
    std::string what, key, file;
  };
  const std::vector<Case> cases = {
      {"tampered permissions", "permissions", dir + "/tampered-permissions.p7s"},
      {"tampered governance", "governance", dir + "/tampered-governance.p7s"},
      {"another identity's permissions", "permissions", pki + "/ftwire-arm/permissions.p7s"},
      {"permissions signed by another CA", "permissions", pki + "/test/forged/permissions.p7s"},
  };
  for (const auto& c : cases) {
    const std::string config = dir + "/sensing.yaml";
    write(config, "dds:\n  domain_id: " + std::to_string(domain::kSecurityFiles) +
                      "\n  security:\n    dir: " + pki + "\n    " + c.key + ": " + c.file +
                      "\nftwire-sensing: {driver: sim}\n");
    ChildProcess p({binary("ftwire-sensing"), "--config", config}, {}, dir, "sensing");
    const auto rc = p.wait(30s);
    if (!rc) p.terminate();
    ASSERT_TRUE(rc.has_value()) << c.what << ": the service did not stop";
    const std::string err = p.stderr_text();
    EXPECT_EQ(*rc, 3) << c.what << "\n" << err;
    EXPECT_EQ(count_lines(err), 1) << c.what << "\n" << err;
    EXPECT_NE(err.find("DDS Security"), std::string::npos) << c.what << "\n" << err;
    std::cerr << c.what << ": " << err;
  }
  // The untouched files start the same service (the cases above fail for their file alone).
  const std::string config = dir + "/sensing.yaml";
  write(config, "dds:\n  domain_id: " + std::to_string(domain::kSecurityFiles) +
                    "\n  security: {dir: " + pki + "}\nftwire-sensing: {driver: sim}\n");
  ChildProcess ok({binary("ftwire-sensing"), "--config", config}, {}, dir, "sensing-ok");
  std::this_thread::sleep_for(3s);
  EXPECT_TRUE(ok.running()) << ok.stderr_text();
  EXPECT_EQ(ok.terminate(), 0) << ok.stderr_text();
}

}  // namespace
}  // namespace ftwire::test
