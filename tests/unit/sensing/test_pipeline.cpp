// Pipeline chaining, flag propagation, staleness heartbeat and the YAML loader.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sensing/pipeline_config.hpp"

namespace ftwire::sensing {
namespace {

WrenchSample sample(std::int64_t t_ns, const Vec6& w, std::uint64_t seq = 0, std::uint32_t flags = 0) {
  WrenchSample s;
  s.stamp_ns = t_ns;
  s.sequence = seq;
  s.wrench = w;
  s.flags = flags;
  return s;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(Pipeline, ChainsGravityTareFrameCalibration) {
  PipelineConfig c;
  c.gravity.enabled = true;
  c.gravity.mass_kg = 0.4;
  c.gravity.cog_m = Vec3(0.0, 0.01, 0.05);
  c.frame = FrameTransformConfig::reference_hardware();
  c.tare.samples = 5;
  c.calibration.source = CalibrationConfig::Source::kLinear;
  c.calibration.gain = Mat6::Identity() * 2.0;
  c.calibration.offset = Vec6::Constant(0.1);
  Pipeline p(c);

  const Vec6 bias = (Vec6() << 0.01, -0.02, 0.03, 0.5, -0.4, 0.3).finished();
  const Vec6 wire_ext_sensor = (Vec6() << 0.0, 0.0, 0.02, 0.3, 0.0, 1.0).finished();  // sensor frame
  const GravityCompensation g(c.gravity);
  const FrameTransform ft(c.frame);

  // No orientation yet: flagged, not compensated.
  auto out = p.process(sample(0, bias));
  EXPECT_TRUE(out.flags & kFlagNoOrientation);
  EXPECT_FALSE(is_valid(out.flags));

  const Mat3 R_world_wire = geometry::exp_so3(Vec3(0.3, -0.5, 0.2));
  ASSERT_TRUE(p.set_base_orientation(R_world_wire));
  EXPECT_FALSE(p.set_base_orientation(Mat3::Identity() * std::nan("")));
  const Mat3 R_world_sensor = R_world_wire * c.frame.R_wire_sensor;
  // Tare with only the gripper on the sensor: learns the bias, not the gripper's weight.
  p.request_tare();
  for (int k = 1; k <= 5; ++k) out = p.process(sample(k * kMs, bias + g.load(R_world_sensor), k));
  EXPECT_LT((p.tare().bias() - bias).norm(), 1e-12);
  // At another orientation, with the wire attached.
  const Mat3 R2 = geometry::exp_so3(Vec3(-1.0, 0.4, 2.0));
  ASSERT_TRUE(p.set_base_orientation(R2));
  out = p.process(sample(6 * kMs, bias + g.load(R2 * c.frame.R_wire_sensor) + wire_ext_sensor, 6));
  EXPECT_TRUE(is_valid(out.flags)) << flags_to_string(out.flags);
  const Vec6 expected = 2.0 * ft.apply(wire_ext_sensor) + Vec6::Constant(0.1);
  EXPECT_LT((out.wrench - expected).norm(), 1e-12);
  EXPECT_EQ(out.sequence, 6u);
  EXPECT_EQ(out.stamp_ns, 6 * kMs);
}

TEST(Pipeline, FlaggedSamplesPassWithFlagAndDoNotCorruptFilter) {
  PipelineConfig c;
  c.filter = {FilterType::kButterworth2, 10.0, 100.0};
  c.faults.saturation = Vec6::Constant(50.0);
  Pipeline p(c);
  const Vec6 level = Vec6::Constant(1.0);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(p.process(sample(k * 10 * kMs, level, k)).flags, 0u);
  // Driver flags are preserved.
  auto out = p.process(sample(200 * kMs, level, 20, kFlagGap | kFlagMalformed));
  EXPECT_EQ(out.flags, kFlagGap | kFlagMalformed);
  // Spike: published, flagged, with its own (unfiltered) value.
  Vec6 spike = level;
  spike(3) = 30.0;
  out = p.process(sample(210 * kMs, spike, 21));
  EXPECT_TRUE(out.flags & kFlagSpike);
  EXPECT_DOUBLE_EQ(out.wrench(3), 30.0);
  // NaN: published with the flag.
  Vec6 bad = level;
  bad(0) = std::nan("");
  out = p.process(sample(220 * kMs, bad, 22));
  EXPECT_TRUE(out.flags & kFlagNonFinite);
  // Saturation: flagged with its axis.
  Vec6 sat = level;
  sat(5) = 60.0;
  out = p.process(sample(230 * kMs, sat, 23));
  EXPECT_TRUE(out.flags & kFlagSaturated);
  EXPECT_EQ(out.saturated_axes, 1 << 5);
  // The filter never saw them: the next good sample is still exactly the level.
  out = p.process(sample(240 * kMs, level, 24));
  EXPECT_EQ(out.flags, 0u);
  EXPECT_LT((out.wrench - level).norm(), 1e-12);
}

TEST(Pipeline, StaleHeartbeatOncePerTimeout) {
  PipelineConfig c;
  c.faults.stale_timeout_s = 0.1;
  Pipeline p(c);
  p.start_clock(0);
  EXPECT_FALSE(p.check_stale(50 * kMs));
  auto hb = p.check_stale(150 * kMs);  // never received anything
  ASSERT_TRUE(hb);
  EXPECT_TRUE(hb->flags & kFlagStale);
  EXPECT_TRUE(hb->flags & kFlagNonFinite);
  p.process(sample(200 * kMs, Vec6::Constant(2.0), 7));
  EXPECT_FALSE(p.check_stale(250 * kMs));
  hb = p.check_stale(301 * kMs);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->flags, kFlagStale);
  EXPECT_EQ(hb->sequence, 7u);
  EXPECT_EQ(hb->stamp_ns, 301 * kMs);
  EXPECT_EQ(hb->wrench, Vec6::Constant(2.0));
  EXPECT_FALSE(p.check_stale(350 * kMs));  // rate-limited
  EXPECT_TRUE(p.check_stale(402 * kMs));
  // Stream resumes: no heartbeat, sample not flagged stale.
  EXPECT_EQ(p.process(sample(410 * kMs, Vec6::Constant(2.0), 8)).flags, 0u);
  EXPECT_FALSE(p.check_stale(420 * kMs));
}

TEST(Pipeline, BadConfigIsOneLineError) {
  PipelineConfig c;
  c.filter = {FilterType::kFirstOrder, 80.0, 100.0};
  std::string err;
  EXPECT_EQ(Pipeline::create(c, err), nullptr);
  EXPECT_NE(err.find("filter.cutoff_hz"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
  c = {};
  c.calibration.source = CalibrationConfig::Source::kFile;
  c.calibration.file = "/nonexistent/cal.json";
  EXPECT_EQ(Pipeline::create(c, err), nullptr);
  EXPECT_NE(err.find("/nonexistent/cal.json"), std::string::npos) << err;
}

// ---------------------------------------------------------------- YAML
TEST(PipelineConfigYaml, FullConfigParses) {
  const std::string yaml = R"(
tare: {samples: 50, bias: [0, 0, 0, 0.1, 0.2, 0.3]}
gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.04]}
frame: {preset: reference_hardware}
calibration:
  type: linear
  gain: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,2]]
  offset: [0, 0, 0, 0, 0, 0.5]
filter: {type: butterworth2, cutoff_hz: 30, rate_hz: 1000}
faults: {saturation: [5, 5, 5, 200, 200, 400], spike_window: 9, spike_threshold: 7, stale_timeout_s: 0.05}
)";
  PipelineConfig c;
  ASSERT_EQ(parse_pipeline_config_string(yaml, c), std::nullopt);
  EXPECT_EQ(c.tare.samples, 50);
  EXPECT_DOUBLE_EQ(c.tare.bias(5), 0.3);
  EXPECT_TRUE(c.gravity.enabled);
  EXPECT_DOUBLE_EQ(c.gravity.mass_kg, 0.35);
  EXPECT_DOUBLE_EQ(c.frame.p_wire_sensor.x(), -0.11);
  EXPECT_EQ(c.calibration.source, CalibrationConfig::Source::kLinear);
  EXPECT_DOUBLE_EQ(c.calibration.gain(5, 5), 2.0);
  EXPECT_EQ(c.filter.type, FilterType::kButterworth2);
  EXPECT_DOUBLE_EQ(c.faults.saturation(5), 400.0);
  EXPECT_EQ(c.faults.spike_window, 9);
  EXPECT_NO_THROW(Pipeline{c});
  // Empty document: all defaults.
  ASSERT_EQ(parse_pipeline_config_string("", c), std::nullopt);
  EXPECT_EQ(c.filter.type, FilterType::kNone);
}

TEST(PipelineConfigYaml, RotationForms) {
  PipelineConfig c;
  ASSERT_EQ(parse_pipeline_config_string(
                "frame: {rotation_rpy_rad: [0, 0, 1.5707963267948966], offset_m: [0, 0, -0.1]}", c),
            std::nullopt);
  EXPECT_LT((c.frame.R_wire_sensor * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  ASSERT_EQ(parse_pipeline_config_string(
                "frame: {rotation_quat_wxyz: [0.7071067811865476, 0, 0, 0.7071067811865476]}", c),
            std::nullopt);
  EXPECT_LT((c.frame.R_wire_sensor * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  ASSERT_EQ(parse_pipeline_config_string("frame: {rotation_matrix: [[0,0,1],[1,0,0],[0,1,0]]}", c),
            std::nullopt);
  EXPECT_LT((c.frame.R_wire_sensor - FrameTransformConfig::reference_hardware().R_wire_sensor).norm(), 1e-15);
}

TEST(PipelineConfigYaml, ErrorsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"filter: {type: butterworth2, cutoff_hz: 80, rate_hz: 100}", "filter.cutoff_hz"},
      {"filter: {type: bessel}", "filter.type"},
      {"filter: {cutof_hz: 3}", "filter.cutof_hz"},
      {"tare: {samples: many}", "tare.samples"},
      {"tare: {samples: 0}", "tare.samples"},
      {"gravity: {mass_kg: -2}", "gravity.mass_kg"},
      {"gravity: {cog_m: [0, 0]}", "gravity.cog_m"},
      {"frame: {rotation_matrix: [[2,0,0],[0,1,0],[0,0,1]]}", "frame.rotation_matrix"},
      {"frame: {rotation_quat_wxyz: [1, 1, 0, 0]}", "frame.rotation_quat_wxyz"},
      {"frame: {preset: upside_down}", "frame.preset"},
      {"calibration: {type: file}", "calibration.file"},
      {"calibration: {type: linear, offset: [0, 0, 0, 0, 0, .nan]}", "calibration.offset"},
      {"faults: {saturation: [1, 2, 3]}", "faults.saturation"},
      {"faults: {spike_window: 1}", "faults.spike_window"},
      {"faults: {stale_timeout_s: -1}", "faults.stale_timeout_s"},
      {"filters: {}", "filters"},
      {"filter: [1, 2]", "filter"},
      {"filter: {type: [unclosed", "YAML"},
  };
  for (const auto& [yaml, key] : cases) {
    PipelineConfig c;
    const auto err = parse_pipeline_config_string(yaml, c);
    ASSERT_TRUE(err) << yaml;
    EXPECT_NE(err->find(key), std::string::npos) << yaml << " → " << *err;
    EXPECT_EQ(err->find('\n'), std::string::npos) << *err;
  }
}

TEST(PipelineConfigYaml, FileRelativeCalibrationPath) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ftwire_sensing_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "sensing.yaml") << "calibration: {type: file, file: cal.json}\n"; }
  PipelineConfig c;
  ASSERT_EQ(load_pipeline_config_file((dir / "sensing.yaml").string(), c), std::nullopt);
  EXPECT_EQ(c.calibration.file, (dir / "cal.json").string());
  const auto err = load_pipeline_config_file((dir / "missing.yaml").string(), c);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("missing.yaml"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ftwire::sensing
