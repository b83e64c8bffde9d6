/// `ftwire learn train`: trains a learned shape model (common/learning, issue #15) on recordings
/// in the shared/data layout, or the Λ model (a → gripper pose b); `ftwire learn eval-lambda`
/// evaluates a Λ model on a recording.
///
///   ftwire learn train --model fcnn|dcnn|sncae|hybrid|lambda --from CSV... --out FILE
///       (--wire PRESET | --c c1,c2,c3 --length L) [--calibration FILE]
///       [--physics analytic|loaded [--gravity gx,gy,gz --rho-a X]] [--range FIRST:LAST]
///       [--seed N] [--epochs N] [--patience N] [--val-block f] [--hidden N] [--batch N]
///       [--lr X] [--weight-decay X] [--latent-weight W] [--loss points|markers]
///       [--correction-penalty X] [--smoothness X] [--stretch X] [--pose b|true_b] [--rotation-weight X]
///   ftwire learn eval-lambda --model FILE --from CSV [--range FIRST:LAST] [--calibration FILE]
///       [--pose b|true_b] [--analytic [--gravity gx,gy,gz --rho-a X]]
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
/// --model lambda (Λ, common/learning model.hpp): the target is the second gripper's pose b (base
/// wire frame) of the columns b_x..b_qz (the arm state; --pose true_b: the simulator's truth), which
/// `ftwire record` and `ftwire dataset` write and shared/data lacks (one-line error). Loss: position
/// MSE (normalised) + --rotation-weight (default 1) · |R − R_true|²_F, R from a 6-D rotation by
/// Gram–Schmidt; the validation error is the median position (mm) and rotation (degrees) error.
///
/// Output: FILE (LibTorch archive + JSON metadata, `ftwire estimate --backend learned --model
/// FILE`), a summary on stderr, and as the last stdout line
///   {"model":kind,"samples":n,"epochs":n,"seconds":x,"val_median_mm":x,"best_epoch":n,
///    "train_samples":n,"val_samples":n,"seed":n,"loss":"points"|"markers"|"pose","out":FILE}
/// (lambda: val_median_mm is the position error, and "val_median_deg":x the rotation error).
/// Exit 0 on success, 1 when training fails (diverged), 2 on bad input (one line on stderr).
///
/// eval-lambda: per sample in range, b̂ = Λ(a) (a as in training: --calibration must be the model's)
/// against the recorded pose (--pose), and with --analytic also the rod model's tip pose Γ(a)
/// (rod::forward with the model file's wire c, L; gravity-free, or under the weight ρA·g with
/// --gravity (m/s², base wire frame) and --rho-a (kg/m)): what a model-based Λ gives on the same
/// wrench. Last stdout line:
///   {"model":FILE,"from":CSV,"samples":n,"skipped":n,"pos_mm":{"median":x,"p90":x,"max":x},
///    "rot_deg":{…},"us_per_call":x[,"analytic":{"pos_mm":{…},"rot_deg":{…},"failed":n,"load":bool}]}
/// position error |b̂ − b| (mm), rotation error the geodesic angle (degrees); us_per_call the mean
/// wall time of one Model::pose, µs. Exit 0, or 2 on bad input (one line on stderr).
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
#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/learning/rotation_6d.hpp"
#include "ftwire/learning/training_data.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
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
  std::string pose = "b", rotation_weight_text = "1";
};

/// `learn eval-lambda`.
struct EvalOptions {
  std::string model, from, range_text, calibration, pose = "b", gravity_text, rho_a_text;
  bool analytic = false;
};

#ifdef FTWIRE_HAVE_LEARNING
using wire_options::parse_int;
using wire_options::parse_list;
using wire_options::parse_number;

int train(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.model.empty()) throw BadInput("--model is required: fcnn, dcnn, sncae, hybrid or lambda");
  const auto kind = learning::parse_kind(o.model);
  if (!kind)
    throw BadInput("--model: unknown kind '" + o.model + "' (expected: fcnn, dcnn, sncae, hybrid, lambda)");
  const bool lambda = *kind == learning::ModelKind::kLambda;
  if (o.pose != "b" && o.pose != "true_b") throw BadInput("--pose: expected b or true_b");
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
  to.rotation_weight = parse_number(o.rotation_weight_text, "--rotation-weight");
  if (!(to.rotation_weight >= 0.0)) throw BadInput("--rotation-weight: must be >= 0");
  if (lambda && (to.loss != learning::LossKind::kPoints || to.correction_penalty != 0.0 ||
                 to.smoothness != 0.0 || to.stretch != 0.0))
    throw BadInput(
        "--model lambda: --loss, --correction-penalty, --smoothness and --stretch are for shape models");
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
    if (lambda) {
      if (auto e = learning::build_pose_training_set(csv, range, calibration.get(), o.pose, part, info))
        throw BadInput(*e);
      for (const auto& s : info.skipped) std::cerr << "ftwire learn train: " << csv << ": " << s << "\n";
      skipped += info.skipped.size();
      data.a.insert(data.a.end(), part.a.begin(), part.a.end());
      data.poses.insert(data.poses.end(), part.poses.begin(), part.poses.end());
      continue;
    }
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
  if (lambda) meta["pose_columns"] = o.pose;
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
            << " mm" << (lambda ? ", " + std::to_string(report.val_median_deg) + " deg" : std::string())
            << ", " << seconds << " s -> " << o.out << "\n";
  nlohmann::ordered_json j;
  j["model"] = o.model;
  j["samples"] = data.a.size();
  j["epochs"] = report.epochs;
  j["seconds"] = seconds;
  j["val_median_mm"] = report.val_median_mm;
  if (lambda) j["val_median_deg"] = report.val_median_deg;
  j["best_epoch"] = report.best_epoch;
  j["train_samples"] = report.train_samples;
  j["val_samples"] = report.val_samples;
  j["seed"] = to.seed;
  j["loss"] = lambda ? std::string("pose") : learning::loss_name(to.loss);
  j["out"] = o.out;
  std::cout << j.dump() << std::endl;
  return 0;
}

/// {"median", "p90", "max"} of `v`.
nlohmann::ordered_json summary_json(const std::vector<double>& v) {
  const auto s = estimation::summarise_errors(v);
  return {{"median", s.median}, {"p90", s.p90}, {"max", s.max}};
}

int eval_lambda(const EvalOptions& o) {
  if (o.model.empty()) throw BadInput("--model FILE is required");
  if (o.from.empty()) throw BadInput("--from CSV is required");
  if (o.pose != "b" && o.pose != "true_b") throw BadInput("--pose: expected b or true_b");
  estimation::SampleRanges range;
  if (auto e = estimation::SampleRanges::parse(o.range_text, range)) throw BadInput("--range: " + *e);
  std::string error;
  const auto model = learning::Model::load(o.model, error, learning::ModelKind::kLambda);
  if (!model) throw BadInput(error);
  if (auto e = learning::check_calibration(model->metadata(), o.calibration)) throw BadInput(*e);
  std::unique_ptr<sensing::Calibration> calibration;
  if (!o.calibration.empty()) {
    calibration = sensing::load_calibration(o.calibration, error);
    if (!calibration) throw BadInput(error);
  }
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  rod::WireParams wire;
  if (o.analytic) {
    if (auto e = learning::wire_from_metadata(model->metadata(), wire))
      throw BadInput("model '" + o.model + "': " + *e);
    if (o.gravity_text.empty() != o.rho_a_text.empty())
      throw BadInput("--gravity and --rho-a go together (the baseline's weight)");
    if (!o.gravity_text.empty()) {
      const auto g = wire_options::parse_list(o.gravity_text, "--gravity", 3, "components gx,gy,gz (m/s²)");
      const double rho_a = parse_number(o.rho_a_text, "--rho-a");
      if (!(rho_a >= 0.0)) throw BadInput("--rho-a: must be >= 0 (kg/m)");
      fo.load = rho_a * geometry::Vec3(g[0], g[1], g[2]);
    }
  } else if (!o.gravity_text.empty() || !o.rho_a_text.empty()) {
    throw BadInput("--gravity/--rho-a are for --analytic");
  }
  learning::TrainingSet data;
  learning::TrainingSetInfo info;
  if (auto e = learning::build_pose_training_set(o.from, range, calibration.get(), o.pose, data, info))
    throw BadInput(*e);
  std::vector<double> pos_mm, rot_deg, a_pos_mm, a_rot_deg;
  std::size_t failed = 0, analytic_failed = 0;
  double pose_seconds = 0.0;
  for (std::size_t i = 0; i < data.a.size(); ++i) {
    const geometry::Pose& b = data.poses[i];
    geometry::Pose p;
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = model->pose(data.a[i], p, error);
    pose_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) {
      ++failed;
    } else {
      pos_mm.push_back(1e3 * (p.translation() - b.translation()).norm());
      rot_deg.push_back(learning::rotation_angle_deg(p.linear(), b.linear()));
    }
    if (!o.analytic) continue;
    const auto r = rod::forward(wire, data.a[i], fo);
    if (!r.ok) {
      ++analytic_failed;
      continue;
    }
    a_pos_mm.push_back(1e3 * (r.tip.translation() - b.translation()).norm());
    a_rot_deg.push_back(learning::rotation_angle_deg(r.tip.linear(), b.linear()));
  }
  if (pos_mm.empty()) throw BadInput("no sample evaluated (" + error + ")");
  nlohmann::ordered_json j;
  j["model"] = o.model;
  j["from"] = o.from;
  j["samples"] = pos_mm.size();
  j["skipped"] = info.skipped.size() + failed;
  j["pos_mm"] = summary_json(pos_mm);
  j["rot_deg"] = summary_json(rot_deg);
  j["us_per_call"] = 1e6 * pose_seconds / static_cast<double>(data.a.size());
  if (o.analytic)
    j["analytic"] = {{"pos_mm", summary_json(a_pos_mm)},
                     {"rot_deg", summary_json(a_rot_deg)},
                     {"failed", analytic_failed},
                     {"load", !o.gravity_text.empty()}};
  std::cout << j.dump() << std::endl;
  return 0;
}
#endif

std::function<int()> setup_learn(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.description("learned models (LibTorch): train, eval-lambda");
  app.require_subcommand(1);
  auto* t = app.add_subcommand("train", "train a model on recordings (shared/data layout)");
  t->add_option("--model", o->model, "model kind: fcnn, dcnn, sncae, hybrid, lambda");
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
  t->add_option("--pose", o->pose,
                "lambda: target pose columns, b (arm state, default) or true_b (sim truth)");
  t->add_option("--rotation-weight", o->rotation_weight_text,
                "lambda: weight of the rotation loss |R - R_true|_F^2 (default 1)");
  auto eo = std::make_shared<EvalOptions>();
  auto* ev = app.add_subcommand("eval-lambda", "errors of a lambda model's gripper pose on a recording");
  ev->add_option("--model", eo->model, "lambda model file (ftwire learn train --model lambda)");
  ev->add_option("--from", eo->from, "recording CSV with the pose columns (b_x..b_qz)");
  ev->add_option("--range", eo->range_text, "only samples with index in FIRST:LAST (several: A:B,C:D)");
  ev->add_option("--calibration", eo->calibration, "the model's training calibration, if it had one");
  ev->add_option("--pose", eo->pose, "reference pose columns, b (default) or true_b");
  ev->add_flag("--analytic", eo->analytic, "also the rod model's tip pose (model file's wire) as a baseline");
  ev->add_option("--gravity", eo->gravity_text,
                 "--analytic under its weight: gravity gx,gy,gz (m/s², base frame)");
  ev->add_option("--rho-a", eo->rho_a_text, "--analytic under its weight: line density (kg/m)");
  return [o, t, eo, ev]() -> int {
    const std::string name = ev->parsed() ? "ftwire learn eval-lambda: " : "ftwire learn train: ";
    if (!t->parsed() && !ev->parsed()) return 2;
#ifdef FTWIRE_HAVE_LEARNING
    try {
      return ev->parsed() ? eval_lambda(*eo) : train(*o);
    } catch (const BadInput& e) {
      std::cerr << name << e.what() << "\n";
      return 2;
    }
#else
    std::cerr << name << "not available in this build (configured without LibTorch: FTWIRE_WITH_TORCH=OFF)\n";
    return 2;
#endif
  };
}

}  // namespace

FTWIRE_COMMAND("learn", setup_learn);

}  // namespace ftwire::cli
