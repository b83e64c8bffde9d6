/// text::is_printable_utf8 on the cases a validator gets wrong: overlong forms, surrogates,
/// beyond U+10FFFF, truncated sequences, control characters (C0, DEL, C1).
#include <gtest/gtest.h>

#include "ftwire/text/utf8.hpp"

namespace ftwire::text {
namespace {

TEST(PrintableUtf8, AcceptsTextAndMultibyte) {
  EXPECT_TRUE(is_printable_utf8(""));
  EXPECT_TRUE(is_printable_utf8("post_right 1"));
  EXPECT_TRUE(is_printable_utf8("\xc3\xa9"));          // é U+00E9
  EXPECT_TRUE(is_printable_utf8("\xe2\x82\xac"));      // € U+20AC
  EXPECT_TRUE(is_printable_utf8("\xf0\x9f\x98\x80"));  // U+1F600
  EXPECT_TRUE(is_printable_utf8("\xf4\x8f\xbf\xbf"));  // U+10FFFF, the last code point
}

TEST(PrintableUtf8, RefusesControlCharacters) {
  EXPECT_FALSE(is_printable_utf8("a\tb"));
  EXPECT_FALSE(is_printable_utf8("a\rb"));
  EXPECT_FALSE(is_printable_utf8(std::string_view("a\0b", 3)));
  EXPECT_FALSE(is_printable_utf8("\x7f"));
  EXPECT_FALSE(is_printable_utf8("\xc2\x85"));  // U+0085 NEL, a C1 control
  EXPECT_TRUE(is_printable_utf8("\xc2\xa0"));   // U+00A0, just past the C1 block
}

TEST(PrintableUtf8, RefusesMalformedSequences) {
  EXPECT_FALSE(is_printable_utf8("\x80"));              // continuation first
  EXPECT_FALSE(is_printable_utf8("\xc3"));              // truncated
  EXPECT_FALSE(is_printable_utf8("\xe2\x82"));          // truncated
  EXPECT_FALSE(is_printable_utf8("\xc3\x28"));          // bad continuation
  EXPECT_FALSE(is_printable_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(is_printable_utf8("\xe0\x80\xaf"));      // overlong '/'
  EXPECT_FALSE(is_printable_utf8("\xed\xa0\x80"));      // U+D800, a surrogate
  EXPECT_FALSE(is_printable_utf8("\xf4\x90\x80\x80"));  // U+110000
  EXPECT_FALSE(is_printable_utf8("\xff"));
  EXPECT_FALSE(is_printable_utf8("post_righ\x01\xed\x9d\x89\xd8\x9d\x89\xd8\x9ct"));  // the fuzzer's name
}

}  // namespace
}  // namespace ftwire::text
