/// WireState.flags means the same thing in the IDL (what a ROS 2 user reads), the README's flag
/// table and the code's validity rule: the IDL comments name each flag "invalid" or "advisory",
/// and the mask of the invalid ones must equal INVALID_MASK, wire_flags::kInvalidMask and the
/// README. Parsed from the files, so editing one without the others fails here.
#include <gtest/gtest.h>
#include <wire_msgs/msg/WireState.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "ftwire/estimation/wire_state_flags.hpp"

namespace ftwire::estimation {
namespace {

struct FlagDoc {
  std::uint32_t value = 0;
  bool invalid = false;
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// FLAG_ constants of WireState.idl with the kind their comment starts with.
std::map<std::string, FlagDoc> idl_flags(const std::string& text, std::uint32_t* mask) {
  std::map<std::string, FlagDoc> out;
  const std::regex flag(R"(const unsigned long FLAG_([A-Z_]+) = (\d+);\s*// (invalid|advisory):)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), flag); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = {static_cast<std::uint32_t>(std::stoul((*it)[2])), (*it)[3] == "invalid"};
  std::smatch m;
  const std::regex mask_re(R"(const unsigned long INVALID_MASK = (\d+);)");
  *mask = std::regex_search(text, m, mask_re) ? static_cast<std::uint32_t>(std::stoul(m[1])) : 0;
  return out;
}

/// Rows `| value | `FLAG_X` | invalid|advisory | … |` of the README's flag table.
std::map<std::string, FlagDoc> readme_flags(const std::string& text) {
  std::map<std::string, FlagDoc> out;
  const std::regex row(R"(\| (\d+) \| `FLAG_([A-Z_]+)` \| (invalid|advisory) \|)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it)
    out[(*it)[2]] = {static_cast<std::uint32_t>(std::stoul((*it)[1])), (*it)[3] == "invalid"};
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

TEST(WireFlagsDoc, IdlCommentsMaskAndCodeAgree) {
  const std::string idl = read(std::string(FTWIRE_SOURCE_DIR) + "/idl/wire_msgs/msg/WireState.idl");
  std::uint32_t idl_mask = 0;
  const auto flags = idl_flags(idl, &idl_mask);
  // Every FLAG_ constant must carry a kind: a constant without one is not matched above.
  const std::regex any_flag(R"(const unsigned long FLAG_)");
  const auto declared =
      std::distance(std::sregex_iterator(idl.begin(), idl.end(), any_flag), std::sregex_iterator());
  ASSERT_EQ(static_cast<std::size_t>(declared), flags.size())
      << "a FLAG_ constant lacks '// invalid:' or '// advisory:'";
  ASSERT_EQ(flags.size(), 10u);

  std::uint32_t documented_invalid = 0;
  std::uint32_t all = 0;
  for (const auto& [name, f] : flags) {
    EXPECT_EQ(f.value & (f.value - 1), 0u) << name << " is not one bit";
    EXPECT_EQ(all & f.value, 0u) << name << " reuses a bit";
    all |= f.value;
    if (f.invalid) documented_invalid |= f.value;
    // The code's name of the bit is the IDL name in lower case, and its validity is the kind.
    EXPECT_EQ(wire_flags::to_string(f.value), lower(name)) << name;
    EXPECT_EQ(wire_flags::is_valid(f.value), !f.invalid) << name;
  }
  EXPECT_EQ(documented_invalid, idl_mask) << "INVALID_MASK is not the OR of the 'invalid' flags";
  EXPECT_EQ(documented_invalid, wire_flags::kInvalidMask);
  EXPECT_EQ(documented_invalid, wire_msgs::msg::WireState_Constants::INVALID_MASK);  // generated code
  // No bit outside the documented ones is known to the code.
  for (int b = 0; b < 32; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((all & bit) == 0) {
      EXPECT_EQ(wire_flags::to_string(bit), "bit" + std::to_string(b));
    }
  }
  // FLAG_UNCALIBRATED alone (every sample of a sensor without a calibration file) is valid.
  EXPECT_TRUE(wire_flags::is_valid(wire_msgs::msg::WireState_Constants::FLAG_UNCALIBRATED));
}

TEST(WireFlagsDoc, ReadmeTableMatchesIdl) {
  const std::string idl = read(std::string(FTWIRE_SOURCE_DIR) + "/idl/wire_msgs/msg/WireState.idl");
  std::uint32_t mask = 0;
  const auto flags = idl_flags(idl, &mask);
  const auto table = readme_flags(read(std::string(FTWIRE_SOURCE_DIR) + "/README.md"));
  ASSERT_EQ(table.size(), flags.size()) << "README flag table rows vs IDL FLAG_ constants";
  for (const auto& [name, f] : flags) {
    auto it = table.find(name);
    ASSERT_NE(it, table.end()) << "README lacks FLAG_" << name;
    EXPECT_EQ(it->second.value, f.value) << name;
    EXPECT_EQ(it->second.invalid, f.invalid) << name;
  }
}

}  // namespace
}  // namespace ftwire::estimation
