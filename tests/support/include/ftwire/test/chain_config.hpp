#pragma once
/// @file The YAML of the simulated sensor chain the recording tests run (ftwire-sim at 100 Hz
/// ticks on the stiff 3 mm wire, ftwire-sensing on the simulator's sensor with the reference
/// hardware frame, a tool weight and a bias, ftwire-shape on the nominal parameters with the
/// stability, monitor and collision checks off): one configuration for record_test and
/// mcap_record_test, which compare what they record against the same chain.
#include <sstream>
#include <string>

namespace ftwire::test {

/// The chain's configuration on DDS domain `domain`.
inline std::string sim_chain_config(int domain) {
  std::ostringstream c;
  c << "dds: {domain_id: " << domain << "}\n"
    << "ftwire-sim:\n  mode: realtime\n  tick: 0.01\n  truth_rate_hz: 50\n"
    << "  world:\n    seed: 4\n    wire: {preset: nitinol-3mm-820}\n"
    << "ftwire-sensing:\n  driver: sim\n  pipeline:\n"
    << "    frame: {preset: reference_hardware}\n"
    << "    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}\n"
    << "    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}\n"
    << "ftwire-shape:\n  nominal: {c: [0.214, 0.278, 0.278], length: 0.82}\n  stability: false\n"
    << "  monitor: {enabled: false}\n  collision: {enabled: false}\n";
  return c.str();
}

}  // namespace ftwire::test
