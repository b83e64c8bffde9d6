#include "ftwire/dds/time.hpp"

#include <chrono>

namespace ftwire::dds {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

builtin_interfaces::msg::Time to_msg_time(std::int64_t ns) {
  builtin_interfaces::msg::Time t;
  std::int64_t sec = ns / 1000000000;
  std::int64_t rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    --sec;
  }
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(rem));
  return t;
}

std::int64_t from_msg_time(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1000000000 + static_cast<std::int64_t>(t.nanosec());
}

}  // namespace ftwire::dds
