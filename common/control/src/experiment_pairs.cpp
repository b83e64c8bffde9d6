#include "ftwire/control/experiment_pairs.hpp"

#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::control {

bool straight_line_stable(const rod::WireParams& p, const Vec6& a, const Vec6& b, int n) {
  rod::ForwardOptions fo;
  fo.points = 2;
  n = std::max(1, n);
  for (int k = 0; k <= n; ++k) {
    const auto f = rod::forward(p, a + (b - a) * (static_cast<double>(k) / n), fo);
    if (!f.ok || !f.stable || f.singular) return false;
  }
  return true;
}

std::optional<std::vector<ExperimentPair>> random_pairs(const rod::WireParams& p, const Pose& b_ref,
                                                        const Vec6& a_ref, int n, std::uint64_t seed,
                                                        const PairOptions& o, std::string* error) {
  std::mt19937_64 rng(seed * 104729 + 7);
  // Uniform in [−1, 1] from the raw 64-bit draws (std distributions differ between libraries).
  const auto u = [&rng] { return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0; };
  std::vector<ExperimentPair> out;
  Vec6 prev = a_ref;
  const long budget = static_cast<long>(o.max_attempts_per_pair) * std::max(1, n);
  for (long attempt = 0; attempt < budget && static_cast<int>(out.size()) < n; ++attempt) {
    Vec6 xs;
    Vec6 xg;
    for (int i = 0; i < 3; ++i) xs(i) = o.start_rotation * u();
    for (int i = 3; i < 6; ++i) xs(i) = o.start_translation * u();
    for (int i = 0; i < 3; ++i) xg(i) = o.goal_rotation * u();
    for (int i = 3; i < 6; ++i) xg(i) = o.goal_translation * u();
    ExperimentPair q;
    q.b_start = b_ref * geometry::exp_se3(xs);
    q.b_goal = q.b_start * geometry::exp_se3(xg);
    if (q.b_start.translation().norm() > o.max_reach * p.L ||
        q.b_goal.translation().norm() > o.max_reach * p.L)
      continue;
    const auto s = rod::shoot(p, q.b_start, a_ref);
    if (!s.converged || !s.stable) continue;
    const auto g = rod::shoot(p, q.b_goal, s.a);
    if (!g.converged || !g.stable) continue;
    q.start = s.a;
    q.goal = g.a;
    q.distance = rod::distance(p, q.start, q.goal);
    if (q.distance < o.min_distance) continue;
    if (!straight_line_stable(p, q.start, q.goal, o.line_checks) ||
        !straight_line_stable(p, prev, q.start, o.line_checks))
      continue;
    prev = q.goal;
    out.push_back(q);
  }
  if (static_cast<int>(out.size()) < n) {
    if (error != nullptr)
      *error = "found only " + std::to_string(out.size()) + " of " + std::to_string(n) +
               " stable start/goal pairs";
    return std::nullopt;
  }
  return out;
}

}  // namespace ftwire::control
