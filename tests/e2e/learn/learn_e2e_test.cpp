/// `ftwire learn train` → `ftwire estimate --backend learned` on the real recording (issue #15),
/// small and fast: an FC-NN trained for a few dozen epochs on samples 0–299.
/// 1. train's last stdout line has the issue's keys first, in order, and the file loads;
/// 2. estimate with the learned model: the JSON summary of every backend, and in-sample the model
///    is far better than the mean shape would be (a learned model, not noise);
/// 3. the calibration recorded in the model is enforced; bad model files, --model lambda,
///    options of the analytic backends: one line on stderr, exit 2.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/cli_run.hpp"

namespace {
using namespace std::chrono_literals;
namespace t = ftwire::test;

const std::string kData = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
const std::vector<std::string> kWire{"--c", "0.042,0.055,0.055", "--length", "0.82"};

using t::CliRun;
using t::last_json;
using t::one_line;
using t::run_cli;
using t::with;

class LearnE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kData)) GTEST_SKIP() << "no shared data at " << kData;
    dir_ = t::temp_dir("e2e_learn");
  }
  std::string dir_;
};

TEST_F(LearnE2e, TrainEstimateAndRefusals) {
  const std::string model = dir_ + "/fcnn.pt";
  const CliRun tr = run_cli(with({"learn", "train", "--model", "fcnn", "--from", kData, "--range", "0:299",
                                  "--epochs", "60", "--seed", "3", "--out", model},
                                 kWire));
  ASSERT_EQ(tr.rc, 0) << tr.err;
  const auto j = last_json(tr.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  ASSERT_GE(keys.size(), 5U);
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 5),
            (std::vector<std::string>{"model", "samples", "epochs", "seconds", "val_median_mm"}));
  EXPECT_EQ(j["model"], "fcnn");
  EXPECT_EQ(j["samples"], 300);
  EXPECT_EQ(j["val_samples"], 45);  // the last 15 %: samples 255–299
  EXPECT_LE(j["epochs"].get<int>(), 60);
  EXPECT_GT(j["val_median_mm"].get<double>(), 0.0);

  // In sample, the learned shape is far better than the raw-wrench analytic estimate (> 100 mm
  // median: README) and than a mean shape (the wire moves by decimetres in this recording).
  const CliRun e =
      run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", model, "--range", "0:254"});
  ASSERT_EQ(e.rc, 0) << e.err;
  const auto s = last_json(e.out);
  keys.clear();
  for (const auto& [k, v] : s.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"samples", "failed", "median_mm", "mean_mm", "p90_mm", "max_mm",
                                            "seconds"}));
  EXPECT_EQ(s["samples"], 255);
  EXPECT_EQ(s["failed"], 0);
  EXPECT_LT(s["median_mm"].get<double>(), 30.0);
  EXPECT_NE(e.err.find("learned-fcnn"), std::string::npos) << e.err;

  // The null model on the same samples, the mean of the training curves (0–299): the learned
  // model is well below it. With one sample as its own mean, the error is that sample's curve-fit
  // residual, a few mm: the mean is of the rows asked for.
  const CliRun m = run_cli(with({"estimate", "--from", kData, "--backend", "mean", "--mean-of", kData,
                                 "--mean-range", "0:299", "--range", "0:254"},
                                kWire));
  ASSERT_EQ(m.rc, 0) << m.err;
  const double mean_mm = last_json(m.out)["median_mm"].get<double>();
  EXPECT_NE(m.err.find("model mean"), std::string::npos) << m.err;
  EXPECT_LT(s["median_mm"].get<double>(), 0.5 * mean_mm) << "not well below the mean shape";
  const CliRun own = run_cli(with({"estimate", "--from", kData, "--backend", "mean", "--mean-of", kData,
                                   "--mean-range", "40:40", "--range", "40:40"},
                                  kWire));
  ASSERT_EQ(own.rc, 0) << own.err;
  const double own_mm = last_json(own.out)["median_mm"].get<double>();
  EXPECT_LT(own_mm, 5.0);
  EXPECT_LT(own_mm, 0.2 * mean_mm);
  std::printf("in sample: fcnn %.1f mm, mean shape %.1f mm; sample 40 against its own curve %.2f mm\n",
              s["median_mm"].get<double>(), mean_mm, own_mm);

  // The same seed gives the same model (one thread): the same estimate.
  const std::string again = dir_ + "/again.pt";
  ASSERT_EQ(run_cli(with({"learn", "train", "--model", "fcnn", "--from", kData, "--range", "0:299",
                          "--epochs", "60", "--seed", "3", "--out", again},
                         kWire))
                .rc,
            0);
  const CliRun e2 =
      run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", again, "--range", "0:254"});
  ASSERT_EQ(e2.rc, 0) << e2.err;
  EXPECT_EQ(last_json(e2.out)["median_mm"], s["median_mm"]);

  // Refusals: one line, exit 2.
  auto refused = [](const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  };
  const std::string cal = dir_ + "/cal.json";
  {
    // Any calibration file: the model was trained on the raw wrench.
    std::ofstream(cal) << R"({"format":"ftwire-calibration","version":1,"type":"linear",)"
                          R"("gain":[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],)"
                          R"([0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]],"offset":[0,0,0,0,0,0]})";
  }
  refused(
      run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", model, "--calibration", cal}),
      "uncalibrated");
  refused(run_cli(with({"estimate", "--from", kData, "--backend", "learned", "--model", model}, kWire)),
          "carries its wire");
  const std::string bad = dir_ + "/bad.pt";
  std::ofstream(bad) << "not a model\n";
  refused(run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", bad}),
          "not a LibTorch archive");
  refused(run_cli({"estimate", "--from", kData, "--backend", "learned"}), "--model FILE");
  refused(run_cli(with({"estimate", "--from", kData, "--backend", "mean"}, kWire)), "--mean-of CSV");
  refused(run_cli(with({"estimate", "--from", kData, "--backend", "analytic", "--mean-of", kData}, kWire)),
          "are for --backend mean");
  refused(run_cli(with({"estimate", "--from", kData, "--backend", "mean", "--mean-of", kData, "--mean-range",
                        "5000:6000"},
                       kWire)),
          "no sample with finite curve points");
  refused(run_cli(with({"estimate", "--from", kData, "--backend", "mean", "--mean-of", bad}, kWire)),
          "--mean-of");
  refused(run_cli(with({"learn", "train", "--model", "lambda", "--from", kData, "--out", bad}, kWire)),
          "lambda");
  refused(run_cli(with({"learn", "train", "--model", "resnet", "--from", kData, "--out", bad}, kWire)),
          "unknown kind");
  refused(
      run_cli(with({"learn", "train", "--model", "fcnn", "--from", kData, "--out", bad, "--val-block", "0.9"},
                   kWire)),
      "--val-block");
  refused(run_cli(with(
              {"learn", "train", "--model", "fcnn", "--from", kData, "--out", bad, "--physics", "loaded"},
              kWire)),
          "--gravity");
}

// A hybrid on the calibrated wrench: trained, its model records the calibration, and estimate
// refuses a run without it.
TEST_F(LearnE2e, HybridRecordsItsCalibration) {
  const std::string cal = dir_ + "/cal.json";
  std::ofstream(cal) << R"({"format":"ftwire-calibration","version":1,"type":"linear",)"
                        R"("gain":[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],)"
                        R"([0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]],"offset":[0,0,0,0,0,0]})";
  const std::string model = dir_ + "/hybrid.pt";
  const CliRun tr = run_cli(with({"learn", "train", "--model", "hybrid", "--from", kData, "--range", "0:99",
                                  "--epochs", "5", "--calibration", cal, "--out", model},
                                 kWire));
  ASSERT_EQ(tr.rc, 0) << tr.err;
  EXPECT_EQ(last_json(tr.out)["model"], "hybrid");
  const CliRun ok = run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", model,
                             "--calibration", cal, "--range", "0:20"});
  ASSERT_EQ(ok.rc, 0) << ok.err;
  EXPECT_EQ(last_json(ok.out)["samples"], 21);
  const CliRun missing = run_cli({"estimate", "--from", kData, "--backend", "learned", "--model", model});
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("pass --calibration"), std::string::npos) << missing.err;
  // Another calibration file (other content) is refused.
  const std::string other = dir_ + "/other.json";
  std::ofstream(other) << R"({"format":"ftwire-calibration","version":1,"type":"linear",)"
                          R"("gain":[[2,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],)"
                          R"([0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]],"offset":[0,0,0,0,0,0]})";
  const CliRun wrong = run_cli(
      {"estimate", "--from", kData, "--backend", "learned", "--model", model, "--calibration", other});
  EXPECT_EQ(wrong.rc, 2);
  EXPECT_NE(wrong.err.find("differs"), std::string::npos) << wrong.err;
}

}  // namespace
