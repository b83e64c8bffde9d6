// Per-sample cost of the sensing pipeline and its parts (single thread).
#include <benchmark/benchmark.h>

#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sensing/rdt_protocol.hpp"

namespace ftwire::sensing {
namespace {

std::vector<WrenchSample> make_samples(std::size_t n) {
  std::mt19937 rng(1);
  std::normal_distribution<double> nd(0.0, 0.01);
  std::vector<WrenchSample> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    v[k].stamp_ns = static_cast<std::int64_t>(k) * 1'000'000;  // 1 kHz
    v[k].sequence = k;
    for (int i = 0; i < 6; ++i) v[k].wrench(i) = (i < 3 ? 0.05 : 1.0) + nd(rng);
  }
  return v;
}

PipelineConfig full_config(FilterType filter, bool spike) {
  PipelineConfig c;
  c.faults.saturation = Vec6::Constant(100.0);
  c.faults.spike_enabled = spike;
  c.gravity.enabled = true;
  c.gravity.mass_kg = 0.35;
  c.gravity.cog_m = Vec3(0, 0, 0.04);
  c.frame = FrameTransformConfig::reference_hardware();
  c.calibration.source = CalibrationConfig::Source::kLinear;
  c.calibration.gain = Mat6::Identity() * 1.01;
  c.filter = {filter, 30.0, 1000.0};
  return c;
}

void run_pipeline(benchmark::State& state, const PipelineConfig& c) {
  Pipeline p(c);
  p.set_base_orientation(geometry::exp_so3(Vec3(0.1, 0.2, 0.3)));
  const auto samples = make_samples(4096);
  std::size_t k = 0;
  for (auto _ : state) {
    WrenchSample s = samples[k & 4095];
    s.stamp_ns = static_cast<std::int64_t>(k) * 1'000'000;
    benchmark::DoNotOptimize(p.process(s));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PipelineFull(benchmark::State& state) {
  run_pipeline(state, full_config(FilterType::kButterworth2, true));
}
BENCHMARK(BM_PipelineFull);

void BM_PipelineNoSpikeTest(benchmark::State& state) {
  run_pipeline(state, full_config(FilterType::kButterworth2, false));
}
BENCHMARK(BM_PipelineNoSpikeTest);

void BM_PipelineMinimal(benchmark::State& state) { run_pipeline(state, PipelineConfig{}); }
BENCHMARK(BM_PipelineMinimal);

void BM_RdtDecode(benchmark::State& state) {
  rdt::Record r{1, 2, 0, {1000, -2000, 3000, 4000, -5000, 6000}};
  const auto bytes = rdt::encode_record(r);
  for (auto _ : state) {
    auto recs = rdt::decode_datagram(bytes);
    benchmark::DoNotOptimize(rdt::to_wrench((*recs)[0], 1e6, 1e6));
  }
}
BENCHMARK(BM_RdtDecode);

void BM_CollisionDetector1kHz(benchmark::State& state) {
  CollisionDetector d(CollisionConfig::for_wire(0.055, 0.82));  // 50 ms window = 50 samples
  const auto samples = make_samples(4096);
  std::size_t k = 0;
  for (auto _ : state) {
    ProcessedSample s;
    s.stamp_ns = static_cast<std::int64_t>(k) * 1'000'000;
    s.wrench = samples[k & 4095].wrench;
    benchmark::DoNotOptimize(d.update(s));
    ++k;
  }
}
BENCHMARK(BM_CollisionDetector1kHz);

}  // namespace
}  // namespace ftwire::sensing

BENCHMARK_MAIN();
