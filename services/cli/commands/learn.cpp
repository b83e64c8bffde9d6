/// `ftwire learn train`: trains a learned shape model (common/learning, issue #15) on recordings
/// in the shared/data layout.
///
///   ftwire learn train --model fcnn|dcnn|sncae|hybrid --from CSV... --out FILE
///       (--wire PRESET | --c c1,c2,c3 --length L) [--calibration FILE]
///       [--physics analytic|loaded [--gravity gx,gy,gz --rho-a X]] [--range FIRST:LAST]
///       [--seed N] [--epochs N] [--patience N] [--val-block f] [--hidden N] [--batch N]
///       [--lr X] [--weight-decay X] [--latent-weight W] [--loss points|markers]
///       [--correction-penalty X] [--smoothness X] [--stretch X]
///
/// Per sample: input a = calibration(w) (w the recorded wrench tau_x..f_z, N·m and N, base wire
/// frame; a = w without --calibration), target the curve points p0..p<m−1> (m, base wire frame),
/// markers for the validation error. --loss markers (fcnn, dcnn, hybrid) trains on the markers
/// instead: the mean squared distance from each measured marker to the predicted polyline, and
/// stops early on the validation block's median marker RMS (ftwire::learning, training_loss.hpp).
/// --correction-penalty λ adds λ·mean(net(a)²) (normalised): the hybrid's correction is pulled to
/// zero; --smoothness μ adds μ·∫|net''|² (the network output's second arc-length derivative,
/// normalised), which keeps a marker-trained shape a smooth curve; --stretch ν adds ν·mean((segment
/// length / the targets' mean segment length − 1)²): the wire is inextensible. The hybrid also gets the
/// physics shape of a (gravity-free, or loaded: ρA = --rho-a kg/m under g = --gravity m/s² in the base wire
/// frame), computed once. Several --from files are concatenated in the order given (--range applies to each).
/// The validation block is the last --val-block fraction of the samples (contiguous: the samples are a walk,
/// a shuffled split would leak neighbours); training stops early after --patience epochs without a better
/// validation loss and keeps the best weights. Deterministic for a seed (one thread). A progress bar on
/// stderr when it is a terminal.
///
/// Output: FILE (LibTorch archive + JSON metadata, `ftwire estimate --backend learned --model
/// FILE`), a summary on stderr, and as the last stdout line
///   {"model":kind,"samples":n,"epochs":n,"seconds":x,"val_median_mm":x,"best_epoch":n,
///    "train_samples":n,"val_samples":n,"seed":n,"loss":"points"|"markers","out":FILE}
/// Exit 0 on success, 1 when training fails (diverged), 2 on bad input (one line on stderr).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "commands/wire_options.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/training_data.hpp"
#include "ftwire/sensing/calibration.hpp"
#endif

namespace ftwire::cli {
namespace {

using wire_options::BadInput;

struct Options {
  std::string model, out, wire_preset, c_text, length_text, calibration, range_text;
  std::vector<std::string> from;
  std::string physics = "analytic";
  std::string gravity_text, rho_a_text;
  std::string seed_text = "0", epochs_text = "800", patience_text = "80", val_text = "0.15";
  std::string hidden_text = "128", batch_text = "32", lr_text = "1e-3", latent_text = "1";
  std::string weight_decay_text = "1e-5", loss_text = "points", penalty_text = "0", smooth_text = "0";
  std::string stretch_text = "0";
};

#ifdef FTWIRE_HAVE_LEARNING
using wire_options::parse_int;
using wire_options::parse_list;
using wire_options::parse_number;

int train(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.model.empty()) throw BadInput("--model is required: fcnn, dcnn, sncae or hybrid");
  if (o.model == "lambda")
    throw BadInput("--model lambda: not built yet (the recording holds no gripper pose b to learn it from)");
  const auto kind = learning::parse_kind(o.model);
  if (!kind) throw BadInput("--model: unknown kind '" + o.model + "' (expected: fcnn, dcnn, sncae, hybrid)");
  if (o.from.empty()) throw BadInput("--from CSV is required");
  if (o.out.empty()) throw BadInput("--out FILE is required");
  const rod::WireParams wire = wire_options::wire_params(o.wire_preset, o.c_text, o.length_text);
  estimation::SampleRanges range;
  if (auto e = estimation::SampleRanges::parse(o.range_text, range)) throw BadInput("--range: " + *e);

  learning::TrainOptions to;
  to.kind = *kind;
  to.seed = static_cast<std::uint64_t>(parse_int(o.seed_text, "--seed", 0, 2000000000));
  to.epochs = parse_int(o.epochs_text, "--epochs", 1, 1000000);
  to.patience = parse_int(o.patience_text, "--patience", 1, 1000000);
  to.val_fraction = parse_number(o.val_text, "--val-block");
  if (!(to.val_fraction > 0.0 && to.val_fraction <= 0.5)) throw BadInput("--val-block: must be in (0, 0.5]");
  to.hidden = parse_int(o.hidden_text, "--hidden", 1, 4096);
  to.batch = parse_int(o.batch_text, "--batch", 1, 1000000);
  to.learning_rate = parse_number(o.lr_text, "--lr");
  if (!(to.learning_rate > 0.0)) throw BadInput("--lr: must be > 0");
  to.sncae_latent_weight = parse_number(o.latent_text, "--latent-weight");
  if (!(to.sncae_latent_weight >= 0.0)) throw BadInput("--latent-weight: must be >= 0");
  to.weight_decay = parse_number(o.weight_decay_text, "--weight-decay");
  if (!(to.weight_decay >= 0.0)) throw BadInput("--weight-decay: must be >= 0");
  to.correction_penalty = parse_number(o.penalty_text, "--correction-penalty");
  if (!(to.correction_penalty >= 0.0)) throw BadInput("--correction-penalty: must be >= 0");
  to.smoothness = parse_number(o.smooth_text, "--smoothness");
  if (!(to.smoothness >= 0.0)) throw BadInput("--smoothness: must be >= 0");
  to.stretch = parse_number(o.stretch_text, "--stretch");
  if (!(to.stretch >= 0.0)) throw BadInput("--stretch: must be >= 0");
  if (auto e = learning::parse_loss(o.loss_text, to.loss)) throw BadInput("--loss: " + *e);
  if (to.loss == learning::LossKind::kMarkers && *kind == learning::ModelKind::kSncae)
    throw BadInput("--loss markers: not for sncae (use fcnn, dcnn or hybrid)");

  // Physics backend of the hybrid (its shapes are computed once, for every training sample).
  nlohmann::json physics = {{"backend", o.physics}};
  std::unique_ptr<estimation::ShapeBackend> backend;
  if (o.physics != "analytic" && o.physics != "loaded")
    throw BadInput("--physics: unknown backend '" + o.physics + "' (expected: analytic, loaded)");
  if (o.physics == "loaded") {
    if (o.gravity_text.empty() || o.rho_a_text.empty())
      throw BadInput(
          "--physics loaded needs --gravity gx,gy,gz (m/s², base wire frame) and --rho-a X (kg/m)");
    const auto g = parse_list(o.gravity_text, "--gravity", 3, "components gx,gy,gz (m/s², base wire frame)");
    const double rho_a = parse_number(o.rho_a_text, "--rho-a");
    if (!(rho_a >= 0.0)) throw BadInput("--rho-a: must be >= 0 (kg/m)");
    physics["gravity_base"] = g;
    physics["rho_a"] = rho_a;
  } else if (!o.gravity_text.empty() || !o.rho_a_text.empty()) {
    throw BadInput("--gravity/--rho-a are for --physics loaded");
  }
  if (*kind != learning::ModelKind::kHybrid && o.physics != "analytic")
    throw BadInput("--physics is for --model hybrid");

  std::unique_ptr<sensing::Calibration> calibration;
  nlohmann::json cal_meta = nullptr;
  std::string error;
  if (!o.calibration.empty()) {
    calibration = sensing::load_calibration(o.calibration, error);
    if (!calibration) throw BadInput(error);
    cal_meta = {{"file", o.calibration},
                {"type", calibration->type()},
                {"hash", learning::hash_file(o.calibration).value_or("")}};
  }

  // The training set: every --from file's samples in range, in order.
  learning::TrainingSet data;
  std::size_t skipped = 0;
  for (const auto& csv : o.from) {
    learning::TrainingSet part;
    learning::TrainingSetInfo info;
    if (*kind == learning::ModelKind::kHybrid && !backend) {
      // The target point count fixes the physics backend's: read it from the first file.
      std::map<std::int64_t, std::vector<geometry::Vec3>> curves;
      if (auto e = learning::read_curve_points(csv, curves)) throw BadInput(*e);
      if (curves.empty()) throw BadInput("'" + csv + "': no data rows");
      backend = learning::physics_from_metadata(nlohmann::json{{"physics", physics}}, wire,
                                                static_cast<int>(curves.begin()->second.size()), error);
      if (!backend) throw BadInput(error);
    }
    if (auto e = learning::build_training_set(csv, range, calibration.get(), backend.get(), part, info))
      throw BadInput(*e);
    for (const auto& s : info.skipped) std::cerr << "ftwire learn train: " << csv << ": " << s << "\n";
    skipped += info.skipped.size();
    if (!data.a.empty() && part.shapes[0].size() != data.shapes[0].size())
      throw BadInput("'" + csv + "': " + std::to_string(part.shapes[0].size()) +
                     " curve points per sample, " + o.from[0] + " has " +
                     std::to_string(data.shapes[0].size()));
    data.a.insert(data.a.end(), part.a.begin(), part.a.end());
    data.shapes.insert(data.shapes.end(), part.shapes.begin(), part.shapes.end());
    data.physics.insert(data.physics.end(), part.physics.begin(), part.physics.end());
    data.markers.insert(data.markers.end(), part.markers.begin(), part.markers.end());
  }

  const bool bar = isatty(STDERR_FILENO) != 0;
  if (bar)
    to.progress = [](int epoch, int max, double train_loss, double val_loss) {
      const int width = 30;
      const int filled = static_cast<int>(width * static_cast<double>(epoch) / max);
      std::fprintf(stderr, "\r[%s%s] epoch %d/%d  train %.4g  val %.4g ", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), epoch, max, train_loss, val_loss);
      std::fflush(stderr);
    };

  nlohmann::json meta;
  meta["wire"] = {{"c", {wire.c(0), wire.c(1), wire.c(2)}}, {"L", wire.L}, {"radius", wire.radius}};
  if (*kind == learning::ModelKind::kHybrid) meta["physics"] = physics;
  meta["calibration"] = cal_meta;
  meta["source"] = o.from;
  meta["range"] = o.range_text;
  learning::TrainReport report;
  const auto model = learning::Model::train(data, to, meta, report, error);
  if (bar) std::fprintf(stderr, "\n");
  if (!model) {
    std::cerr << "ftwire learn train: " << error << "\n";
    return 1;
  }
  if (auto e = model->save(o.out)) throw BadInput(*e);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "ftwire learn train: " << o.model << " on " << data.a.size() << " samples (" << skipped
            << " skipped; validation: the last " << report.val_samples << "), " << report.epochs
            << " epochs (best " << report.best_epoch << "), validation median " << report.val_median_mm
            << " mm, " << seconds << " s -> " << o.out << "\n";
  nlohmann::ordered_json j;
  j["model"] = o.model;
  j["samples"] = data.a.size();
  j["epochs"] = report.epochs;
  j["seconds"] = seconds;
  j["val_median_mm"] = report.val_median_mm;
  j["best_epoch"] = report.best_epoch;
  j["train_samples"] = report.train_samples;
  j["val_samples"] = report.val_samples;
  j["seed"] = to.seed;
  j["loss"] = learning::loss_name(to.loss);
  j["out"] = o.out;
  std::cout << j.dump() << std::endl;
  return 0;
}
#endif

std::function<int()> setup_learn(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.description("learned shape models (LibTorch): train");
  app.require_subcommand(1);
  auto* t = app.add_subcommand("train", "train a model on recordings (shared/data layout)");
  t->add_option("--model", o->model, "model kind: fcnn, dcnn, sncae, hybrid");
  t->add_option("--from", o->from, "recording CSV(s): sample, tau_x..f_z, m<k>_x/y/z, p<k>_x/y/z")
      ->expected(1, -1);
  t->add_option("--out", o->out, "model file to write");
  t->add_option("--wire", o->wire_preset, "wire model preset (c, L), e.g. nitinol-2mm-820");
  t->add_option("--c", o->c_text, "wire stiffness c1,c2,c3 (N·m²)");
  t->add_option("--length", o->length_text, "wire length L (m)");
  t->add_option("--calibration", o->calibration,
                "calibration applied to the wrench first (ftwire calibrate[-shape])");
  t->add_option("--physics", o->physics, "hybrid: physics backend, analytic (default) or loaded");
  t->add_option("--gravity", o->gravity_text,
                "hybrid, loaded: gravity gx,gy,gz in the base wire frame (m/s²)");
  t->add_option("--rho-a", o->rho_a_text, "hybrid, loaded: line density (kg/m)");
  t->add_option("--range", o->range_text, "only samples with index in FIRST:LAST (several: A:B,C:D)");
  t->add_option("--seed", o->seed_text, "random seed (default 0)");
  t->add_option("--epochs", o->epochs_text, "maximum epochs (default 800)");
  t->add_option("--patience", o->patience_text, "early stopping patience in epochs (default 80)");
  t->add_option("--val-block", o->val_text, "validation block: last fraction of the samples (default 0.15)");
  t->add_option("--hidden", o->hidden_text, "hidden width (default 128)");
  t->add_option("--batch", o->batch_text, "mini-batch size (default 32)");
  t->add_option("--lr", o->lr_text, "Adam learning rate (default 1e-3)");
  t->add_option("--latent-weight", o->latent_text, "sncae: weight of the latent-to-wrench term (default 1)");
  t->add_option("--weight-decay", o->weight_decay_text, "Adam weight decay (L2, default 1e-5)");
  t->add_option("--loss", o->loss_text,
                "training loss: points (curve points, default) or markers (marker distance to the shape)");
  t->add_option("--correction-penalty", o->penalty_text,
                "weight of mean(net(a)^2): pulls the hybrid's correction to zero (default 0)");
  t->add_option("--smoothness", o->smooth_text,
                "weight of the network output's squared second derivative along the wire (default 0)");
  t->add_option("--stretch", o->stretch_text,
                "weight of the squared relative segment stretch of the predicted shape (default 0)");
  return [o, t]() -> int {
    if (!t->parsed()) return 2;
#ifdef FTWIRE_HAVE_LEARNING
    try {
      return train(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire learn train: " << e.what() << "\n";
      return 2;
    }
#else
    std::cerr << "ftwire learn train: not available in this build (configured without LibTorch: "
                 "FTWIRE_WITH_TORCH=OFF)\n";
    return 2;
#endif
  };
}

}  // namespace

FTWIRE_COMMAND("learn", setup_learn);

}  // namespace ftwire::cli
