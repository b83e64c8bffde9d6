/// Quasi-static continuation: continuity between accepted points, snaps where the branch ends.
#include <gtest/gtest.h>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/continuation.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::sim {
namespace {

const Vec3 kG(0, 0, -kStandardGravity);

/// Every accepted non-snap step is continuous: the equilibrium at the midpoint pose, continued
/// from the earlier point, lies between the two (no hidden jump), and each point solves q(L) = b.
void expect_continuous(const Wire& w, const Vec6& a0, const ContinuationResult& c) {
  Vec6 prev = a0;
  for (std::size_t k = 0; k < c.path.size(); ++k) {
    const PathPoint& p = c.path[k];
    // The solver fixes its step count at its seed, the check uses the rule at p.a: the two grids
    // agree to the model's discretisation error (≤ 5e-7·L, rod/stability.hpp).
    const rod::ForwardResult r = rod::forward(w.params(), p.a, w.model_options(kG));
    EXPECT_LT(pose_residual(w, p.b, r.tip), 1e-6) << "point " << k;
    EXPECT_TRUE(r.stable) << "point " << k;
    if (!p.snapped && k > 0) {
      const Pose& b0 = c.path[k - 1].b;
      const Pose mid = b0 * geometry::exp_se3(0.5 * geometry::log_se3(b0.inverse() * p.b));
      const Equilibrium e = solve_equilibrium(w, kG, mid, prev);
      ASSERT_TRUE(e.converged) << "point " << k;
      const double d = distance(w, prev, p.a);
      EXPECT_LE(distance(w, prev, e.a) + distance(w, e.a, p.a), 1.2 * d + 1e-6)
          << "jump hidden at point " << k;
    }
    prev = p.a;
  }
}

TEST(Continuation, SmoothMotionHasNoJumpAndNoSnap) {
  const Wire w = preset("cable-3mm-920");
  Pose b0 = Pose::Identity();
  b0.translation() = Vec3(0.6 * w.L, 0.1 * w.L, 0.0);
  b0.linear() = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
  const Equilibrium e = solve_cold(w, kG, b0);
  ASSERT_TRUE(e.converged && e.stable) << e.error;
  Pose b1 = b0;
  b1.translation() += Vec3(-0.08, 0.05, 0.04);
  b1.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix() * b0.linear();
  const ContinuationResult c = continue_motion(w, kG, e.a, b0, b1);
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_TRUE(c.snaps.empty());
  EXPECT_GE(c.path.size(), 10u);
  EXPECT_LT(pose_residual(w, b1, c.path.back().b), 1e-12);
  expect_continuous(w, e.a, c);
}

TEST(Continuation, TwistingTheTipSnapsIntoALoop) {
  // Twisting the second gripper about its own tangent (roll) stores torsion in the sagging arc
  // until it buckles into a loop (Greenhill's instability of a twisted rod, M·L/c2 = 8.987 for a
  // straight clamped rod): the branch ends at a fold and the wire snaps, releasing energy.
  const Wire w = preset("nitinol-2mm-820");
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.6 * w.L, 0.1 * w.L, 0.0);
  b.linear() = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
  const Equilibrium e = solve_cold(w, kG, b);
  ASSERT_TRUE(e.converged && e.stable) << e.error;
  Vec6 a = e.a;
  std::vector<Snap> snaps;
  for (int k = 0; k < 14 && snaps.empty(); ++k) {  // 1.5 rad per command, up to 21 rad
    Pose b1 = b;
    b1.linear() = b.linear() * Eigen::AngleAxisd(1.5, Vec3::UnitX()).toRotationMatrix();
    const ContinuationResult c = continue_motion(w, kG, a, b, b1);
    ASSERT_TRUE(c.ok) << c.error;
    expect_continuous(w, a, c);
    snaps = c.snaps;
    a = c.a;
    b = c.b;
  }
  ASSERT_FALSE(snaps.empty()) << "no snap after 21 rad of twist";
  const Snap& s = snaps.front();
  // The new state solves the BVP at the snap pose, is stable, far away, and lower in energy.
  const rod::ForwardResult after = rod::forward(w.params(), s.a_after, w.model_options(kG));
  const rod::ForwardResult before = rod::forward(w.params(), s.a_before, w.model_options(kG));
  EXPECT_LT(pose_residual(w, s.b, after.tip), 1e-6);
  EXPECT_TRUE(after.stable);
  EXPECT_GT(distance(w, s.a_before, s.a_after), 1.0);
  EXPECT_LT(after.energy, before.energy);
  // The old branch really ended: Newton from the pre-snap state finds no stable nearby solution.
  const Equilibrium old = solve_equilibrium(w, kG, s.b, s.a_before);
  EXPECT_FALSE(old.converged && old.stable && distance(w, old.a, s.a_before) < 0.25);
  // It happened at a twisting moment of Greenhill's order (the arc is neither straight nor
  // free of tension, so only the order is checked).
  const double m_hat = std::abs(normalise(w, s.a_before)(0));
  EXPECT_GT(m_hat, 5.0);
  EXPECT_LT(m_hat, 13.0);
}

}  // namespace
}  // namespace ftwire::sim
