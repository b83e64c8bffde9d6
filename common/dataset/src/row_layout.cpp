#include "ftwire/dataset/row_layout.hpp"

namespace ftwire::dataset {
namespace {

// (built with += : GCC 12 -O3 gives a false -Wrestrict on "literal" + std::string)
void add_xyz(std::vector<std::string>& h, const char* prefix, int k) {
  std::string base = prefix;
  base += std::to_string(k);
  for (const char* axis : {"_x", "_y", "_z"}) {
    std::string name = base;
    name += axis;
    h.push_back(std::move(name));
  }
}

void add_pose(std::vector<std::string>& h, const std::string& prefix) {
  for (const char* s : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) {
    std::string name = prefix;
    name += s;
    h.push_back(std::move(name));
  }
}

}  // namespace

std::optional<std::string> Layout::validate() const {
  if (markers < 1 || markers > 1000) return "layout: markers must be in [1, 1000]";
  if (poly_points < 0 || poly_points == 1 || poly_points > 10000)
    return "layout: poly_points must be 0 or in [2, 10000]";
  if (poly_degree < 1 || poly_degree > 20) return "layout: poly_degree must be in [1, 20]";
  if (shape_points < 0 || shape_points > 10000) return "layout: shape_points must be in [0, 10000]";
  return std::nullopt;
}

std::vector<std::string> Layout::header() const {
  std::vector<std::string> h = {"sample",    "t_s",       "tau_x",     "tau_y",           "tau_z",
                                "f_x",       "f_y",       "f_z",       "state_flags",     "state_seq",
                                "state_t_s", "raw_tau_x", "raw_tau_y", "raw_tau_z",       "raw_f_x",
                                "raw_f_y",   "raw_f_z",   "raw_t_s",   "markers_visible", "markers_order"};
  for (int k = 0; k < markers; ++k) add_xyz(h, "m", k);
  for (int k = 0; k < poly_points; ++k) add_xyz(h, "p", k);
  add_pose(h, "b");
  add_pose(h, "base");
  add_pose(h, "second");
  h.emplace_back("arm_moving");
  h.emplace_back("arm_t_s");
  h.emplace_back("shape_stable");
  h.emplace_back("shape_seq");
  h.emplace_back("shape_t_s");
  for (int k = 0; k < shape_points; ++k) add_xyz(h, "s", k);
  for (int k = 0; k < shape_points; ++k) {
    std::string name = "s";
    name += std::to_string(k);
    name += "_std";
    h.push_back(std::move(name));
  }
  for (const auto& e : extra) h.push_back(e);
  return h;
}

std::size_t Layout::columns() const { return extra_offset() + extra.size(); }

}  // namespace ftwire::dataset
