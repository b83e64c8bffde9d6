#pragma once
/// @file Shape error against the simulator's truth: the RMS distance between corresponding
/// centreline points (mm), and the model's shape for a wire state with as many points as the truth.
#include <algorithm>
#include <vector>

#include "demo/report.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::cli::system {

using demo::Point3;

/// RMS over corresponding points (the first min(|a|, |b|)) of the distance a_k ↔ b_k, in mm
/// (inputs in m); NaN when either is empty.
double rms_mm(const std::vector<Point3>& a, const std::vector<Point3>& b);

/// Points of a message sequence (geometry_msgs Point-like: x(), y(), z()).
template <class Seq>
std::vector<Point3> to_points(const Seq& seq) {
  std::vector<Point3> out;
  out.reserve(seq.size());
  for (const auto& p : seq) out.push_back({p.x(), p.y(), p.z()});
  return out;
}

/// Centreline of the gravity-free model (rod::forward, parameters p) at wire state a (N·m, N),
/// `points` ≥ 2 points at t_k = k·L/(points − 1), base wire frame, m; empty if the model fails.
std::vector<Point3> model_shape(const rod::WireParams& p, const geometry::Vec6& a, int points);

/// Centreline of the gravity-loaded model (estimation::LoadedBackend): parameters p, line density
/// rho_a (kg/m), gravity g_base (m/s², base wire frame), wire state a (N·m, N); same points as
/// above; empty if the model fails.
std::vector<Point3> loaded_model_shape(const rod::WireParams& p, double rho_a, const geometry::Vec3& g_base,
                                       const geometry::Vec6& a, int points);

}  // namespace ftwire::cli::system
