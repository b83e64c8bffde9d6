/// `ftwire identify`: identification of the wire parameters η = (c1, c2, c3, L).
///
///   ftwire identify --from FILE [--seed N] [--cost absolute|differential] [--round]
///                   [--config FILE.json] [--max-samples N]
///
/// Offline mode (--from): runs the estimator on a recorded CSV (layout in
/// ftwire/identification/csv.hpp) and prints one JSON object
///   {"c":[c1,c2,c3],"L":x,"sigma_c":[3],"sigma_L":x,"converged":bool,"samples":n,"seconds":x,
///    "status":"ok"}
/// (N·m², m, s). Exit 0 with an estimate, 1 without one (status and message say why; c, L null).
///
/// Extending: each mode is one entry of `Mode` below with its own options and run function;
/// the live `--excite` mode (commands the second gripper over DDS while ftwire-identify
/// collects samples) is to be added the same way, sharing the estimator options.
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "command_registry.hpp"
#include "ftwire/identification/csv.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/identification/persistence.hpp"

namespace ftwire::cli {
namespace {

namespace id = ftwire::identification;

/// Options common to every identify mode (estimator configuration).
struct EstimatorArgs {
  std::string config_file;            ///< JSON EstimatorConfig (fields optional)
  std::optional<std::uint64_t> seed;  ///< overrides the config's seed
  std::string cost;                   ///< "absolute" | "differential" (overrides the config)
  bool round = false;                 ///< c2 = c3
  std::optional<int> max_samples;     ///< overrides the config's window

  void add_to(CLI::App& app) {
    app.add_option("--config", config_file, "estimator configuration (JSON, see ftwire/identification)")
        ->check(CLI::ExistingFile);
    app.add_option("--seed", seed, "seed of the particle swarm (same seed, same data: same result)");
    app.add_option("--cost", cost, "identification cost")->check(CLI::IsMember({"absolute", "differential"}));
    app.add_flag("--round", round, "round wire: enforce c2 = c3");
    app.add_option("--max-samples", max_samples, "use at most the last N samples (0 = all)")
        ->check(CLI::NonNegativeNumber);
  }

  /// Builds the config; throws std::runtime_error with a one-line reason.
  [[nodiscard]] id::EstimatorConfig config() const {
    id::EstimatorConfig cfg;
    if (!config_file.empty()) {
      std::ifstream in(config_file);
      std::stringstream ss;
      ss << in.rdbuf();
      cfg = id::config_from_json_text(ss.str());
    }
    if (seed) cfg.seed = *seed;
    if (cost == "absolute") cfg.cost.kind = id::CostKind::kAbsolute;
    if (cost == "differential") cfg.cost.kind = id::CostKind::kDifferential;
    if (round) cfg.round = true;
    if (max_samples) cfg.max_samples = *max_samples;
    if (auto e = cfg.validate()) throw std::runtime_error("config: " + *e);
    return cfg;
  }
};

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const id::Estimate& e) {
  nlohmann::json j;
  if (e.ok()) {
    j["c"] = {e.c[0], e.c[1], e.c[2]};
    j["L"] = e.L;
    j["sigma_c"] = {number_or_null(e.sigma_c[0]), number_or_null(e.sigma_c[1]), number_or_null(e.sigma_c[2])};
    j["sigma_L"] = number_or_null(e.sigma_L);
  } else {
    j["c"] = nullptr;
    j["L"] = nullptr;
    j["sigma_c"] = nullptr;
    j["sigma_L"] = nullptr;
  }
  j["converged"] = e.converged;
  j["samples"] = e.samples;
  j["seconds"] = e.seconds;
  j["status"] = std::string(id::to_string(e.status));
  if (!e.ok()) j["message"] = e.message;
  return j;
}

int run_from_file(const std::string& file, const EstimatorArgs& args) {
  const id::EstimatorConfig cfg = args.config();
  const id::CsvReadResult csv = id::read_samples_csv_file(file);
  if (!csv.ok) {
    std::cerr << "ftwire identify: " << csv.error << "\n";
    return 1;
  }
  const id::Estimate e = id::identify(csv.samples, cfg);
  std::cout << to_json(e).dump() << std::endl;
  if (!e.ok()) {
    std::cerr << "ftwire identify: " << id::to_string(e.status) << ": " << e.message << "\n";
    return 1;
  }
  return 0;
}

std::function<int()> setup_identify(CLI::App& app) {
  app.description("identify the wire's stiffness c and length L (offline from a recording: --from)");
  auto args = std::make_shared<EstimatorArgs>();
  auto from = std::make_shared<std::string>();
  args->add_to(app);
  // Modes are mutually exclusive; add `--excite` here (app.add_flag(...)->excludes(from_opt)).
  auto* from_opt =
      app.add_option("--from", *from, "recorded CSV (t,tau_x..f_z,b_px..b_qw)")->check(CLI::ExistingFile);
  return [args, from, from_opt]() -> int {
    if (from_opt->count() > 0) return run_from_file(*from, *args);
    std::cerr << "ftwire identify: choose a mode: --from FILE\n";
    return 2;
  };
}

FTWIRE_COMMAND("identify", setup_identify);

}  // namespace
}  // namespace ftwire::cli
