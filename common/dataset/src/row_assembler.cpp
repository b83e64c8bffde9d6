#include "ftwire/dataset/row_assembler.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ftwire::dataset {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void put_pose(const Pose& T, double* out) {
  const Eigen::Quaterniond q(T.linear());
  out[0] = T.translation().x();
  out[1] = T.translation().y();
  out[2] = T.translation().z();
  out[3] = q.w();
  out[4] = q.x();
  out[5] = q.y();
  out[6] = q.z();
}

}  // namespace

double to_seconds(std::int64_t stamp_ns) {
  // Whole seconds and the rest separately: an epoch stamp keeps its sub-microsecond part.
  return static_cast<double>(stamp_ns / 1000000000) + 1e-9 * static_cast<double>(stamp_ns % 1000000000);
}

RowAssembler::RowAssembler(Layout layout, Trigger trigger, estimation::MarkerOrderOptions order)
    : layout_(std::move(layout)), trigger_(trigger), order_(order) {
  if (auto e = layout_.validate()) throw std::invalid_argument(*e);
}

std::optional<std::vector<double>> RowAssembler::on_wire_state(const WireStateSample& s) {
  ++counts_.wire_states;
  state_ = s;
  if (trigger_ != Trigger::kWireState || !admit(s.stamp_ns)) return std::nullopt;
  return make_row(s.stamp_ns);
}

void RowAssembler::on_raw_wrench(const RawWrenchSample& s) {
  ++counts_.raw_wrenches;
  raw_ = s;
}

void RowAssembler::on_arm(const ArmSample& s) {
  ++counts_.arm_states;
  arm_ = s;
}

void RowAssembler::on_shape(const ShapeSample& s) {
  ++counts_.shapes;
  if (s.points.size() != static_cast<std::size_t>(layout_.shape_points)) ++counts_.shape_size_mismatch;
  shape_ = s;
}

std::optional<std::vector<double>> RowAssembler::on_markers(const MarkerSample& s) {
  ++counts_.marker_frames;
  markers_ = s;
  if (trigger_ != Trigger::kMarkers || !admit(s.stamp_ns)) return std::nullopt;
  return make_row(s.stamp_ns);
}

unsigned RowAssembler::received() const {
  unsigned r = 0;
  if (state_) r |= kStreamWireState;
  if (raw_) r |= kStreamRawWrench;
  if (arm_) r |= kStreamArm;
  if (markers_) r |= kStreamMarkers;
  if (shape_) r |= kStreamShape;
  return r;
}

bool RowAssembler::admit(std::int64_t stamp_ns) {
  if (!first_trigger_ns_) first_trigger_ns_ = stamp_ns;
  const bool waited_enough = gate_.max_wait_ns > 0 && stamp_ns - *first_trigger_ns_ > gate_.max_wait_ns;
  if ((gate_.required & ~received()) != 0 && !waited_enough) {
    ++counts_.skipped_waiting;
    return false;
  }
  if (gate_.max_state_age_ns > 0 && state_ && stamp_ns - state_->stamp_ns > gate_.max_state_age_ns) {
    ++counts_.skipped_stale_state;
    return false;
  }
  return true;
}

int RowAssembler::fill_markers(const MarkerSample& s, std::vector<double>& row) {
  const auto V = static_cast<std::size_t>(layout_.markers);
  row[Layout::kMarkersVisible] = static_cast<double>(s.points.size());
  if (s.points.size() > V) ++counts_.markers_truncated;
  std::vector<Vec3> ordered;
  int code = 1;
  if (s.ordered) {
    ordered = s.points;
  } else {
    const estimation::MarkerOrder mo = estimation::order_markers(s.points, order_);
    if (mo.ok) {
      code = 2;
      for (int i : mo.order) ordered.push_back(s.points[static_cast<std::size_t>(i)]);
    } else {
      code = 0;
      ordered = s.points;
      ++counts_.markers_unordered;
    }
  }
  row[Layout::kMarkersOrder] = code;
  for (std::size_t k = 0; k < V && k < ordered.size(); ++k)
    for (int d = 0; d < 3; ++d) row[Layout::kMarkers + 3 * k + static_cast<std::size_t>(d)] = ordered[k](d);
  if (code == 0 || layout_.poly_points == 0) return code;
  std::vector<Vec3> finite;
  for (const auto& p : ordered)
    if (p.allFinite()) finite.push_back(p);
  // The base point counts as one more point of the fit (anchor_base).
  if (static_cast<int>(finite.size()) + 1 < layout_.poly_degree + 1) return code;
  const estimation::MarkerPolynomial poly =
      estimation::fit_marker_polynomial(finite, layout_.poly_degree, true);
  if (!poly.ok) return code;
  const auto pts = estimation::resample_equal_arc(poly, layout_.poly_points);
  const std::size_t off = layout_.poly_offset();
  for (std::size_t k = 0; k < pts.size(); ++k)
    for (int d = 0; d < 3; ++d) row[off + 3 * k + static_cast<std::size_t>(d)] = pts[k](d);
  return code;
}

std::vector<double> RowAssembler::make_row(std::int64_t stamp_ns) {
  std::vector<double> row(layout_.columns(), kNaN);
  row[Layout::kSample] = static_cast<double>(counts_.rows++);
  row[Layout::kTime] = to_seconds(stamp_ns);
  if (state_) {
    for (int i = 0; i < 6; ++i) row[Layout::kWrench + static_cast<std::size_t>(i)] = state_->a(i);
    row[Layout::kStateFlags] = static_cast<double>(state_->flags);
    row[Layout::kStateFlags + 1] = static_cast<double>(state_->seq);
    row[Layout::kStateFlags + 2] = to_seconds(state_->stamp_ns);
  }
  if (raw_) {
    for (int i = 0; i < 6; ++i) row[Layout::kRaw + static_cast<std::size_t>(i)] = raw_->wrench(i);
    row[Layout::kRaw + 6] = to_seconds(raw_->stamp_ns);
  }
  if (markers_) {
    fill_markers(*markers_, row);
  } else {
    row[Layout::kMarkersVisible] = 0;
  }
  if (arm_) {
    const std::size_t off = layout_.arm_offset();
    put_pose(arm_->b, &row[off]);
    put_pose(arm_->base_world, &row[off + 7]);
    put_pose(arm_->second_world, &row[off + 14]);
    row[off + 21] = arm_->moving ? 1.0 : 0.0;
    row[off + 22] = to_seconds(arm_->stamp_ns);
  }
  if (shape_) {
    const std::size_t off = layout_.shape_offset();
    row[off] = shape_->stable ? 1.0 : 0.0;
    row[off + 1] = static_cast<double>(shape_->source_sequence);
    row[off + 2] = to_seconds(shape_->stamp_ns);
    const auto S = static_cast<std::size_t>(layout_.shape_points);
    for (std::size_t k = 0; k < S && k < shape_->points.size(); ++k)
      for (int d = 0; d < 3; ++d) row[off + 3 + 3 * k + static_cast<std::size_t>(d)] = shape_->points[k](d);
    for (std::size_t k = 0; k < S && k < shape_->point_std.size(); ++k)
      row[off + 3 + 3 * S + k] = shape_->point_std[k];
  }
  return row;
}

}  // namespace ftwire::dataset
