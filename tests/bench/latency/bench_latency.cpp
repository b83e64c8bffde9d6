/// bench_latency: spawns ftwire-sensing (sim driver) and ftwire-shape on a private DDS domain,
/// publishes raw wrenches at a fixed rate (1 kHz, 10 s by default) and measures, per sample,
/// raw publish → WireState received and raw publish → WireShape received (same host, same
/// clock: WireShape.raw_stamp carries the raw sample's stamp through the chain).
///
/// Prints p50 / p90 / p99 / max latency and the lost fraction (raw samples without a WireShape;
/// includes states the shape service skipped because a newer one was waiting). Exit code 0
/// when the targets of issue 5 are met (p50 ≤ 1 ms, p99 ≤ 3 ms, loss ≤ 0.1 %), 1 otherwise,
/// 2 on a setup failure.
///
/// Usage: bench_latency [--seconds S] [--rate HZ] [--domain D] [--stability on|off]
///                      [--security off|on|both]
/// (--stability off: ftwire-shape skips the det J stability test, ≈ 5–10× cheaper per shape;
/// --security on: DDS Security with a fresh PKI from deploy/security/make-pki.sh, every process
/// with its own identity, rt/wire/* encrypted; both: the same chain without and then with it in
/// one run, on two domains, and the difference; the exit code judges the last run.)
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <unordered_set>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/test/domains.hpp"
#include "ftwire/test/percentile.hpp"
#include "service_harness.hpp"

namespace {
using namespace std::chrono_literals;
using ftwire::geometry::Vec6;
namespace t = ftwire::test;

/// Latencies (ns) of one hop, keyed by raw stamp so duplicates are not counted twice.
struct Hop {
  std::mutex mutex;
  std::unordered_set<std::int64_t> seen;
  std::vector<std::int64_t> latency_ns;
  /// Raw stamps before this are warm-up (nothing is recorded until it is set).
  std::atomic<std::int64_t> measure_from_ns{std::numeric_limits<std::int64_t>::max()};

  void add(std::int64_t raw_stamp, std::int64_t now) {
    std::lock_guard lock(mutex);
    if (raw_stamp < measure_from_ns || !seen.insert(raw_stamp).second) return;
    latency_ns.push_back(now - raw_stamp);
  }
};

using ftwire::test::percentile_ms;

void report(const char* name, Hop& hop, std::size_t published) {
  std::lock_guard lock(hop.mutex);
  const double loss = 1.0 - static_cast<double>(hop.latency_ns.size()) / static_cast<double>(published);
  std::printf(
      "%-22s received %7zu / %7zu  loss %.4f %%  p50 %.3f ms  p90 %.3f ms  p99 %.3f ms  max %.3f ms\n", name,
      hop.latency_ns.size(), published, 100.0 * loss, percentile_ms(hop.latency_ns, 0.50),
      percentile_ms(hop.latency_ns, 0.90), percentile_ms(hop.latency_ns, 0.99),
      percentile_ms(hop.latency_ns, 1.0));
}

/// p50 / p99 (ms) and loss of raw -> WireShape of one run.
struct Figures {
  double p50 = NAN, p99 = NAN, loss = NAN;
};

/// One run of the chain on `domain`; with `pki` (a make-pki.sh folder) every participant is
/// secured: the services with their own identities, this process as ftwire-sim (raw wrenches
/// in) and as the operator (WireState and WireShape out). Returns false on a setup failure.
bool run_case(int domain, const std::string& pki, double seconds, double rate, const std::string& stability,
              Figures* figures) {
  std::string dds_section = "dds:\n  domain_id: " + std::to_string(domain) + "\n";
  if (!pki.empty()) dds_section += "  security: {dir: " + pki + "}\n";
  const std::string sensing_cfg =
      t::write_config("bench-sensing", dds_section +
                                           "ftwire-sensing:\n  pipeline:\n    filter: {type: none}\n"
                                           "    faults: {stale_timeout_s: 0.1}\n");
  const std::string shape_cfg =
      t::write_config("bench-shape", dds_section + "ftwire-shape:\n  points: 100\n  stability: " +
                                         std::string(stability == "off" ? "false" : "true") + "\n");

  std::string error;
  auto make = [&](const char* name, const char* identity) {
    ftwire::dds::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = name;
    if (!pki.empty()) pc.security = ftwire::dds::security_from_dir(pki, identity);
    return ftwire::dds::Participant::create(pc, &error);
  };
  // Without security one participant plays both roles, as before.
  auto source = make("bench-latency", "ftwire-sim");
  auto sink = pki.empty() ? source : make("bench-latency-operator", ftwire::dds::kOperatorIdentity);
  if (!source || !sink) {
    std::fprintf(stderr, "bench_latency: %s\n", error.c_str());
    return false;
  }
  Hop to_state, to_shape;
  ftwire::dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType> raw(
      source, ftwire::dds::topics::kRawWrench, ftwire::dds::Role::kSensorStream);
  ftwire::dds::Subscriber<wire_msgs::msg::WireStatePubSubType> states(
      sink, ftwire::dds::topics::kWireState, ftwire::dds::Role::kSensorStream,
      [&](const wire_msgs::msg::WireState& m, const ftwire::dds::SampleMeta&) {
        if (!(m.flags() & 8u)) to_state.add(ftwire::dds::from_msg_time(m.raw_stamp()), ftwire::dds::now_ns());
      });
  ftwire::dds::Subscriber<wire_msgs::msg::WireShapePubSubType> shapes(
      sink, ftwire::dds::topics::kShape, ftwire::dds::Role::kSensorStream,
      [&](const wire_msgs::msg::WireShape& m, const ftwire::dds::SampleMeta&) {
        to_shape.add(ftwire::dds::from_msg_time(m.raw_stamp()), ftwire::dds::now_ns());
      });

  t::ChildProcess sensing({t::binary("ftwire-sensing"), "--config", sensing_cfg, "--log-level", "warn"});
  t::ChildProcess shape({t::binary("ftwire-shape"), "--config", shape_cfg, "--log-level", "info"});
  if (!raw.wait_for_readers(1, 30s) || !states.wait_for_writers(1, 30s) || !shapes.wait_for_writers(1, 30s)) {
    std::fprintf(stderr, "bench_latency: services not discovered\n%s\n%s\n", sensing.stderr_text().c_str(),
                 shape.stderr_text().c_str());
    return false;
  }

  const Vec6 a0 = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto publish_for = [&](double duration_s) {
    const auto n = static_cast<std::size_t>(duration_s * rate);
    auto next = std::chrono::steady_clock::now();
    geometry_msgs::msg::WrenchStamped m;
    m.header().frame_id("ft_sensor");
    for (std::size_t k = 0; k < n; ++k) {
      std::this_thread::sleep_until(next);
      next += period;
      const double s = std::sin(2.0 * M_PI * 0.5 * static_cast<double>(k) / rate);
      m.header().stamp(ftwire::dds::to_msg_time(ftwire::dds::now_ns()));
      m.wrench(ftwire::dds::to_wrench(a0 * (1.0 + 0.05 * s)));
      raw.publish(m);
    }
    return n;
  };

  // Warm-up (discovery of the downstream pair, caches), excluded from the figures.
  publish_for(1.0);
  if (!shapes.wait_for_count(1, 10s)) {
    std::fprintf(stderr, "bench_latency: no WireShape during warm-up\n%s\n%s\n",
                 sensing.stderr_text().c_str(), shape.stderr_text().c_str());
    return false;
  }
  std::this_thread::sleep_for(200ms);
  const std::int64_t from = ftwire::dds::now_ns();
  to_state.measure_from_ns = from;
  to_shape.measure_from_ns = from;
  const std::size_t published = publish_for(seconds);
  std::this_thread::sleep_for(500ms);  // let the last samples through

  std::printf("bench_latency: %zu raw samples at %.0f Hz over DDS loopback (domain %d, DDS Security %s)\n",
              published, rate, domain, pki.empty() ? "off" : "on");
  report("raw -> WireState", to_state, published);
  report("raw -> WireShape", to_shape, published);
  sensing.terminate();
  shape.terminate();
  const std::string shape_log = shape.stderr_text();
  if (auto pos = shape_log.find("wire state(s) received"); pos != std::string::npos) {
    const auto start = shape_log.rfind('\n', pos);
    const auto end = shape_log.find('\n', pos);
    std::printf("ftwire-shape: %s\n",
                shape_log.substr(start == std::string::npos ? 0 : start + 1, end - start - 1).c_str());
  }

  std::lock_guard lock(to_shape.mutex);
  figures->p50 = percentile_ms(to_shape.latency_ns, 0.50);
  figures->p99 = percentile_ms(to_shape.latency_ns, 0.99);
  figures->loss = 1.0 - static_cast<double>(to_shape.latency_ns.size()) / static_cast<double>(published);
  return true;
}

/// A fresh PKI (make-pki.sh in a temporary folder); empty on failure.
std::string make_pki() {
  const std::string dir = t::temp_dir("bench-pki") + "/pki";
  t::ChildProcess p({"/bin/bash", std::string(FTWIRE_SOURCE_DIR) + "/deploy/security/make-pki.sh", dir});
  if (p.wait(120s).value_or(-1) != 0) {
    std::fprintf(stderr, "bench_latency: make-pki.sh failed: %s\n", p.stderr_text().c_str());
    return "";
  }
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  double rate = 1000.0;
  int domain = t::domain::kLatencyBench;
  std::string stability = "on";
  std::string security = "off";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds"))
      seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rate"))
      rate = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--domain"))
      domain = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--stability"))
      stability = argv[i + 1];
    else if (!std::strcmp(argv[i], "--security") &&
             (!std::strcmp(argv[i + 1], "off") || !std::strcmp(argv[i + 1], "on") ||
              !std::strcmp(argv[i + 1], "both")))
      security = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: bench_latency [--seconds S] [--rate HZ] [--domain D] [--stability on|off] "
                   "[--security off|on|both]\n");
      return 2;
    }
  }
  std::string pki;
  if (security != "off" && (pki = make_pki()).empty()) return 2;
  std::vector<std::pair<std::string, Figures>> runs;
  for (const bool secure : {false, true}) {
    if ((secure && security == "off") || (!secure && security == "on")) continue;
    Figures f;
    // The secured run on its own domain: nothing of the plain run's processes can linger there.
    const int d = secure && security == "both" ? t::domain::kLatencyBenchSecure : domain;
    if (!run_case(d, secure ? pki : "", seconds, rate, stability, &f)) return 2;
    runs.emplace_back(secure ? "on" : "off", f);
  }
  if (runs.size() == 2) {
    const auto& off = runs[0].second;
    const auto& on = runs[1].second;
    std::printf(
        "DDS Security cost, raw -> WireShape at %.0f Hz: p50 %.3f -> %.3f ms (%+.3f), p99 %.3f -> %.3f ms "
        "(%+.3f), loss %.4f -> %.4f %%\n",
        rate, off.p50, on.p50, on.p50 - off.p50, off.p99, on.p99, on.p99 - off.p99, 100.0 * off.loss,
        100.0 * on.loss);
  }
  if (!pki.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(pki).parent_path(), ec);  // private keys
  }
  const Figures& last = runs.back().second;
  const bool ok = last.p50 <= 1.0 && last.p99 <= 3.0 && last.loss <= 0.001;
  std::printf("targets (p50 <= 1 ms, p99 <= 3 ms, loss <= 0.1 %%): %s\n", ok ? "met" : "NOT met");
  return ok ? 0 : 1;
}
