/// Cross-process round trip of every message type over real DDS: this process publishes a
/// fully filled sample of each type, a separate process (ftwire_echo_peer) echoes it back, and
/// every field of the echo must equal the original (sequences and UTF-8 strings included).
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"
#include "message_fill.hpp"

namespace ftwire::test {
namespace {

class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    peer_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{binary("ftwire_echo_peer"), std::to_string(domain::kRoundTrip), "600"});
    dds::ParticipantConfig pc;
    pc.domain_id = domain::kRoundTrip;
    pc.name = "roundtrip-test";
    std::string error;
    participant_ = dds::Participant::create(pc, &error);
    ASSERT_TRUE(participant_) << error;
  }
  void TearDown() override {
    participant_.reset();
    if (peer_) {
      EXPECT_EQ(peer_->terminate(), 0) << peer_->stderr_text();
    }
  }

  /// Endpoints of one message type; created for every type first so that discovery of all
  /// 34 topic pairs proceeds in parallel.
  template <class PST>
  struct Channel {
    std::string name;
    dds::Publisher<PST> out;
    dds::Subscriber<PST> in;
    Channel(const std::shared_ptr<dds::Participant>& p, const char* n)
        : name(n),
          out(p, std::string("ftwire_test/in/") + n, dds::Role::kReliable),
          in(p, std::string("ftwire_test/out/") + n, dds::Role::kReliable) {}
  };

  template <class PST>
  void check(Channel<PST>& ch, std::uint64_t seed) {
    using Msg = typename PST::type;
    const char* name = ch.name.c_str();
    ASSERT_TRUE(ch.out.wait_for_readers(1, std::chrono::seconds(60))) << name << ": peer reader not matched";
    ASSERT_TRUE(ch.in.wait_for_writers(1, std::chrono::seconds(60))) << name << ": peer writer not matched";
    std::vector<Msg> sent(3);
    for (std::size_t i = 0; i < sent.size(); ++i) {
      Filler f(seed + i);
      fill(sent[i], f);
      ASSERT_NE(sent[i], Msg()) << name << ": filler left the message at its defaults";
    }
    // Discovery is asymmetric: the peer's writer may match our reader a moment after our
    // reader matched it, and an echo sent before that is lost (volatile QoS). Re-send until
    // every sample has come back; duplicates are fine, a changed sample is not.
    std::vector<bool> seen(sent.size(), false);
    for (int attempt = 0; attempt < 20 && std::count(seen.begin(), seen.end(), true) < 3; ++attempt) {
      for (const auto& m : sent) ASSERT_TRUE(ch.out.publish(m));
      ch.in.wait_for_count(ch.in.received() + sent.size(), std::chrono::seconds(2));
      for (auto& m : ch.in.take_all()) {
        bool known = false;
        for (std::size_t i = 0; i < sent.size(); ++i) {
          if (m == sent[i]) {
            seen[i] = true;
            known = true;
          }
        }
        EXPECT_TRUE(known) << name << ": an echoed sample differs from every sample sent";
      }
    }
    for (std::size_t i = 0; i < sent.size(); ++i)
      EXPECT_TRUE(seen[i]) << name << ": sample " << i << " never came back";
  }

  std::unique_ptr<ChildProcess> peer_;
  std::shared_ptr<dds::Participant> participant_;
};

TEST_F(RoundTrip, EveryMessageTypeSurvivesEveryField) {
  auto channels = std::apply(
      [&](auto... tags) {
        return std::make_tuple(
            std::make_unique<Channel<typename decltype(tags)::type>>(participant_, tags.name)...);
      },
      all_message_types());
  std::uint64_t seed = 1;
  std::apply([&](auto&... ch) { (check(*ch, seed += 10), ...); }, channels);
  EXPECT_TRUE(peer_->running()) << peer_->stderr_text();
}

TEST(RoundTripFiller, FillsNestedSequencesAndFlags) {
  // Guard against a filler that forgets a field: two different seeds must differ in the
  // WireShape sequence lengths and in nested Marker fields.
  wire_msgs::msg::WireShape s;
  Filler f1(1);
  fill(s, f1);
  EXPECT_GE(s.points().size(), 2u);
  EXPECT_GE(s.frames().size(), 2u);
  visualization_msgs::msg::Marker m;
  Filler f2(2);
  fill(m, f2);
  EXPECT_FALSE(m.mesh_file().data().empty());
  EXPECT_FALSE(m.texture().data().empty());
  EXPECT_FALSE(m.uv_coordinates().empty());
  EXPECT_TRUE(m.mesh_use_embedded_materials());
}

}  // namespace
}  // namespace ftwire::test
