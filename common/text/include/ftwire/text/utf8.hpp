#pragma once
/// @file Checking outside text that ftwire keeps and prints again (names in scene files, …).
#include <string_view>

namespace ftwire::text {

/// True when `s` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF) and
/// holds no control character (< U+0020, U+007F): text that prints as itself on one line and
/// survives a YAML or JSON round trip unchanged.
bool is_printable_utf8(std::string_view s);

}  // namespace ftwire::text
