#include "ftwire/identification/status.hpp"

#include <array>
#include <utility>

namespace ftwire::identification {
namespace {
constexpr std::array<std::pair<Status, std::string_view>, 7> kNames{{
    {Status::kOk, "ok"},
    {Status::kNoUpdate, "no_update"},
    {Status::kTooFewSamples, "too_few_samples"},
    {Status::kSinglePose, "single_pose"},
    {Status::kInvalidSample, "invalid_sample"},
    {Status::kUnobservable, "unobservable"},
    {Status::kModelFailure, "model_failure"},
}};
}  // namespace

std::string_view to_string(Status s) {
  for (const auto& [status, name] : kNames) {
    if (status == s) return name;
  }
  return "unknown";
}

bool from_string(std::string_view name, Status& out) {
  for (const auto& [status, n] : kNames) {
    if (n == name) {
      out = status;
      return true;
    }
  }
  return false;
}

}  // namespace ftwire::identification
