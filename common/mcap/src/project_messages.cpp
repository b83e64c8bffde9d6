#include <stdexcept>

#include "ftwire/mcap/ros2msg.hpp"
#include "idl_texts.hpp"

namespace ftwire::mcap {

const MsgLibrary& project_messages() {
  static const MsgLibrary kLibrary = [] {
    MsgLibrary lib;
    for (const auto& f : detail::idl_texts())
      if (auto e = lib.add_idl(f.text, f.path)) throw std::logic_error("idl/" + *e);  // a build defect
    return lib;
  }();
  return kLibrary;
}

}  // namespace ftwire::mcap
