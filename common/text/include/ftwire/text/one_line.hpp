#pragma once
/// @file Quoting outside input inside a one-line message.
#include <string>
#include <string_view>

namespace ftwire::text {

/// `s` on one line: LF, CR and tab as `\n`, `\r`, `\t`, other control characters (< 0x20, 0x7f)
/// as `\xNN`; everything else (UTF-8 included) unchanged. Parsers quote fields, keys and file
/// names through it so that an error stays the one line their contract promises, whatever the
/// input holds.
std::string one_line(std::string_view s);

}  // namespace ftwire::text
