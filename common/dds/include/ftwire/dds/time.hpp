#pragma once
/// @file Time stamps: nanoseconds since the Unix epoch, builtin_interfaces/Time on the wire.
#include <builtin_interfaces/msg/Time.h>

#include <cstdint>

namespace ftwire::dds {

/// Wall-clock time, ns since the Unix epoch.
std::int64_t now_ns();
builtin_interfaces::msg::Time to_msg_time(std::int64_t ns);
std::int64_t from_msg_time(const builtin_interfaces::msg::Time& t);

}  // namespace ftwire::dds
