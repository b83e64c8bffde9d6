#include "system/config.hpp"

#include <sstream>

namespace ftwire::cli::system {

std::vector<std::string> default_services() {
  return {"ftwire-sim", "ftwire-sensing", "ftwire-shape", "ftwire-identify", "ftwire-arm"};
}

std::string pose_yaml(const std::vector<double>& q) {
  if (q.size() != 6) return "";
  std::ostringstream os;
  os << "{position: [" << q[0] << ", " << q[1] << ", " << q[2] << "], rpy: [" << q[3] << ", " << q[4] << ", "
     << q[5] << "]}";
  return os.str();
}

std::string pose_yaml(const geometry::Pose& b) {
  std::ostringstream os;
  os.precision(17);
  os << "[";
  for (int r = 0; r < 4; ++r) {
    os << (r > 0 ? ", [" : "[");
    for (int c = 0; c < 4; ++c) os << (c > 0 ? ", " : "") << b.matrix()(r, c);
    os << "]";
  }
  os << "]";
  return os.str();
}

std::string config_yaml(const SystemConfig& c, const sim::Wire& w, int domain, const std::string& dir) {
  const auto has = [&](const std::string& s) {
    for (const auto& x : c.services) {
      if (x == s) return true;
    }
    return false;
  };
  std::ostringstream fusion;
  fusion << "{enabled: " << (c.fusion ? "true" : "false") << ", pose_std_m: " << c.pose_std_m
         << ", pose_std_rad: " << c.pose_std_rad << "}";
  std::ostringstream os;
  // ArmState goes out at truth_rate_hz; ftwire-shape's collision test reads its `moving` flag:
  // 50 Hz keeps that flag within 20 ms of the arm (at 20 Hz, up to 50 ms late).
  constexpr const char* kFilter = "{type: butterworth2, cutoff_hz: 20, rate_hz: 100}";  // the sensing filter
  os << "# Written by `ftwire demo` / `ftwire experiment`: every service on a private DDS domain.\n"
     << "dds: {domain_id: " << domain
     << (c.security_dir.empty() ? std::string() : ", security: {dir: \"" + c.security_dir + "\"}") << "}\n"
     << "ftwire-sim:\n  mode: " << c.sim_mode << "\n  tick: 0.01\n"
     << (c.sim_speed != 1.0 ? "  speed: " + std::to_string(c.sim_speed) + "\n" : "")
     << "  truth_rate_hz: " << c.truth_rate_hz << "\n"
     << "  world:\n    seed: " << c.seed << "\n    wire: {preset: " << c.preset << "}\n"
     << "    truth_points: 41\n"
     << (c.initial_b.empty() ? "" : "    initial_b: " + c.initial_b + "\n")
     // A calibrated sensor (as the control experiment of the thesis): what a calibration leaves
     // is noise, drift and spikes; cross-talk and the quadratic non-linearity are calibrated out.
     << (c.raw_sensor ? ""
                      : "    sensor: {cross_talk: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],"
                        "[0,0,0,0,1,0],[0,0,0,0,0,1]], quadratic: [0, 0, 0, 0, 0, 0]}\n")
     << "    arm: {max_linear_speed: " << c.arm_max_linear_speed
     << ", max_angular_speed: " << c.arm_max_angular_speed << ", position_noise_std: " << c.arm_position_noise
     << ", rotation_noise_std_deg: " << c.arm_rotation_noise_deg << ", noise_model: " << c.arm_noise_model
     << "}\n"
     << "ftwire-sensing:\n  driver: sim\n  pipeline:\n"
     << "    frame: {preset: reference_hardware}\n"
     << "    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}\n"
     // The sensor was tared before the wire was grasped (its bias at that time is known).
     << "    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}\n"
     << "    filter: " << kFilter << "\n"
     << "ftwire-shape:\n  points: 41\n  fusion: " << fusion.str() << "\n  nominal: {c: [" << w.c.x() << ", "
     << w.c.y() << ", " << w.c.z() << "], length: " << w.L << "}\n"
     << (c.gravity_models ? "  backend: loaded\n  line_density_kg_m: " + std::to_string(w.rho_a) + "\n" : "")
     // The collision detector's motion prediction passes through the sensing filter too.
     << (c.shape_collision_detector ? "  collision: {prediction_filter: " + std::string(kFilter) + "}\n"
                                    : "  collision: {enabled: false}\n");
  if (has("ftwire-identify")) {
    os << "ftwire-identify:\n  state_file: " << dir << "/identify-state.json\n"
       << "  estimator: {cost: " << c.identify_cost
       << (c.gravity_models ? ", gravity: {enabled: true, line_density_kg_m: " + std::to_string(w.rho_a) +
                                  "}, noise: {enabled: true}, max_samples: 20"
                            : "")
       << (c.identify_round ? ", round: true}\n" : "}\n");
  }
  std::string arm = c.arm_section;
  if (c.gravity_models && c.arm_loaded_model && !arm.empty() && arm.back() == '}') {
    arm.pop_back();
    arm += std::string(arm.find_first_not_of("{ ") == std::string::npos ? "" : ", ") +
           "model: loaded, line_density_kg_m: " + std::to_string(w.rho_a) + "}";
  }
  if (!arm.empty() && arm.back() == '}') {
    arm.pop_back();
    arm += std::string(arm.find_first_not_of("{ ") == std::string::npos ? "" : ", ") +
           "fusion: " + fusion.str() + "}";
  }
  os << "ftwire-arm: " << arm << "\n";
  if (has("ftwire-plan")) os << "ftwire-plan: " << c.plan_section << "\n";
  return os.str();
}

}  // namespace ftwire::cli::system
