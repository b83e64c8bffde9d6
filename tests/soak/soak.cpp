/// soak: runs the perception chain (ftwire-sensing → ftwire-shape, real processes over DDS on
/// loopback) at a fixed raw rate for a long time and reports, per time window, both services'
/// resident memory and the raw → WireShape latency percentiles, to show that nothing grows or
/// slows down with time.
///
/// Each window prints one line and, with --out, one JSON object per line. At the end the RSS
/// growth of each service is estimated as the least-squares slope of RSS against time over the
/// windows after the warm-up (MiB/h), and as last − first window (MiB). Exit code 0 when, for both
/// services, last − first ≤ --max-growth-mib and the slope ≤ --max-slope-mib-h, both services are
/// alive at the end, and the lost fraction after the warm-up ≤ --max-loss; 1 otherwise; 2 on a
/// setup failure or bad arguments. Latency is reported, not gated (ctest runs two tests at once
/// on two cores, so p99 measures the machine as much as ftwire).
///
/// Usage: soak [--seconds S] [--window S] [--warmup S] [--rate HZ] [--domain D] [--out FILE]
///             [--max-growth-mib X] [--max-slope-mib-h X] [--max-loss F]
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/process_stats.hpp"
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

/// Command-line settings; times in s, rates in Hz, memory in MiB.
struct Options {
  double seconds = 120.0;
  double window = 10.0;
  double warmup = 20.0;
  double rate = 1000.0;
  int domain = t::domain::kSoak;
  std::string out;
  double max_growth_mib = 1.0;
  double max_slope_mib_h = 1e9;  // off unless given: a 2-minute slope extrapolated to 1 h is noise
  double max_loss = 0.01;
};

bool parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) return false;
    const char* v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    const bool number = end != v && *end == '\0' && std::isfinite(x);
    if (key == "--out") {
      o->out = v;
      continue;
    }
    if (!number) return false;
    if (key == "--seconds")
      o->seconds = x;
    else if (key == "--window")
      o->window = x;
    else if (key == "--warmup")
      o->warmup = x;
    else if (key == "--rate")
      o->rate = x;
    else if (key == "--domain")
      o->domain = static_cast<int>(x);
    else if (key == "--max-growth-mib")
      o->max_growth_mib = x;
    else if (key == "--max-slope-mib-h")
      o->max_slope_mib_h = x;
    else if (key == "--max-loss")
      o->max_loss = x;
    else
      return false;
  }
  return o->seconds > 0 && o->window > 0 && o->warmup >= 0 && o->rate > 0 && o->rate <= 10000 &&
         o->warmup + 2 * o->window <= o->seconds;
}

/// Latencies (ns, raw publish → WireShape received) of the current window.
struct Window {
  std::mutex mutex;
  std::vector<std::int64_t> latency_ns;
  void add(std::int64_t ns) {
    std::lock_guard lock(mutex);
    latency_ns.push_back(ns);
  }
  std::vector<std::int64_t> take() {
    std::lock_guard lock(mutex);
    std::vector<std::int64_t> out;
    out.swap(latency_ns);
    return out;
  }
};

/// One window's figures.
struct Row {
  double t_s = 0;             ///< end of the window since the start, s
  std::size_t published = 0;  ///< raw samples published in the window
  std::size_t received = 0;   ///< WireShapes received in the window
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  double rss_sensing_mib = 0, rss_shape_mib = 0;
};

/// Least-squares slope of y against x (units of y per unit of x); 0 with fewer than 2 points.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  if (x.size() < 2) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, &o)) {
    std::fprintf(
        stderr,
        "usage: soak [--seconds S] [--window S] [--warmup S] [--rate HZ] [--domain D] [--out FILE] "
        "[--max-growth-mib X] [--max-slope-mib-h X] [--max-loss F] (warmup + 2 windows <= seconds)\n");
    return 2;
  }
  const std::string dds_section = "dds:\n  domain_id: " + std::to_string(o.domain) + "\n";
  const std::string sensing_cfg =
      t::write_config("soak-sensing", dds_section +
                                          "ftwire-sensing:\n  pipeline:\n    filter: {type: none}\n"
                                          "    faults: {stale_timeout_s: 0.1}\n");
  const std::string shape_cfg = t::write_config("soak-shape", dds_section + "ftwire-shape:\n  points: 100\n");

  std::string error;
  auto participant = t::make_participant(o.domain, "soak", &error);
  if (!participant) {
    std::fprintf(stderr, "soak: %s\n", error.c_str());
    return 2;
  }
  Window window;
  std::atomic<std::size_t> received{0};
  ftwire::dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType> raw(
      participant, ftwire::dds::topics::kRawWrench, ftwire::dds::Role::kSensorStream);
  ftwire::dds::Subscriber<wire_msgs::msg::WireShapePubSubType> shapes(
      participant, ftwire::dds::topics::kShape, ftwire::dds::Role::kSensorStream,
      [&](const wire_msgs::msg::WireShape& m, const ftwire::dds::SampleMeta&) {
        window.add(ftwire::dds::now_ns() - ftwire::dds::from_msg_time(m.raw_stamp()));
        received.fetch_add(1);
      });

  t::ChildProcess sensing({t::binary("ftwire-sensing"), "--config", sensing_cfg, "--log-level", "warn"});
  t::ChildProcess shape({t::binary("ftwire-shape"), "--config", shape_cfg, "--log-level", "warn"});
  if (!raw.wait_for_readers(1, 30s) || !shapes.wait_for_writers(1, 30s)) {
    std::fprintf(stderr, "soak: services not discovered\n%s\n%s\n", sensing.stderr_text().c_str(),
                 shape.stderr_text().c_str());
    return 2;
  }

  // The raw stream: a slow two-frequency wander around a stable wire state, one sample per period.
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> published{0};
  std::thread publisher([&] {
    const Vec6 a0 = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o.rate));
    auto next = std::chrono::steady_clock::now();
    geometry_msgs::msg::WrenchStamped m;
    m.header().frame_id("ft_sensor");
    for (std::size_t k = 0; !stop; ++k) {
      std::this_thread::sleep_until(next);
      next += period;
      const double s = static_cast<double>(k) / o.rate;
      m.header().stamp(ftwire::dds::to_msg_time(ftwire::dds::now_ns()));
      m.wrench(ftwire::dds::to_wrench(
          a0 * (1.0 + 0.05 * std::sin(2 * M_PI * 0.5 * s) + 0.02 * std::sin(2 * M_PI * 0.037 * s))));
      raw.publish(m);
      published.fetch_add(1);
    }
  });

  std::ofstream out;
  if (!o.out.empty()) out.open(o.out);
  std::printf("soak: %.0f Hz for %.0f s, windows of %.0f s, warm-up %.0f s (domain %d)\n", o.rate, o.seconds,
              o.window, o.warmup, o.domain);
  std::printf("%8s %9s %9s %8s %8s %8s %12s %12s\n", "t_s", "published", "received", "p50_ms", "p99_ms",
              "max_ms", "rss_sens_MiB", "rss_shape_MiB");
  std::vector<Row> rows;
  const auto start = std::chrono::steady_clock::now();
  std::size_t last_pub = 0, last_rec = 0;
  for (int w = 1;; ++w) {
    const double end_s = std::min(o.seconds, o.window * w);
    std::this_thread::sleep_until(start + std::chrono::duration<double>(end_s));
    Row r;
    r.t_s = end_s;
    const std::size_t pub = published, rec = received;
    r.published = pub - last_pub;
    r.received = rec - last_rec;
    last_pub = pub, last_rec = rec;
    const auto lat = window.take();
    r.p50_ms = t::percentile_ms(lat, 0.5);
    r.p99_ms = t::percentile_ms(lat, 0.99);
    r.max_ms = t::percentile_ms(lat, 1.0);
    r.rss_sensing_mib = ftwire::dds::resident_mib(sensing.pid());
    r.rss_shape_mib = ftwire::dds::resident_mib(shape.pid());
    rows.push_back(r);
    std::printf("%8.0f %9zu %9zu %8.3f %8.3f %8.3f %12.2f %12.2f\n", r.t_s, r.published, r.received, r.p50_ms,
                r.p99_ms, r.max_ms, r.rss_sensing_mib, r.rss_shape_mib);
    std::fflush(stdout);
    if (out)
      out << "{\"t_s\":" << r.t_s << ",\"published\":" << r.published << ",\"received\":" << r.received
          << ",\"p50_ms\":" << r.p50_ms << ",\"p99_ms\":" << r.p99_ms << ",\"max_ms\":" << r.max_ms
          << ",\"rss_sensing_mib\":" << r.rss_sensing_mib << ",\"rss_shape_mib\":" << r.rss_shape_mib << "}\n"
          << std::flush;
    if (end_s >= o.seconds) break;
  }
  stop = true;
  publisher.join();
  const bool alive = sensing.running() && shape.running();

  // Figures after the warm-up.
  std::vector<double> ts, sens, shp;
  std::size_t pub = 0, rec = 0;
  for (const auto& r : rows) {
    if (r.t_s - o.window < o.warmup) continue;
    ts.push_back(r.t_s / 3600.0);
    sens.push_back(r.rss_sensing_mib);
    shp.push_back(r.rss_shape_mib);
    pub += r.published, rec += r.received;
  }
  const double loss = pub ? 1.0 - static_cast<double>(rec) / static_cast<double>(pub) : 1.0;
  bool ok = alive && !ts.empty() && loss <= o.max_loss;
  auto growth = [&](const char* name, const std::vector<double>& y) {
    const double delta = y.back() - y.front();
    const double per_h = slope(ts, y);
    const bool good = std::isfinite(delta) && delta <= o.max_growth_mib && per_h <= o.max_slope_mib_h;
    std::printf("%-14s RSS %.2f -> %.2f MiB (last - first %+.3f MiB, slope %+.3f MiB/h): %s\n", name,
                y.front(), y.back(), delta, per_h, good ? "bounded" : "GROWS");
    ok = ok && good;
  };
  if (!ts.empty()) {
    growth("ftwire-sensing", sens);
    growth("ftwire-shape", shp);
  }
  std::printf("after warm-up: %zu published, %zu WireShapes (loss %.3f %%); services %s\n", pub, rec,
              100.0 * loss, alive ? "alive" : "NOT alive");
  if (!alive) std::fprintf(stderr, "%s\n%s\n", sensing.stderr_text().c_str(), shape.stderr_text().c_str());
  sensing.terminate();
  shape.terminate();
  std::printf("soak: %s\n", ok ? "PASSED" : "FAILED");
  return ok ? 0 : 1;
}
