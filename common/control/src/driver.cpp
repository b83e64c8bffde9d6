#include "ftwire/control/driver.hpp"

namespace ftwire::control {

bool PlantDriver::send(const Pose& target, std::uint64_t command_id) {
  last_ = plant_.move_to(target);
  if (last_.ok) last_id_ = command_id;
  return last_.ok;
}

std::optional<DriverState> PlantDriver::state() const {
  DriverState s;
  s.b = plant_.pose();
  s.moving = false;
  s.last_command_id = last_id_;
  s.status = last_.ok ? "ok" : last_.error;
  return s;
}

}  // namespace ftwire::control
