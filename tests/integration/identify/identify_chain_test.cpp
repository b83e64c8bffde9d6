/// sim → sensing → identify over real DDS between real processes: ftwire-sim (real time, wire
/// with gravity, default sensor noise, drift and spikes, calibrated sensor), ftwire-sensing (the
/// demo's pipeline: gripper gravity compensation, tare, frame, Butterworth filter) and
/// ftwire-identify (gravity-aware absolute cost with noise weighting) as child processes;
/// `ftwire identify --excite` moves the second gripper. The latched WireParams must come within
/// 3 % of the simulator's truth (WireTruth) on every parameter.
#include <gtest/gtest.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
namespace msg = wire_msgs::msg;

constexpr int kDomain = domain::kIdentifyChain;

/// Nitinol 3 mm, 0.82 m (the demo's preset): ρA = 6450·π·0.0015² kg/m (common/sim presets).
constexpr double kLineDensity = 0.04559;

std::string chain_config(const std::string& dir) {
  std::ostringstream c;
  c << "dds: {domain_id: " << kDomain << "}\n"
    << "ftwire-sim:\n  mode: realtime\n  tick: 0.01\n  truth_rate_hz: 50\n"
    << "  world:\n    seed: 2\n    wire: {preset: nitinol-3mm-820}\n"
    << "    sensor: {cross_talk: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],"
       "[0,0,0,0,1,0],[0,0,0,0,0,1]], quadratic: [0, 0, 0, 0, 0, 0]}\n"
    << "    arm: {max_linear_speed: 0.15, max_angular_speed: 1.0, position_noise_std: 0.0,"
       " rotation_noise_std_deg: 0.0}\n"
    << "ftwire-sensing:\n  driver: sim\n  pipeline:\n"
    << "    frame: {preset: reference_hardware}\n"
    << "    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}\n"
    << "    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}\n"
    << "    filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}\n"
    << "ftwire-identify:\n  state_file: " << dir << "/identify-state.json\n"
    << "  estimator:\n    cost: absolute\n"
    << "    gravity: {enabled: true, line_density_kg_m: " << kLineDensity << "}\n"
    << "    noise: {enabled: true}\n";
  return c.str();
}

TEST(IdentifyChain, SimSensingIdentifyConvergesToTheTruthUnderGravityAndNoise) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = temp_dir("identify-chain");
  std::filesystem::remove(dir + "/identify-state.json");
  const std::string cfg = write_config("identify-chain", chain_config(dir));

  std::string error;
  auto p = make_participant(kDomain, "identify-chain-test", &error);
  ASSERT_TRUE(p) << error;
  dds::Subscriber<msg::WireStatePubSubType> states(p, dds::topics::kWireState, dds::Role::kSensorStream);
  dds::Subscriber<msg::WireTruthPubSubType> truth(p, dds::topics::kTruth, dds::Role::kSensorStream);
  dds::Subscriber<msg::WireParamsPubSubType> params(p, dds::topics::kParams, dds::Role::kLatched);

  ChildProcess sim({binary("ftwire-sim"), "--config", cfg});
  ChildProcess sensing({binary("ftwire-sensing"), "--config", cfg});
  ChildProcess identify({binary("ftwire-identify"), "--config", cfg});
  ASSERT_TRUE(truth.wait_for_count(1, 30s)) << "no ground truth\n" << sim.stderr_text();
  ASSERT_TRUE(states.wait_for_count(20, 30s)) << "no wire state\n" << sensing.stderr_text();
  ASSERT_TRUE(params.wait_for_writers(1, 30s)) << "identify's params writer not matched\n"
                                               << identify.stderr_text();
  std::this_thread::sleep_for(1s);  // the filter settles

  const auto tr = truth.latest();
  ASSERT_TRUE(tr.has_value());
  const double c_true[3] = {tr->c()[0], tr->c()[1], tr->c()[2]};
  const double L_true = tr->length();
  ASSERT_GT(L_true, 0.0);

  // The excitation of `ftwire demo` (nominal model 10 % / 5 % off the truth, 10 poses).
  char nominal[64];
  std::snprintf(nominal, sizeof nominal, "%.6g", c_true[1] * 1.1);
  ChildProcess excite({binary("ftwire"),
                       "identify",
                       "--excite",
                       "--domain",
                       std::to_string(kDomain),
                       "--seed",
                       "1",
                       "--poses",
                       "10",
                       "--timeout",
                       "10",
                       "--nominal-c",
                       nominal,
                       nominal,
                       nominal,
                       "--nominal-length",
                       std::to_string(L_true * 1.05),
                       "--max-translation",
                       "0.1",
                       "--max-rotation",
                       "0.6"});
  const auto rc = excite.wait(75s);
  if (!rc) excite.terminate();
  ASSERT_TRUE(rc.has_value()) << "ftwire identify --excite did not finish in 75 s\n" << excite.stdout_text();
  const auto est = params.latest();
  ASSERT_TRUE(est.has_value()) << "no WireParams\n"
                               << excite.stdout_text() << excite.stderr_text() << identify.stderr_text();
  EXPECT_EQ(*rc, 0) << "excite reports no convergence: " << excite.stdout_text();
  EXPECT_TRUE(est->converged()) << est->method();
  EXPECT_GE(est->samples(), 10u);
  EXPECT_NE(est->method().find("+gravity"), std::string::npos) << est->method();
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(est->c()[i], c_true[k], 0.03 * c_true[k]) << "c" << k + 1 << " " << est->method();
    EXPECT_GT(est->sigma_c()[i], 0.0);
  }
  EXPECT_NEAR(est->length(), L_true, 0.03 * L_true) << est->method();

  EXPECT_EQ(identify.terminate(), 0) << identify.stderr_text();
  EXPECT_EQ(sensing.terminate(), 0) << sensing.stderr_text();
  EXPECT_EQ(sim.terminate(), 0) << sim.stderr_text();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("seconds", std::to_string(s));
  std::printf(
      "chain test: c = (%.4f, %.4f, %.4f) vs (%.4f, %.4f, %.4f), L = %.4f vs %.4f, %u samples, %.1f s\n",
      est->c()[0], est->c()[1], est->c()[2], c_true[0], c_true[1], c_true[2], est->length(), L_true,
      est->samples(), s);
}

}  // namespace
}  // namespace ftwire::test
