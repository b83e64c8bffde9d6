/// CSV reader/writer and state persistence.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ftwire/identification/csv.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/identification/persistence.hpp"
#include "synthetic.hpp"

namespace ftwire::identification {
namespace {

namespace syn = testing;

std::string header() { return std::string(kCsvHeader) + "\n"; }
const char* kRow = "0.1,0.01,0.02,0.03,0.1,0.2,0.3,0.5,0.1,0.2,0,0,0.6,0.8\n";

CsvReadResult parse(const std::string& text) {
  std::istringstream in(text);
  return read_samples_csv(in, "rec.csv");
}

TEST(Csv, ParsesAValidFile) {
  const CsvReadResult r = parse(header() + kRow + "\r\n# comment\n" + "0.2,0,0,0,0,0,0,1,2,3,0,0,0,1\r\n");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.samples.size(), 2u);
  const Sample& s = r.samples[0];
  EXPECT_DOUBLE_EQ(s.t, 0.1);
  EXPECT_DOUBLE_EQ(s.a[0], 0.01);
  EXPECT_DOUBLE_EQ(s.a[5], 0.3);
  EXPECT_DOUBLE_EQ(s.b.translation().x(), 0.5);
  // q = (0, 0, 0.6, 0.8): rotation about z by 2·atan2(0.6, 0.8).
  const double ang = 2.0 * std::atan2(0.6, 0.8);
  EXPECT_NEAR(s.b.linear()(0, 0), std::cos(ang), 1e-15);
  EXPECT_NEAR(s.b.linear()(1, 0), std::sin(ang), 1e-15);
  EXPECT_FALSE(validate(s).has_value());
}

struct BadCase {
  std::string text;
  std::string where;  ///< expected "rec.csv:<line>:"
  std::string what;   ///< expected fragment of the reason
};

TEST(Csv, MalformedInputGivesLineNumberedErrors) {
  const std::vector<BadCase> cases = {
      {"", "rec.csv:1:", "empty input"},
      {"t,tau_x\n" + std::string(kRow), "rec.csv:1:", "expected header"},
      {header() + kRow + "0.2,1,2\n", "rec.csv:3:", "expected 14 fields, got 3"},
      {header() + "0.1,0.01,abc,0.03,0.1,0.2,0.3,0.5,0.1,0.2,0,0,0.6,0.8\n",
       "rec.csv:2:", "'tau_y': not a number"},
      {header() + "0.1,0.01,0.02,0.03,0.1,0.2,nan,0.5,0.1,0.2,0,0,0.6,0.8\n", "rec.csv:2:", "'f_z'"},
      {header() + "0.1,0.01,0.02,0.03,0.1,0.2,0.3,0.5,0.1,0.2,0,0,0.6,0.9\n", "rec.csv:2:", "norm"},
      {header() + "0.1,0.01,0.02,0.03,0.1,0.2,0.3,0.5,0.1,,0,0,0.6,0.8\n", "rec.csv:2:", "'b_pz'"},
      {header() + kRow + "\n" + "0.05,0,0,0,0,0,0,1,2,3,0,0,0,1\n", "rec.csv:4:", "time goes backwards"},
      {header(), "rec.csv:2:", "no samples"},
  };
  for (const auto& c : cases) {
    const CsvReadResult r = parse(c.text);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_TRUE(r.samples.empty());
    EXPECT_EQ(r.error.rfind(c.where, 0), 0u) << r.error;
    EXPECT_NE(r.error.find(c.what), std::string::npos) << r.error;
  }
  const CsvReadResult missing = read_samples_csv_file("/nonexistent/rec.csv");
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.error.find("cannot open"), std::string::npos);
}

TEST(Csv, WriteReadRoundTrip) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto t = syn::make_trajectory(truth, 4, 6, syn::default_noise());
  std::ostringstream out;
  write_samples_csv(out, t.noisy);
  const CsvReadResult r = parse(out.str());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.samples.size(), t.noisy.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    EXPECT_EQ(r.samples[i].t, t.noisy[i].t);
    EXPECT_EQ(r.samples[i].a, t.noisy[i].a);  // round-trip precision
    EXPECT_LT((r.samples[i].b.matrix() - t.noisy[i].b.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Persistence, SaveLoadContinuesBitForBit) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto t = syn::make_trajectory(truth, 5, 13, syn::default_noise());
  EstimatorConfig cfg;
  cfg.seed = 3;
  cfg.round = true;
  cfg.pso.iterations_per_update = 3;
  Estimator a(cfg);
  for (int i = 0; i < 4; ++i) a.add_sample(t.noisy[static_cast<std::size_t>(i)]);
  a.update();
  const auto file = std::filesystem::temp_directory_path() / "ftwire_identification_state_test.json";
  ASSERT_FALSE(save_state(a, file).has_value());
  LoadResult loaded = load_state(file);
  ASSERT_TRUE(loaded.estimator.has_value()) << loaded.error;
  Estimator& b = *loaded.estimator;
  EXPECT_EQ(b.estimate().c, a.estimate().c);
  EXPECT_EQ(b.estimate().L, a.estimate().L);
  EXPECT_EQ(b.estimate().status, a.estimate().status);
  EXPECT_EQ(b.config().round, true);
  EXPECT_EQ(b.samples().size(), 4u);
  // Continue both with the same new sample: identical results (state fully restored).
  a.add_sample(t.noisy[4]);
  b.add_sample(t.noisy[4]);
  const Estimate ea = a.update();
  const Estimate eb = b.update();
  EXPECT_EQ(ea.c, eb.c);
  EXPECT_EQ(ea.L, eb.L);
  EXPECT_EQ(ea.sigma_c, eb.sigma_c);
  EXPECT_EQ(ea.converged, eb.converged);
  EXPECT_EQ(ea.update, eb.update);
  std::filesystem::remove(file);
}

TEST(Persistence, BadFilesAreRefusedWithAReason) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto file = dir / "ftwire_identification_bad_state.json";
  for (const std::string& text :
       {std::string("not json"), std::string("{\"format\":\"other\"}"),
        std::string("{\"format\":\"ftwire-identification-state\",\"version\":99}")}) {
    std::ofstream(file) << text;
    const LoadResult r = load_state(file);
    EXPECT_FALSE(r.estimator.has_value());
    EXPECT_EQ(r.error.rfind(file.string() + ": ", 0), 0u) << r.error;
  }
  std::filesystem::remove(file);
  EXPECT_FALSE(load_state(dir / "does_not_exist.json").estimator.has_value());
}

TEST(Persistence, ConfigJsonRoundTripAndPartialInput) {
  EstimatorConfig c;
  c.cost.kind = CostKind::kDifferential;
  c.cost.jacobian_point = JacobianPoint::kStart;
  c.bounds.L_max = 1.1;
  c.pso.particles = 12;
  c.seed = 123456789012345ULL;
  const EstimatorConfig back = config_from_json_text(config_to_json_text(c));
  EXPECT_EQ(back.cost.kind, CostKind::kDifferential);
  EXPECT_EQ(back.cost.jacobian_point, JacobianPoint::kStart);
  EXPECT_EQ(back.bounds.L_max, 1.1);
  EXPECT_EQ(back.pso.particles, 12);
  EXPECT_EQ(back.seed, c.seed);
  const EstimatorConfig partial = config_from_json_text(R"({"round": true, "bounds": {"L_min": 0.5}})");
  EXPECT_TRUE(partial.round);
  EXPECT_EQ(partial.bounds.L_min, 0.5);
  EXPECT_EQ(partial.bounds.L_max, EstimatorConfig{}.bounds.L_max);
  EXPECT_THROW(config_from_json_text(R"({"cost": {"kind": "magic"}})"), std::runtime_error);
}

}  // namespace
}  // namespace ftwire::identification
