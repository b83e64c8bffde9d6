/// Throughput of `ftwire dataset --sim` (sim/dataset_walk.hpp), single thread: rows per second of
/// the whole loop — world step (arm, quasi-static continuation of the loaded rod, sensor, mocap),
/// the sensing pipeline, marker ordering and polynomial, CSV formatting and write(2) to a file.
/// The world is built (cold equilibrium solve) outside the timing. Target: ≥ 50 rows/s.
/// Arguments: preset index (sim::wire_presets()), stride.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "ftwire/dataset/csv_writer.hpp"
#include "ftwire/sim/dataset_walk.hpp"
#include "ftwire/sim/presets.hpp"

namespace {

using namespace ftwire;

void BM_SimDataset(benchmark::State& st) {
  const auto& preset = sim::wire_presets()[static_cast<std::size_t>(st.range(0))];
  const int stride = static_cast<int>(st.range(1));
  constexpr int kRows = 200;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ftwire-bench-dataset-" + std::to_string(::getpid()) + ".csv"))
                               .string();
  std::int64_t rows = 0;
  std::uint64_t seed = 1;
  for (auto _ : st) {
    st.PauseTiming();
    sim::WorldConfig wc = sim::WorldConfig::from_preset(preset.name);
    wc.seed = seed;
    wc.sensor.drift_std.setZero();
    sim::World world(wc);
    sensing::Pipeline pipeline(sim::pipeline_config_for(wc.sensor, wc.gravity));
    dataset::Layout layout;
    layout.shape_points = 0;
    layout.extra = sim::sim_truth_columns();
    std::filesystem::remove(path);
    dataset::CsvWriter csv;
    if (csv.open(path, layout.header())) {
      st.SkipWithError("cannot write the CSV");
      return;
    }
    sim::SimDatasetOptions o;
    o.samples = kRows;
    o.stride = stride;
    o.seed = seed++;
    st.ResumeTiming();
    const auto r = sim::walk_sim_dataset(world, pipeline, wc.wire.params(), layout, o,
                                         [&](const std::vector<double>& row) { return csv.write(row); });
    if (!r.ok) {
      st.SkipWithError(r.error.c_str());
      return;
    }
    rows += r.rows;
  }
  std::filesystem::remove(path);
  st.SetItemsProcessed(rows);
  st.SetLabel(preset.name + " stride " + std::to_string(stride));
}
BENCHMARK(BM_SimDataset)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1}})
    ->Args({1, 10})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
