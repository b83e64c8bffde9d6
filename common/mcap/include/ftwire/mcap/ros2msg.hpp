#pragma once
/// @file ROS 2 message definitions (the `ros2msg` schema encoding of MCAP's ROS 2 profile) made
/// from ftwire's IDL files, the way rosidl names and lays them out: `wire_msgs::msg::WireState`
/// is `wire_msgs/msg/WireState`, `double a[6]` is `float64[6] a`, `sequence<T>` is `T[]`,
/// `unsigned long` is `uint32`, `octet` is `uint8`, and the constants of `WireState_Constants`
/// are `uint32 FLAG_NAN=1` lines. A schema's data is its definition followed by every type it
/// uses, each after a line of 80 `=` and `MSG: pkg/Type`.
///
/// Parses the IDL subset idl/ uses (nested `module pkg { module msg {`, `#include`, comments,
/// structs, `<Name>_Constants` modules of consts, arrays, bounded and unbounded sequences and
/// strings); anything else is refused with a one-line error naming the line.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ftwire::mcap {

/// One message type of an IDL file.
struct MsgDefinition {
  std::string name;                       ///< "wire_msgs/msg/WireState"
  std::string text;                       ///< its .msg text: constants, then fields
  std::vector<std::string> dependencies;  ///< types its fields use ("std_msgs/msg/Header"), in field order
};

/// The message types defined in one IDL text; `error` set (and nothing returned) when it does not parse.
std::vector<MsgDefinition> parse_idl(std::string_view idl, std::string& error);

/// Message definitions by name, and whole ros2msg schemas made from them.
class MsgLibrary {
 public:
  /// Adds every type of one IDL text; one-line reason (with `file` named) when it does not parse.
  std::optional<std::string> add_idl(std::string_view idl, std::string_view file);
  /// The ros2msg schema data of `type` ("wire_msgs/msg/WireState"): its text, then each type it
  /// uses (transitively, breadth first, each once). nullopt when `type` or a type it uses is unknown.
  [[nodiscard]] std::optional<std::string> schema(std::string_view type) const;
  [[nodiscard]] const std::map<std::string, MsgDefinition, std::less<>>& types() const { return types_; }

 private:
  std::map<std::string, MsgDefinition, std::less<>> types_;
};

/// Every type of ftwire's idl/ folder (its IDL texts are compiled in at build time). Built once.
const MsgLibrary& project_messages();

}  // namespace ftwire::mcap
