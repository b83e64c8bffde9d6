// Calibration: linear fit against synthetic data with known gain/offset, degenerate data,
// file round trip, loader registry, and the procedure (pairs from markers) with a stub model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/calibration_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sensing/rod_model_wrench.hpp"

namespace ftwire::sensing {
namespace {

std::filesystem::path temp_dir() {
  const auto d =
      std::filesystem::temp_directory_path() / ("ftwire_sensing_cal_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

struct Synthetic {
  Mat6 G;
  Vec6 o;
  std::vector<CalibrationPair> pairs;
};

// raw: torques ~0.1 N·m, forces ~1 N; model = G raw + o + N(0, σ²).
Synthetic make_synthetic(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Synthetic s;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) s.G(r, c) = (r == c ? 1.0 : 0.0) + 0.1 * nd(rng);
  for (int i = 0; i < 6; ++i) s.o(i) = (i < 3 ? 0.02 : 0.3) * nd(rng);
  for (std::size_t k = 0; k < n; ++k) {
    Vec6 raw;
    for (int i = 0; i < 6; ++i) raw(i) = (i < 3 ? 0.1 : 1.0) * nd(rng);
    Vec6 noise;
    for (int i = 0; i < 6; ++i) noise(i) = sigma * nd(rng);
    s.pairs.push_back({raw, s.G * raw + s.o + noise});
  }
  return s;
}

TEST(CalibrationFit, RecoversKnownGainAndOffsetWithinStatisticalTolerance) {
  const double sigma = 0.01;
  const Synthetic s = make_synthetic(2000, sigma, 42);
  const auto r = fit_linear_calibration(s.pairs);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.samples, 2000u);
  // Covariance of the least-squares estimate of each row: σ² (XᵀX)⁻¹, X = [raw 1].
  Eigen::MatrixXd X(2000, 7);
  for (int k = 0; k < 2000; ++k) {
    X.block<1, 6>(k, 0) = s.pairs[static_cast<std::size_t>(k)].raw.transpose();
    X(k, 6) = 1.0;
  }
  const Eigen::MatrixXd cov = sigma * sigma * (X.transpose() * X).inverse();
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double sd = std::sqrt(cov(j, j));
      EXPECT_LT(std::abs(r.calibration.gain()(i, j) - s.G(i, j)), 5.0 * sd) << i << "," << j;
    }
    EXPECT_LT(std::abs(r.calibration.offset()(i) - s.o(i)), 5.0 * std::sqrt(cov(6, 6))) << i;
    // Residual RMS ≈ σ·sqrt((N−7)/N).
    EXPECT_NEAR(r.residual_rms(i), sigma, 0.1 * sigma) << i;
    EXPECT_GT(r.uncalibrated_rms(i), 5.0 * sigma);
  }
  EXPECT_EQ(r.calibration.residual_rms, r.residual_rms);
  EXPECT_LT(r.condition, 100.0);
}

TEST(CalibrationFit, NoiseFreeIsExact) {
  const Synthetic s = make_synthetic(7, 0.0, 5);  // exactly determined
  const auto r = fit_linear_calibration(s.pairs);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((r.calibration.gain() - s.G).norm(), 1e-9);
  EXPECT_LT((r.calibration.offset() - s.o).norm(), 1e-9);
}

TEST(CalibrationFit, RefusesDegenerateData) {
  Synthetic s = make_synthetic(6, 0.0, 1);
  auto r = fit_linear_calibration(s.pairs);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("need at least 7"), std::string::npos) << r.error;

  s = make_synthetic(100, 0.01, 2);
  for (auto& p : s.pairs) p.raw(5) = 0.0;  // f_z never excited
  r = fit_linear_calibration(s.pairs);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("rank deficient"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("f_z"), std::string::npos) << r.error;

  s = make_synthetic(100, 0.01, 3);
  for (auto& p : s.pairs) p.raw(1) = 2.0 * p.raw(0);  // collinear axes
  r = fit_linear_calibration(s.pairs);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("rank deficient"), std::string::npos) << r.error;

  s = make_synthetic(100, 0.01, 4);
  s.pairs[17].model(2) = std::nan("");
  r = fit_linear_calibration(s.pairs);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("pair 17"), std::string::npos) << r.error;
}

// ---------------------------------------------------------------- quadratic
TEST(QuadraticCalibrationFit, MonomialsAreTheProductsInTheDocumentedOrder) {
  const Vec6 w = (Vec6() << 1, 2, 3, 4, 5, 6).finished();
  const Monomials m = quadratic_monomials(w);
  EXPECT_EQ(m(0), 1.0);    // (0,0)
  EXPECT_EQ(m(5), 6.0);    // (0,5)
  EXPECT_EQ(m(6), 4.0);    // (1,1)
  EXPECT_EQ(m(11), 9.0);   // (2,2)
  EXPECT_EQ(m(20), 36.0);  // (5,5)
  EXPECT_DOUBLE_EQ(m.sum(), 0.5 * (w.sum() * w.sum() + w.squaredNorm()));
}

TEST(QuadraticCalibrationFit, NoiseFreeQuadraticMapIsRecoveredExactly) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  const Synthetic lin = make_synthetic(200, 0.0, 11);
  QuadraticCalibration::Quadratic Q;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 21; ++c) Q(r, c) = 0.05 * nd(rng);
  std::vector<CalibrationPair> pairs = lin.pairs;
  for (auto& p : pairs) p.model += Q * quadratic_monomials(p.raw);
  const auto r = fit_quadratic_calibration(pairs);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((r.calibration.gain() - lin.G).norm(), 1e-9);
  EXPECT_LT((r.calibration.quadratic() - Q).norm(), 1e-8);
  EXPECT_LT((r.calibration.offset() - lin.o).norm(), 1e-9);
  EXPECT_LT(r.residual_rms.maxCoeff(), 1e-10);
  // The linear fit cannot absorb it.
  EXPECT_GT(fit_linear_calibration(pairs).residual_rms.maxCoeff(), 1e-3);
  // Too few pairs for 28 unknowns per axis.
  const std::vector<CalibrationPair> few(pairs.begin(), pairs.begin() + 27);
  const auto f = fit_quadratic_calibration(few);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.error.find("need at least 28"), std::string::npos) << f.error;
}

// The simulator's gauge model: x_i + κ_i·x_i² in the sensor frame (sensor z along the wire, 0.11 m
// from the wire frame, the gripper's weight on top), read back through the linear chain the
// pipeline applies. The inverse of that map is quadratic to second order in κ: a quadratic
// calibration leaves O(κ²), a linear one O(κ).
TEST(QuadraticCalibrationFit, AbsorbsTheGaugeNonLinearityALinearCalibrationCannot) {
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  const Vec6 kappa = (Vec6() << 2e-2, 2e-2, 2e-2, 2e-3, 2e-3, 2e-3).finished();
  const geometry::Mat3 R = (geometry::Mat3() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished();  // wire x = sensor z
  const Vec3 p(0.0, 0.0, 0.11);
  const Vec3 fg(0.5, -2.0, -2.5);  // gripper weight in the sensor frame, N
  const Vec3 cog(0.0, 0.0, 0.06);
  const auto to_sensor = [&](const Vec6& a) {  // wire-frame wrench → sensor-frame reading
    Vec6 x;
    const Vec3 f = R * a.tail<3>();
    x.head<3>() = R * a.head<3>() + p.cross(f) + cog.cross(fg);
    x.tail<3>() = f + fg;
    return x;
  };
  const auto to_wire = [&](const Vec6& x) {  // the pipeline's linear chain: minus the weight, frame
    Vec6 a;
    const Vec3 f = x.tail<3>() - fg;
    a.tail<3>() = R.transpose() * f;
    a.head<3>() = R.transpose() * (x.head<3>() - cog.cross(fg) - p.cross(f));
    return a;
  };
  std::vector<CalibrationPair> pairs;
  for (int k = 0; k < 400; ++k) {
    Vec6 a;
    for (int i = 0; i < 6; ++i) a(i) = (i < 3 ? 0.2 : 3.0) * nd(rng);
    Vec6 x = to_sensor(a);
    x += kappa.cwiseProduct(x.cwiseAbs2());
    pairs.push_back({to_wire(x), a});
  }
  ASSERT_LT((to_wire(to_sensor(pairs[0].model)) - pairs[0].model).norm(), 1e-12);
  const auto lin = fit_linear_calibration(pairs);
  const auto quad = fit_quadratic_calibration(pairs);
  ASSERT_TRUE(lin.ok && quad.ok) << lin.error << quad.error;
  std::printf("[ measured ] residual rms, force axes (N): linear %.4f %.4f %.4f, quadratic %.5f %.5f %.5f\n",
              lin.residual_rms(3), lin.residual_rms(4), lin.residual_rms(5), quad.residual_rms(3),
              quad.residual_rms(4), quad.residual_rms(5));
  for (int i = 0; i < 6; ++i) EXPECT_LT(quad.residual_rms(i), 0.1 * lin.residual_rms(i)) << "axis " << i;
}

TEST(CalibrationFile, QuadraticRoundTripAndItsKeyIsChecked) {
  const Synthetic s = make_synthetic(200, 0.01, 9);
  const auto r = fit_quadratic_calibration(s.pairs);
  ASSERT_TRUE(r.ok) << r.error;
  const auto path = (temp_dir() / "quad.json").string();
  ASSERT_EQ(save_calibration(r.calibration, path), std::nullopt);
  std::string err;
  const auto cal = load_calibration(path, err);
  ASSERT_NE(cal, nullptr) << err;
  EXPECT_EQ(cal->type(), "quadratic");
  const auto* q = dynamic_cast<const QuadraticCalibration*>(cal.get());
  ASSERT_NE(q, nullptr);
  EXPECT_LT((q->quadratic() - r.calibration.quadratic()).norm(), 1e-12);
  EXPECT_EQ(q->samples, 200u);
  const Vec6 w = (Vec6() << 0.1, -0.2, 0.05, 1.0, -2.0, 0.5).finished();
  EXPECT_LT((cal->apply(w) - r.calibration.apply(w)).norm(), 1e-12);
  EXPECT_TRUE(cal->apply(Vec6::Constant(NAN)).array().isNaN().all()) << "non-finite in, non-finite out";
  // The same file without its quadratic rows is refused, naming the key.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("\"quadratic\":");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "\"quadratik\":");
  std::ofstream((temp_dir() / "noquad.json").string()) << text;
  EXPECT_EQ(load_calibration((temp_dir() / "noquad.json").string(), err), nullptr);
  EXPECT_NE(err.find("'quadratic'"), std::string::npos) << err;
}

TEST(CalibrationFile, RoundTrip) {
  const Synthetic s = make_synthetic(500, 0.01, 9);
  const auto r = fit_linear_calibration(s.pairs);
  ASSERT_TRUE(r.ok);
  const auto path = (temp_dir() / "cal.json").string();
  ASSERT_EQ(save_calibration(r.calibration, path), std::nullopt);
  std::string err;
  const auto cal = load_calibration(path, err);
  ASSERT_NE(cal, nullptr) << err;
  EXPECT_EQ(cal->type(), "linear");
  const auto* lin = dynamic_cast<const LinearCalibration*>(cal.get());
  ASSERT_NE(lin, nullptr);
  EXPECT_LT((lin->gain() - r.calibration.gain()).norm(), 1e-12);
  EXPECT_LT((lin->offset() - r.calibration.offset()).norm(), 1e-12);
  EXPECT_EQ(lin->samples, 500u);
  const Vec6 w = Vec6::Constant(0.3);
  EXPECT_LT((cal->apply(w) - r.calibration.apply(w)).norm(), 1e-12);
}

TEST(CalibrationFile, ErrorsNameFileAndKey) {
  const auto dir = temp_dir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  std::string err;
  EXPECT_EQ(load_calibration((dir / "nope.json").string(), err), nullptr);
  EXPECT_NE(err.find("nope.json"), std::string::npos);
  EXPECT_EQ(load_calibration(write("bad.json", "{not json"), err), nullptr);
  EXPECT_NE(err.find("not a JSON object"), std::string::npos) << err;
  EXPECT_EQ(load_calibration(write("fmt.json", R"({"format":"x"})"), err), nullptr);
  EXPECT_NE(err.find("'format'"), std::string::npos) << err;
  const std::string head = R"({"format":"ftwire-calibration","version":1,"type":"linear",)";
  EXPECT_EQ(load_calibration(write("nogain.json", head + R"("offset":[0,0,0,0,0,0]})"), err), nullptr);
  EXPECT_NE(err.find("'gain'"), std::string::npos) << err;
  const std::string eye =
      R"("gain":[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]],)";
  EXPECT_EQ(load_calibration(write("off.json", head + eye + R"("offset":[0,0,0]})"), err), nullptr);
  EXPECT_NE(err.find("'offset'"), std::string::npos) << err;
  EXPECT_EQ(
      load_calibration(
          write(
              "row.json",
              head +
                  R"("gain":[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,"x",0,0,1]],"offset":[0,0,0,0,0,0]})"),
          err),
      nullptr);
  EXPECT_NE(err.find("'gain[5]'"), std::string::npos) << err;
  ASSERT_NE(load_calibration(write("ok.json", head + eye + R"("offset":[0,0,0,0,0,1]})"), err), nullptr)
      << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
}

// A stand-in for the learned model: proves a non-linear type plugs in by name.
class ScaledCalibration final : public Calibration {
 public:
  explicit ScaledCalibration(double k) : k_(k) {}
  [[nodiscard]] Vec6 apply(const Vec6& w) const override { return k_ * w.array().cube().matrix(); }
  [[nodiscard]] std::string type() const override { return "learned"; }

 private:
  double k_;
};

TEST(CalibrationFile, RegisteredLoaderPlugsIn) {
  const auto path = (temp_dir() / "learned.json").string();
  std::ofstream(path) << R"({"format":"ftwire-calibration","version":1,"type":"learned","model":"m.pt"})";
  std::string err;
  EXPECT_EQ(load_calibration(path, err), nullptr);
  EXPECT_NE(err.find("no loader registered for type 'learned'"), std::string::npos) << err;
  register_calibration_loader("learned", [](const std::string&, const std::string& text, std::string& e) {
    if (text.find("m.pt") == std::string::npos) {
      e = "no model";
      return std::unique_ptr<Calibration>();
    }
    return std::unique_ptr<Calibration>(std::make_unique<ScaledCalibration>(2.0));
  });
  const auto cal = load_calibration(path, err);
  ASSERT_NE(cal, nullptr) << err;
  EXPECT_EQ(cal->type(), "learned");
  EXPECT_DOUBLE_EQ(cal->apply(Vec6::Constant(2.0))(0), 16.0);
}

// ---------------------------------------------------------------- procedure
TEST(CalibrationProcedure, PairsFromMarkersThenFit) {
  // Stub "shape fit": the markers encode the model wrench directly (m0 = τ, m1 = f).
  const ModelWrenchFn stub = [](const std::vector<Vec3>& m, const std::optional<Vec6>& seed) {
    ModelFit f;
    if (!seed) {
      f.error = "needs a seed";
      return f;
    }
    f.ok = true;
    f.a << m[0], m[1];
    f.rms_m = m.size() > 4 ? m[4].x() : 0.001;  // m4.x: "fit quality"
    return f;
  };
  const Synthetic s = make_synthetic(300, 0.0, 21);
  std::vector<CalibrationRecord> recs;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    CalibrationRecord r;
    r.index = static_cast<std::int64_t>(k);
    r.raw = s.pairs[k].raw;
    r.markers = {s.pairs[k].model.head<3>(), s.pairs[k].model.tail<3>(), Vec3::Zero(), Vec3::Zero(),
                 Vec3(0.001, 0, 0)};
    recs.push_back(r);
  }
  recs[3].markers[4].x() = 0.05;                      // poor fit (local minimum) → rejected
  recs[5].raw(0) = std::nan("");                      // broken sensor sample → rejected
  recs[8].markers[2] = Vec3::Constant(std::nan(""));  // one marker lost → kept (4 left)
  recs[9].markers.resize(3);                          // too few markers → rejected
  const auto built = build_calibration_pairs(recs, stub);
  EXPECT_EQ(built.rejected, 3u);
  ASSERT_EQ(built.reasons.size(), 3u);
  EXPECT_NE(built.reasons[0].find("record 3"), std::string::npos) << built.reasons[0];
  EXPECT_EQ(built.pairs.size(), 297u);
  const auto r = fit_linear_calibration(built.pairs);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((r.calibration.gain() - s.G).norm(), 1e-9);
  // Without a seed the stub fails every record: all rejected, reasons kept to max_reasons.
  PairBuildOptions no_seed;
  no_seed.seed = PairBuildOptions::Seed::kNone;
  const auto none = build_calibration_pairs(recs, stub, no_seed);
  EXPECT_EQ(none.pairs.size(), 0u);
  EXPECT_EQ(none.reasons.size(), no_seed.max_reasons);
  EXPECT_FALSE(fit_linear_calibration(none.pairs).ok);
}

TEST(CalibrationProcedure, ReadsRecordingCsv) {
  const auto path = (temp_dir() / "rec.csv").string();
  std::ofstream(path) << "sample,tau_x,tau_y,tau_z,f_x,f_y,f_z,m0_x,m0_y,m0_z,m1_x,m1_y,m1_z,p0_x\n"
                         "4,0.1,0.2,0.3,1,2,3,0,0,0,0.1,0.2,0.3,9\n"
                         "5,0.1,0.2,0.3,1,2,3.5,0,0,0,0.1,0.2,0.4,9\n";
  std::vector<CalibrationRecord> recs;
  ASSERT_EQ(read_calibration_csv(path, recs), std::nullopt);
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[1].index, 5);
  EXPECT_DOUBLE_EQ(recs[1].raw(5), 3.5);
  ASSERT_EQ(recs[1].markers.size(), 2u);
  EXPECT_DOUBLE_EQ(recs[1].markers[1].z(), 0.4);

  std::ofstream(path) << "tau_x,tau_y,tau_z,f_x,f_y,f_z,m0_x,m0_y,m0_z\n0,0,0,0,0,abc,0,0,0\n";
  auto err = read_calibration_csv(path, recs);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("line 2"), std::string::npos) << *err;
  EXPECT_NE(err->find("'f_z'"), std::string::npos) << *err;
  std::ofstream(path) << "tau_x,tau_y,f_x\n";
  err = read_calibration_csv(path, recs);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("tau_z"), std::string::npos) << *err;
}

TEST(CalibrationProcedure, ReadsSharedNitinolRecording) {
  const std::string path = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared data at " << path;
  std::vector<CalibrationRecord> recs;
  ASSERT_EQ(read_calibration_csv(path, recs), std::nullopt);
  EXPECT_EQ(recs.size(), 943u);
  EXPECT_EQ(recs.front().markers.size(), 11u);
  for (const auto& r : recs) ASSERT_TRUE(r.raw.allFinite());
}

// The real robot's recording (943 samples, Nitinol 2 mm, 0.82 m): with the shape fit's model
// wrench, the quadratic form predicts held-out samples better than the linear one on every force
// axis (5-fold cross-validation), so `ftwire calibrate --fit auto` keeps it.
TEST(CalibrationProcedure, OnTheRealRecordingTheQuadraticFormPredictsHeldOutSamplesBetter) {
  const std::string path = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared data at " << path;
  std::vector<CalibrationRecord> recs;
  ASSERT_EQ(read_calibration_csv(path, recs), std::nullopt);
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  rod::FitOptions fo;
  fo.ordered = true;  // the recording's markers are ordered from the base
  const auto pairs = build_calibration_pairs(recs, make_rod_model_wrench(p, fo));
  ASSERT_GT(pairs.pairs.size(), 900u);
  const auto cv = cross_validate_calibration(pairs.pairs);
  ASSERT_TRUE(cv.ok) << cv.error;
  std::printf(
      "[ measured ] real data, held-out force RMS (N): linear %.3f %.3f %.3f, quadratic %.3f %.3f %.3f\n",
      cv.linear_rms(3), cv.linear_rms(4), cv.linear_rms(5), cv.quadratic_rms(3), cv.quadratic_rms(4),
      cv.quadratic_rms(5));
  for (int i = 3; i < 6; ++i) EXPECT_LT(cv.quadratic_rms(i), cv.linear_rms(i)) << "axis " << i;
  EXPECT_TRUE(cv.prefer_quadratic());
  // Held-out RMS is never below the in-sample residual of the same form.
  const auto lin = fit_linear_calibration(pairs.pairs);
  ASSERT_TRUE(lin.ok);
  for (int i = 0; i < 6; ++i) EXPECT_GE(cv.linear_rms(i), lin.residual_rms(i)) << "axis " << i;
}

}  // namespace
}  // namespace ftwire::sensing
