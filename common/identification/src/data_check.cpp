#include "ftwire/identification/data_check.hpp"

#include <sstream>
#include <vector>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::identification {

DataCheck check_samples(std::span<const Sample> samples, const DataCheckOptions& opt, double length_scale_m) {
  DataCheck out;
  out.samples = static_cast<int>(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (auto why = validate(samples[i])) {
      out.status = Status::kInvalidSample;
      out.message = "sample " + std::to_string(i) + ": " + *why;
      return out;
    }
  }
  // Greedy count of distinct poses: a pose is new if it is farther than the separation from
  // every representative found so far. O(n·k), k ≤ n.
  std::vector<Pose> reps;
  for (const Sample& s : samples) {
    bool is_new = true;
    for (const Pose& q : reps) {
      Vec6 d = geometry::log_se3(q.inverse() * s.b);
      d.tail<3>() /= length_scale_m;
      if (d.norm() <= opt.min_pose_separation) {
        is_new = false;
        break;
      }
    }
    if (is_new) reps.push_back(s.b);
  }
  out.distinct_poses = static_cast<int>(reps.size());
  if (out.samples < opt.min_samples) {
    std::ostringstream os;
    os << "too few samples: " << out.samples << " < " << opt.min_samples;
    out.status = Status::kTooFewSamples;
    out.message = os.str();
  } else if (out.distinct_poses < opt.min_distinct_poses) {
    std::ostringstream os;
    os << "samples are at " << out.distinct_poses << " distinct pose(s), need " << opt.min_distinct_poses
       << ": move the second gripper";
    out.status = Status::kSinglePose;
    out.message = os.str();
  }
  return out;
}

}  // namespace ftwire::identification
