/// ftwire::text CSV helpers: the cell split every recording reader uses, and the indexed x/y/z
/// column lookup (markers m<k>_*, curve points p<k>_*).
#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/text/csv.hpp"

namespace ftwire::text {
namespace {

TEST(SplitCsvRow, CellsCrAndBlanks) {
  EXPECT_EQ(split_csv_row("a,b,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_csv_row("1.5,2 ,3\r"), (std::vector<std::string>{"1.5", "2", "3"})) << "CRLF and a blank";
  EXPECT_EQ(split_csv_row("x"), (std::vector<std::string>{"x"}));
}

TEST(SplitCsvRow, EmptyCellsKeepTheirPlace) {
  EXPECT_EQ(split_csv_row("a,,c"), (std::vector<std::string>{"a", "", "c"}));
  EXPECT_EQ(split_csv_row("a,b,").size(), 3u) << "a trailing comma is an empty last cell, not nothing";
  EXPECT_EQ(split_csv_row(",").size(), 2u);
  EXPECT_EQ(split_csv_row("").size(), 1u);
}

TEST(IndexedXyzColumns, InOrderUpToTheFirstIncompleteTriple) {
  const auto col = csv_columns(split_csv_row("sample,m0_x,m0_y,m0_z,p0_x,m1_z,m1_y,m1_x,m2_x,m2_y"));
  const auto m = indexed_xyz_columns(col, "m");
  ASSERT_EQ(m.size(), 2u) << "m2 has no z column";
  EXPECT_EQ(m[0], (std::array<std::size_t, 3>{1, 2, 3}));
  EXPECT_EQ(m[1], (std::array<std::size_t, 3>{7, 6, 5})) << "x, y, z whatever the header order";
  EXPECT_TRUE(indexed_xyz_columns(col, "p").empty()) << "p0 has only x";
  EXPECT_TRUE(indexed_xyz_columns(col, "q").empty());
}

TEST(IndexedXyzColumns, AGapEndsTheList) {
  const auto col = csv_columns(split_csv_row("m0_x,m0_y,m0_z,m2_x,m2_y,m2_z"));
  EXPECT_EQ(indexed_xyz_columns(col, "m").size(), 1u) << "m1 missing: m2 is not reached";
}

TEST(ExactInteger, IntegralAndWithinTwoToThe53) {
  EXPECT_EQ(exact_integer(0.0), 0);
  EXPECT_EQ(exact_integer(-17.0), -17);
  EXPECT_EQ(exact_integer(9007199254740992.0), 9007199254740992LL);
  EXPECT_FALSE(exact_integer(2.5));
  EXPECT_FALSE(exact_integer(1e30)) << "a cast to int64 would be undefined";
  EXPECT_FALSE(exact_integer(-1e19));
  EXPECT_FALSE(exact_integer(std::nan("")));
  EXPECT_FALSE(exact_integer(HUGE_VAL));
}

}  // namespace
}  // namespace ftwire::text
