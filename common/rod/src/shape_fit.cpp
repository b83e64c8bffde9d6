#include "ftwire/rod/shape_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "ftwire/rod/closest_point.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/stability.hpp"

namespace ftwire::rod {

namespace {

using Mat36 = Eigen::Matrix<double, 3, 6>;

/// The sampled model wire for one wrench: points, unit tangents and ∂p/∂a at t_k.
struct Model {
  std::vector<Vec3> points;
  std::vector<Vec3> tangents;
  std::vector<Mat36> dp_da;
  double h = 0.0;  ///< arc spacing of the points, m
};

bool sample_model(const WireParams& p, const Vec6& a, int points, int steps, bool with_jac, Model& m,
                  Integrator integrator = Integrator::kLieRk6) {
  ForwardOptions o;
  o.points = points;
  o.steps = steps;
  o.integrator = integrator;
  o.jacobian = with_jac;
  o.point_jacobians = with_jac;
  o.stability = false;
  o.self_intersection = false;
  o.frames = true;
  ForwardResult r = forward(p, a, o);
  if (!r.ok) return false;
  m.points = std::move(r.points);
  m.tangents.resize(r.frames.size());
  for (std::size_t i = 0; i < r.frames.size(); ++i) m.tangents[i] = r.frames[i].col(0);
  m.dp_da = std::move(r.point_jacobians);
  m.h = p.L / (points - 1);
  return true;
}

/// Closest point of the smooth wire to x: polyline search, then Newton on the cubic Hermite
/// interpolant of the segment (points + unit tangents, O(h⁴) accurate).
struct Foot {
  int segment = 0;
  double s = 0.0;  ///< parameter in [0, 1] on the segment
  Vec3 point = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
  double d2 = 0.0;
};

Foot foot_point(const Model& m, const Vec3& x, int first) {
  const ClosestPoint cp = closest_point(m.points, x, first);
  Foot f;
  f.segment = cp.segment;
  const auto i = static_cast<std::size_t>(cp.segment);
  const Vec3& p0 = m.points[i];
  const Vec3& p1 = m.points[i + 1];
  const Vec3 m0 = m.tangents[i] * m.h;
  const Vec3 m1 = m.tangents[i + 1] * m.h;
  double s = cp.fraction;
  auto eval = [&](double u, Vec3& H, Vec3& dH, Vec3& ddH) {
    const double u2 = u * u;
    const double u3 = u2 * u;
    H = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
    dH = (6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * m1;
    ddH = (12 * u - 6) * p0 + (6 * u - 4) * m0 + (-12 * u + 6) * p1 + (6 * u - 2) * m1;
  };
  Vec3 H, dH, ddH;
  for (int it = 0; it < 4; ++it) {
    eval(s, H, dH, ddH);
    const Vec3 d = H - x;
    const double g = d.dot(dH);
    const double hh = dH.squaredNorm() + d.dot(ddH);
    if (hh <= 0.0) break;
    s = std::clamp(s - g / hh, 0.0, 1.0);
  }
  eval(s, H, dH, ddH);
  f.s = s;
  f.point = H;
  f.tangent = dH.normalized();
  f.d2 = (H - x).squaredNorm();
  return f;
}

/// Cost ½Σ‖x_k − p_k‖²/L² and the Gauss–Newton normal equations in â (dimensionless).
struct Normal {
  double cost = 0.0;
  Mat6 H = Mat6::Zero();
  Vec6 g = Vec6::Zero();
};

Normal assemble(const WireParams& p, const Model& m, const std::vector<Vec3>& markers, bool ordered,
                bool with_jac, std::vector<double>* dist) {
  Normal n;
  const Vec6 S = denormalise(p, Vec6::Ones());  // δa = S δâ
  int first = 0;
  if (dist != nullptr) dist->clear();
  for (const Vec3& x : markers) {
    const Foot f = foot_point(m, x, ordered ? first : 0);
    if (ordered) first = f.segment;
    const Vec3 r = (f.point - x) / p.L;
    n.cost += 0.5 * r.squaredNorm();
    if (dist != nullptr) dist->push_back(std::sqrt(f.d2));
    if (!with_jac) continue;
    const auto i = static_cast<std::size_t>(f.segment);
    Mat36 Jk = (1.0 - f.s) * m.dp_da[i] + f.s * m.dp_da[i + 1];
    // Interior foot point: moving along the wire does not change the distance (envelope), so
    // only the normal part of the sensitivity acts: (I − T Tᵀ) ∂p/∂a.
    if (f.s > 0.0 && f.s < 1.0) Jk -= f.tangent * (f.tangent.transpose() * Jk);
    Jk = Jk * S.asDiagonal() / p.L;
    n.H.noalias() += Jk.transpose() * Jk;
    n.g.noalias() += Jk.transpose() * r;
  }
  return n;
}

struct Lm {
  Vec6 ah = Vec6::Zero();
  double cost = 0.0;
  int iterations = 0;
};

/// Levenberg–Marquardt (Nielsen's damping update) from â0.
Lm levenberg_marquardt(const WireParams& p, const std::vector<Vec3>& markers, bool ordered, const Vec6& ah0,
                       int points, int steps, int max_it, Integrator integrator = Integrator::kLieRk6) {
  Lm out;
  out.ah = ah0;
  Model m;
  if (!sample_model(p, denormalise(p, ah0), points, steps, true, m, integrator)) {
    out.cost = std::numeric_limits<double>::infinity();
    return out;
  }
  Normal n = assemble(p, m, markers, ordered, true, nullptr);
  double mu = 1e-3 * std::max(1e-12, n.H.diagonal().maxCoeff());
  double nu = 2.0;
  int it = 0;
  for (; it < max_it; ++it) {
    Mat6 A = n.H;
    A.diagonal().array() += mu;
    Vec6 step = A.ldlt().solve(-n.g);
    if (!step.allFinite()) break;
    // Trust cap in â: a step never more than doubles the load (keeps the model's step count,
    // which grows with the load, and the basin under control).
    const double cap = std::max(4.0, out.ah.norm());
    if (step.norm() > cap) step *= cap / step.norm();
    if (step.norm() < 1e-10 * (out.ah.norm() + 1e-6)) break;
    const Vec6 trial = out.ah + step;
    Model mt;
    bool ok = sample_model(p, denormalise(p, trial), points, steps, true, mt, integrator);
    Normal nt;
    if (ok) nt = assemble(p, mt, markers, ordered, true, nullptr);
    const double predicted = -(step.dot(n.g) + 0.5 * step.dot(n.H * step));
    const double rho = ok && predicted > 0.0 ? (n.cost - nt.cost) / predicted : -1.0;
    if (rho > 0.0) {
      const double rel = (n.cost - nt.cost) / std::max(n.cost, 1e-300);
      out.ah = trial;
      n = nt;
      m = std::move(mt);
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (rel < 1e-12 || n.cost < 1e-30) {
        ++it;
        break;
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      if (mu > 1e16) break;
    }
  }
  out.cost = n.cost;
  out.iterations = it;
  return out;
}

/// Radical inverse in base b (Halton), scrambled by a Cranley–Patterson shift from the seed.
double halton(std::uint64_t i, unsigned b) {
  double f = 1.0;
  double r = 0.0;
  while (i > 0) {
    f /= b;
    r += f * static_cast<double>(i % b);
    i /= b;
  }
  return r;
}

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

double marker_rms(const WireParams& p, const Vec6& a, const std::vector<Vec3>& markers, bool ordered,
                  std::vector<double>* distances) {
  Model m;
  if (markers.empty() || !sample_model(p, a, 161, 0, false, m)) return std::nan("");
  std::vector<double> d;
  assemble(p, m, markers, ordered, false, &d);
  double s = 0.0;
  for (double x : d) s += x * x;
  if (distances != nullptr) *distances = d;
  return std::sqrt(s / static_cast<double>(d.size()));
}

FitResult fit_shape(const WireParams& p, const std::vector<Vec3>& markers, const FitOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult res;
  if (auto e = p.validate()) {
    res.error = *e;
    return res;
  }
  if (markers.size() < 2) {
    res.error = "at least 2 markers are needed";
    return res;
  }
  for (const Vec3& x : markers) {
    if (!x.allFinite()) {
      res.error = "markers must be finite";
      return res;
    }
  }
  if (opt.seed && !opt.seed->allFinite()) {
    res.error = "seed must be finite";
    return res;
  }
  if (opt.points < 3 || opt.max_iterations < 0 || opt.global_samples < 1 || opt.global_starts < 1) {
    res.error = "bad fit options";
    return res;
  }
  std::vector<std::pair<double, Vec6>> starts;  // (coarse cost, â) candidates for the final LM
  int total_it = 0;
  if (!opt.seed) {
    // Global stage. (1) Rank scrambled-Halton candidates in the box of dimensionless wrenches
    // by their marker cost on a coarse model (cheap: no Jacobian, 32 steps); half of the
    // candidates fill the whole box, half a box 4× smaller (weakly bent shapes). (2) Refine the
    // best few by a short coarse LM; (3) the best of those seeds the final LM below.
    std::uint64_t state = opt.random_seed;
    double shift[6];
    for (double& s : shift) s = static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
    const unsigned bases[6] = {2, 3, 5, 7, 11, 13};
    const int coarse_points = 33;
    const int coarse_steps = 32;
    // The coarse model only ranks basins: the cheaper fourth-order step is enough there.
    constexpr Integrator kCoarseIntegrator = Integrator::kLieRk4;
    // Unordered markers: the global stage runs on a nearest-neighbour chain from the marker
    // closest to the base (an ordering guess), the final LM below on the markers as given.
    std::vector<Vec3> chain = markers;
    bool chain_ordered = opt.ordered;
    if (!opt.ordered) {
      auto first = std::min_element(chain.begin(), chain.end(), [](const Vec3& x, const Vec3& y) {
        return x.squaredNorm() < y.squaredNorm();
      });
      std::iter_swap(chain.begin(), first);
      for (std::size_t i = 1; i < chain.size(); ++i) {
        auto next = std::min_element(
            chain.begin() + static_cast<std::ptrdiff_t>(i), chain.end(), [&](const Vec3& x, const Vec3& y) {
              return (x - chain[i - 1]).squaredNorm() < (y - chain[i - 1]).squaredNorm();
            });
        std::iter_swap(chain.begin() + static_cast<std::ptrdiff_t>(i), next);
      }
      chain_ordered = true;
    }
    std::vector<std::pair<double, Vec6>> cand;
    cand.reserve(static_cast<std::size_t>(opt.global_samples) + 1);
    Model m;
    auto cost_of = [&](const Vec6& ah) {
      if (!sample_model(p, denormalise(p, ah), coarse_points, coarse_steps, false, m, kCoarseIntegrator))
        return std::numeric_limits<double>::infinity();
      return assemble(p, m, chain, chain_ordered, false, nullptr).cost;
    };
    Vec6 tiny = Vec6::Zero();
    tiny(2) = 1e-3;  // near-straight start (a = 0 itself is singular)
    cand.emplace_back(cost_of(tiny), tiny);
    for (int i = 0; i < opt.global_samples; ++i) {
      Vec6 ah;
      const double shrink = (i % 2 == 0) ? 1.0 : 0.25;
      for (int j = 0; j < 6; ++j) {
        double u = halton(static_cast<std::uint64_t>(i) + 1, bases[j]) + shift[j];
        u -= std::floor(u);
        const double box = (j < 3 ? opt.max_torque_hat : opt.max_force_hat) * shrink;
        ah(j) = (2.0 * u - 1.0) * box;
      }
      cand.emplace_back(cost_of(ah), ah);
    }
    const auto n_best = std::min<std::size_t>(static_cast<std::size_t>(opt.global_starts), cand.size());
    std::partial_sort(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(n_best), cand.end(),
                      [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t k = 0; k < n_best; ++k) {
      const Lm r = levenberg_marquardt(p, chain, chain_ordered, cand[k].second, coarse_points, coarse_steps,
                                       15, kCoarseIntegrator);
      total_it += r.iterations;
      starts.emplace_back(r.cost, r.ah);
    }
    std::stable_sort(starts.begin(), starts.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
  } else {
    starts.emplace_back(0.0, normalise(p, *opt.seed));
  }
  // Final LM on the fine model from the best coarse result; if it ends in a poor minimum
  // (RMS above fallback_rms), from the next coarse results in order (at most kFinalTries in
  // all): the coarse model can rank a far basin first on strongly bent shapes, and trying the
  // runners-up is much cheaper than the escalation below.
  constexpr std::size_t kFinalTries = 3;
  const double fallback_cost =
      0.5 * static_cast<double>(markers.size()) * std::pow(opt.fallback_rms / p.L, 2);
  Lm fin;
  fin.cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < std::min(kFinalTries, starts.size()); ++k) {
    const Vec6 st = starts[k].second;
    // One discretisation per LM run (the default step count depends on the load). The fit
    // needs frames and ∂p/∂a at the points, i.e. steps that end on them: the multiple of
    // points − 1 nearest to the default (sixth-order) count (model error ≤ ~5e-7·L, README
    // table — far below marker noise; the reported RMS uses the full default model).
    const int iv = opt.points - 1;
    const int wanted = default_steps(p, denormalise(p, st));
    const int fine_steps = iv * std::max(1, (wanted + iv / 2) / iv);
    const Lm r = levenberg_marquardt(p, markers, opt.ordered, st, opt.points, fine_steps, opt.max_iterations);
    total_it += r.iterations;
    if (r.cost < fin.cost) fin = r;
    if (fin.cost <= fallback_cost) break;
  }
  if (std::sqrt(2.0 * fin.cost / static_cast<double>(markers.size())) * p.L > opt.fallback_rms &&
      (opt.seed || opt.escalations > 0)) {
    // Poor minimum. Warm start: redo cold. Cold start: redo with a 4× larger global stage
    // (another scramble). Keep the better result.
    FitOptions cold = opt;
    if (!opt.seed) {
      cold.global_samples *= 4;
      cold.global_starts *= 3;
      cold.random_seed = opt.random_seed * 0x9E3779B97F4A7C15ULL + 1;
      cold.escalations = opt.escalations - 1;
    }
    cold.seed.reset();
    const FitResult c = fit_shape(p, markers, cold);
    total_it += c.iterations;
    if (c.ok) {
      const Vec6 ch = normalise(p, c.a);
      const double cc = 0.5 * c.rms * c.rms * static_cast<double>(markers.size()) / (p.L * p.L);
      if (cc < fin.cost) {
        fin.ah = ch;
        fin.cost = cc;
      }
    }
  }
  res.a = denormalise(p, fin.ah);
  res.iterations = total_it;
  res.rms = marker_rms(p, res.a, markers, opt.ordered, &res.distances);
  res.ok = std::isfinite(res.rms);
  if (!res.ok) res.error = "model evaluation failed";
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace ftwire::rod
