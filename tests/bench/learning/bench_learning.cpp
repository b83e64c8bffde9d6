// Learned shape models (issue #15), one thread: inference per estimate for each kind (target
// ≤ 100 µs; thesis FC-NN 0.18 ms, SnCAE 1.83 ms), the hybrid's physics shape on top of its
// network, the SnCAE encoder, and the training time per epoch on 640 samples (the size of the
// training part of shared/data/nitinol-2mm-820 0–754). Models have the sizes `ftwire learn
// train` uses by default (hidden 128, m = 100 points); the data are rod-model shapes of random
// wrenches (the timing does not depend on what was learned).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/rod/forward.hpp"

namespace {

using namespace ftwire;
using learning::ModelKind;

constexpr int kPoints = 100;

learning::TrainingSet dataset(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  rod::ForwardOptions fo;
  fo.points = kPoints;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  learning::TrainingSet d;
  const rod::WireParams p;
  for (std::size_t i = 0; i < n; ++i) {
    geometry::Vec6 a;
    a << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02;
    for (int j = 0; j < 6; ++j) a(j) += (j < 3 ? 0.03 : 0.06) * u(rng);
    d.a.push_back(a);
    d.shapes.push_back(rod::forward(p, a, fo).points);
    d.physics.push_back(d.shapes.back());
  }
  return d;
}

const learning::TrainingSet& data() {
  static const learning::TrainingSet d = dataset(753);  // 640 training + 113 validation (0.15)
  return d;
}

std::unique_ptr<learning::Model> model(ModelKind kind, int epochs = 1) {
  learning::TrainOptions o;
  o.kind = kind;
  o.epochs = epochs;
  learning::TrainReport r;
  std::string e;
  const nlohmann::json meta = {{"wire", {{"c", {0.042, 0.055, 0.055}}, {"L", 0.82}}}};
  return learning::Model::train(data(), o, meta, r, e);
}

void BM_Predict(benchmark::State& st, ModelKind kind) {
  const auto m = model(kind);
  const auto& d = data();
  std::vector<geometry::Vec3> out;
  std::string e;
  std::size_t i = 0;
  for (auto _ : st) {
    m->predict(d.a[i % 100], &d.physics[i % 100], out, e);
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
}
BENCHMARK_CAPTURE(BM_Predict, fcnn, ModelKind::kFcnn)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Predict, dcnn, ModelKind::kDcnn)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Predict, sncae, ModelKind::kSncae)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Predict, hybrid_network_only, ModelKind::kHybrid)->Unit(benchmark::kMicrosecond);

// The hybrid as `ftwire estimate` runs it: physics shape (analytic, m = 100) + network + resampling to 200.
void BM_LearnedBackendHybrid(benchmark::State& st) {
  const auto m = model(ModelKind::kHybrid);
  const std::string path = (std::filesystem::temp_directory_path() / "ftwire_bench_hybrid.pt").string();
  if (m->save(path)) {
    st.SkipWithError("cannot save the model");
    return;
  }
  estimation::ShapeOptions so;
  so.points = 200;
  so.stability = false;
  std::string e;
  auto b = learning::LearnedBackend::load(path, so, e);
  std::filesystem::remove(path);
  if (!b) {
    st.SkipWithError(e.c_str());
    return;
  }
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(b->estimate(data().a[i++ % 100]));
}
BENCHMARK(BM_LearnedBackendHybrid)->Unit(benchmark::kMicrosecond);

void BM_SncaeEncode(benchmark::State& st) {
  const auto m = model(ModelKind::kSncae);
  geometry::Vec6 a;
  std::string e;
  std::size_t i = 0;
  for (auto _ : st) {
    m->encode(data().shapes[i++ % 100], a, e);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_SncaeEncode)->Unit(benchmark::kMicrosecond);

// One epoch on 640 samples (mini-batches of 32, Adam) plus the validation pass; the one-off
// set-up (normalisation, tensors) is included, so this slightly overstates the epoch.
void BM_TrainEpoch(benchmark::State& st, ModelKind kind) {
  for (auto _ : st) benchmark::DoNotOptimize(model(kind, 1));
}
BENCHMARK_CAPTURE(BM_TrainEpoch, fcnn, ModelKind::kFcnn)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainEpoch, dcnn, ModelKind::kDcnn)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainEpoch, sncae, ModelKind::kSncae)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainEpoch, hybrid, ModelKind::kHybrid)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
