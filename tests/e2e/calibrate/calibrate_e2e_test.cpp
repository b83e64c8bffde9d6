/// `ftwire calibrate` end to end, in-process simulator (no DDS).
///
/// 1. `ftwire calibrate --sim nitinol-3mm-820 --no-gravity` (gravity off: the model's own
///    assumption, so the rod fit gives the true wrench up to marker noise and what remains to
///    learn is the sensor) writes a calibration file. Its gain must match the simulator's true
///    sensor map: with h(a) the noise-free sensor (cross-talk, quadratic non-linearity, bias,
///    mounting) followed by the pipeline, the ideal calibration is G* = (∂h/∂a)⁻¹ at the data's
///    operating point (central finite differences of the simulator's own sensor model, not of
///    the fit). Compared in the normalised metric (τ̂ = τL/c2, f̂ = fL²/c2).
/// 2. The file, loaded through the sensing pipeline's YAML (`calibration: {type: file}`),
///    reduces the wrench error against the simulator's truth on fresh configurations (other
///    seed) compared with the same pipeline without calibration.
/// 3. Bad input: one line on stderr, exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/pipeline_config.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/recording.hpp"
#include "ftwire/test/child_process.hpp"

namespace {
using namespace std::chrono_literals;
using ftwire::geometry::Mat6;
using ftwire::geometry::Vec6;
namespace sensing = ftwire::sensing;
namespace sim = ftwire::sim;
namespace t = ftwire::test;

constexpr const char* kPreset = "nitinol-3mm-820";
constexpr int kSamples = 120;
constexpr std::uint64_t kSeed = 3;

struct CliRun {
  int rc = -1;
  std::string out;
  std::string err;
};

CliRun run_cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv{t::binary("ftwire"), "calibrate"};
  argv.insert(argv.end(), args.begin(), args.end());
  t::ChildProcess p(argv);
  CliRun r;
  const auto rc = p.wait(200s);
  r.rc = rc ? *rc : -1;
  if (!rc) p.terminate();
  r.out = p.stdout_text();
  r.err = p.stderr_text();
  return r;
}

/// Same world configuration as the CLI's --sim --no-gravity.
sim::WorldConfig world_config(std::uint64_t seed) {
  sim::WorldConfig wc = sim::WorldConfig::from_preset(kPreset);
  wc.seed = seed;
  wc.gravity.setZero();
  wc.sensor = wc.sensor.calibration();
  wc.sensor.drift_std.setZero();  // as the CLI without --drift
  wc.arm.max_linear_speed = 0.2;
  wc.arm.max_angular_speed = 1.5;
  return wc;
}

ftwire::rod::WireParams model() {
  const sim::Wire w = sim::preset(kPreset);
  ftwire::rod::WireParams p;
  p.c = w.c;
  p.L = w.L;
  p.radius = w.radius;
  return p;
}

/// Normalisation S: â = S a.
Mat6 scale(const ftwire::rod::WireParams& p) {
  Vec6 s;
  s << Vec6::Constant(1.0).head<3>() * p.L / p.c(1), Vec6::Constant(1.0).tail<3>() * p.L * p.L / p.c(1);
  return s.asDiagonal();
}

/// Columns true_tau_x … true_f_z of the CLI's --record CSV.
std::vector<Vec6> read_truth(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) header.push_back(c);
  }
  const auto first = std::find(header.begin(), header.end(), "true_tau_x");
  if (first == header.end()) return {};
  const auto col = static_cast<std::size_t>(first - header.begin());
  std::vector<Vec6> out;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (cells.size() < col + 6) return {};
    Vec6 a;
    for (int i = 0; i < 6; ++i) a(i) = std::stod(cells[col + static_cast<std::size_t>(i)]);
    out.push_back(a);
  }
  return out;
}

struct Affine {
  Mat6 G;
  Vec6 o;
};

/// Best affine calibration of the noise-free sensor map h over the true configurations `truth`:
/// a_k ≈ G h(a_k) + o in least squares of the normalised wrench.
Affine best_affine(const std::vector<Vec6>& truth, const std::function<Vec6(const Vec6&)>& h, const Mat6& S) {
  const auto n = static_cast<Eigen::Index>(truth.size());
  Eigen::MatrixXd X(n, 7), Y(n, 6);
  for (Eigen::Index k = 0; k < n; ++k) {
    X.block<1, 6>(k, 0) = (S * h(truth[static_cast<std::size_t>(k)])).transpose();
    X(k, 6) = 1.0;
    Y.row(k) = (S * truth[static_cast<std::size_t>(k)]).transpose();
  }
  const Eigen::MatrixXd B = X.colPivHouseholderQr().solve(Y);  // 7×6, normalised
  const Mat6 Si = S.inverse();
  return {Si * Mat6(B.topRows<6>().transpose()) * S, Si * B.row(6).transpose()};
}

std::string one_line(const std::string& s) {
  std::string r = s;
  while (!r.empty() && r.back() == '\n') r.pop_back();
  return r;
}

class CalibrateE2E : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = t::temp_dir("e2e-calibrate");
    cal_ = dir_ + "/calibration.json";
    csv_ = dir_ + "/recording.csv";
    run_ = new CliRun(run_cli({"--sim", kPreset, "--no-gravity", "--samples", std::to_string(kSamples),
                               "--seed", std::to_string(kSeed), "--out", cal_, "--record", csv_}));
  }
  static void TearDownTestSuite() { delete run_; }
  static inline std::string dir_, cal_, csv_;
  static inline CliRun* run_ = nullptr;
};

TEST_F(CalibrateE2E, RecoversTheSimulatorsSensorGain) {
  ASSERT_EQ(run_->rc, 0) << run_->err;
  const auto j = nlohmann::json::parse(run_->out);
  ASSERT_TRUE(j.at("ok").get<bool>()) << run_->out;
  EXPECT_GE(j.at("used").get<int>(), kSamples * 3 / 4) << run_->out;  // most fits accepted
  EXPECT_NE(run_->err.find("RMS after"), std::string::npos) << "human table on stderr";

  std::string error;
  auto cal = sensing::load_calibration(cal_, error);
  ASSERT_TRUE(cal) << error;
  const auto* lin = dynamic_cast<const sensing::LinearCalibration*>(cal.get());
  ASSERT_NE(lin, nullptr);

  // The recorded true wrenches (columns true_*) of the configurations the CLI visited.
  const std::vector<Vec6> truth = read_truth(csv_);
  ASSERT_EQ(truth.size(), static_cast<std::size_t>(kSamples));

  // True sensor map h (simulator's sensor without noise, then the pipeline) at those
  // configurations, and the best affine calibration for it: a_k ≈ G* h(a_k) + o* in least
  // squares (normalised). With the quadratic non-linearity h is not affine, so G* is the target
  // a noise-free fit would reach; it is also checked against (∂h/∂a)⁻¹ at the mean.
  const sim::WorldConfig wc = world_config(kSeed);
  const sensing::PipelineConfig pc = sim::pipeline_config_for(wc.sensor, wc.gravity);
  const auto R = wc.base_in_world.linear();
  const ftwire::geometry::Vec3 g = ftwire::rod::gravity_in_base(wc.base_in_world, wc.gravity);
  auto h = [&](const Vec6& a) { return sim::sensed_without_noise(wc.sensor, pc, R, g, a); };
  const auto p = model();
  const Mat6 S = scale(p);
  const Mat6 Si = S.inverse();
  Vec6 a_mean = Vec6::Zero();
  for (const auto& a : truth) a_mean += a / static_cast<double>(truth.size());
  const Affine best = best_affine(truth, h, S);
  const Mat6& G_star = best.G;
  Mat6 Dh;
  for (int k = 0; k < 6; ++k) {
    const double d = 1e-3 / S(k, k);
    Vec6 e = Vec6::Zero();
    e(k) = d;
    Dh.col(k) = (h(a_mean + e) - h(a_mean - e)) / (2.0 * d);
  }
  const Mat6 G_local = Dh.inverse();

  // Normalised gain errors Ĝ = S G S⁻¹ (dimensionless).
  const Mat6 err = S * (lin->gain() - G_star) * Si;
  const Mat6 err_identity = S * (Mat6::Identity() - G_star) * Si;
  const Mat6 err_local = S * (G_local - G_star) * Si;
  // Tolerance from the noise: force noise 0.05 N / sqrt(20 averaged) = 0.027 normalised per axis
  // against a spread of the normalised wrench of ~1–3 over 120 samples gives ~0.002–0.005 per
  // gain entry; 0.012 leaves room for the condition of the data (~6) on the worst entry.
  const double tol = 0.012;
  // The test means something: an identity calibration is far worse than the fitted one (the
  // identity's error depends on the configurations the walk visited, ~0.012–0.03 here).
  std::printf("[ measured ] normalised gain error: identity %.4f, fitted %.4f (tolerance %.3f)\n",
              err_identity.cwiseAbs().maxCoeff(), err.cwiseAbs().maxCoeff(), tol);
  EXPECT_GT(err_identity.cwiseAbs().maxCoeff(), 2.0 * err.cwiseAbs().maxCoeff()) << "G*:\n" << G_star;
  EXPECT_LT(err_local.cwiseAbs().maxCoeff(), 0.05) << "G* vs (dh/da)^-1:\n" << err_local;
  EXPECT_LT(err.cwiseAbs().maxCoeff(), tol) << "fitted\n"
                                            << lin->gain() << "\nG*\n"
                                            << G_star << "\nnormalised error\n"
                                            << err;
  // Offset: compared as the calibrated value at the mean configuration (G and o are correlated).
  const Vec6& o_star = best.o;
  const Vec6 at_mean = S * (lin->apply(h(a_mean)) - (G_star * h(a_mean) + o_star));
  EXPECT_LT(at_mean.cwiseAbs().maxCoeff(), 0.02) << at_mean.transpose();
}

TEST_F(CalibrateE2E, LoadedFileReducesTheWrenchErrorAgainstTruth) {
  ASSERT_EQ(run_->rc, 0) << run_->err;
  const auto p = model();
  const Mat6 S = scale(p);
  // The service's way: YAML pipeline section naming the file.
  sensing::PipelineConfig with_cal;
  const std::string yaml = "calibration: {type: file, file: " + cal_ + "}\n";
  ASSERT_FALSE(sensing::parse_pipeline_config_string(yaml, with_cal));
  const sim::WorldConfig wc = world_config(11);  // other configurations than the calibration's
  const sensing::PipelineConfig base = sim::pipeline_config_for(wc.sensor, wc.gravity);
  with_cal.frame = base.frame;
  with_cal.gravity = base.gravity;
  with_cal.tare = base.tare;
  with_cal.filter = base.filter;

  auto record = [&](const sensing::PipelineConfig& pc) {
    sim::World world(wc);
    sensing::Pipeline pipeline(pc);  // throws if the file does not load
    sim::SimRecordOptions o;
    o.samples = 20;
    o.average = 40;
    o.seed = 11;
    return sim::record_sim(world, pipeline, p, o);
  };
  const auto raw = record(base);
  const auto cal = record(with_cal);
  // The best a linear calibration can do on the sensor's quadratic non-linearity (G*, o* of the
  // first test, from the calibration run's true configurations).
  const auto R = wc.base_in_world.linear();
  const ftwire::geometry::Vec3 g = ftwire::rod::gravity_in_base(wc.base_in_world, wc.gravity);
  const Affine best = best_affine(
      read_truth(csv_), [&](const Vec6& a) { return sim::sensed_without_noise(wc.sensor, base, R, g, a); },
      S);
  ASSERT_TRUE(raw.ok) << raw.error;
  ASSERT_TRUE(cal.ok) << cal.error;
  ASSERT_EQ(raw.records.size(), cal.records.size());
  std::vector<double> e_raw, e_cal, e_star;
  for (std::size_t k = 0; k < raw.records.size(); ++k) {
    // Same seed, same deterministic world: the same configurations in both runs.
    ASSERT_NEAR((raw.records[k].truth_a - cal.records[k].truth_a).norm(), 0.0, 1e-12);
    e_raw.push_back((S * (raw.records[k].record.raw - raw.records[k].truth_a)).norm());
    e_cal.push_back((S * (cal.records[k].record.raw - cal.records[k].truth_a)).norm());
    e_star.push_back((S * (best.G * raw.records[k].record.raw + best.o - raw.records[k].truth_a)).norm());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double m_raw = median(e_raw), m_cal = median(e_cal), m_star = median(e_star);
  std::printf(
      "normalised wrench error vs truth, median over %zu configurations: uncalibrated %.4f, calibrated %.4f, "
      "best linear %.4f\n",
      e_raw.size(), m_raw, m_cal, m_star);
  // Uncalibrated: cross-talk (≤ 1 %), quadratic non-linearity, mounting → ~0.2 normalised. A
  // linear calibration removes the linear part only (the quadratic term's curvature stays:
  // m_star); the same seed gives both runs the same noise, so the file must come within 0.02 of
  // that optimum and clearly below the uncalibrated error.
  EXPECT_LT(m_cal, m_star + 0.02);
  EXPECT_LT(m_cal, 0.9 * m_raw);
  EXPECT_LT(m_star, 0.9 * m_raw);  // (the comparison means something)
}

TEST(CalibrateCli, BadInputIsOneLineAndExitCode2) {
  const std::string dir = t::temp_dir("e2e-calibrate-bad");
  const std::string bad_csv = dir + "/bad.csv";
  std::ofstream(bad_csv) << "sample,tau_x,tau_y\n0,1,2\n";
  const std::vector<std::vector<std::string>> cases = {
      {"--from", dir + "/missing.csv", "--model", kPreset, "--out", dir + "/c.json"},
      {"--from", bad_csv, "--model", kPreset, "--out", dir + "/c.json"},
      {"--sim", "no-such-wire", "--out", dir + "/c.json"},
      {"--sim", kPreset, "--samples", "abc", "--out", dir + "/c.json"},
      {"--sim", kPreset},
      {"--out", dir + "/c.json"},
      {"--from", bad_csv, "--out", dir + "/c.json"},
  };
  for (const auto& args : cases) {
    const CliRun r = run_cli(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.rc, 2) << joined << "\n" << r.err;
    const std::string line = one_line(r.err);
    EXPECT_FALSE(line.empty()) << joined;
    EXPECT_EQ(line.find('\n'), std::string::npos) << joined << ": " << r.err;
    EXPECT_EQ(line.rfind("ftwire calibrate: ", 0), 0U) << line;
  }
}

}  // namespace
