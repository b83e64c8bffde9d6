#include "ftwire/test/child_process.hpp"

namespace ftwire::test {

std::string binary(const std::string& name) { return std::string(FTWIRE_BIN_DIR) + "/" + name; }

}  // namespace ftwire::test
