// format_double, the one text form of a double in every output: it reads
// back bit for bit, with the fewest significant digits that do (the oracle:
// printf's %.*e tried at every precision), over random bit patterns and the
// values outputs are full of.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include "vsnet/common/format_double.h"

namespace {

// Significant digits of a decimal text ("-1.250e-05" -> 3).
int significant_digits(const std::string& s) {
  std::string digits;
  for (char c : s) {
    if (c == 'e') break;
    if (c >= '0' && c <= '9') digits += c;
  }
  const std::size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  const std::size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The fewest significant digits with which printf's %.*e reads back as x,
// and that text.
std::pair<int, std::string> fewest_digits(double x) {
  char buf[64];
  for (int p = 1;; ++p) {
    std::snprintf(buf, sizeof buf, "%.*e", p - 1, x);
    if (same_bits(std::strtod(buf, nullptr), x)) return {p, buf};
  }
}

// Reads back bit for bit, with the fewest significant digits; a whole number
// may instead be written out in full where that is no longer
// ("1294536631580698607616" for 1.2945366315806986e+21).
void expect_shortest_round_trip(double x) {
  const std::string text = vsnet::format_double(x);
  ASSERT_TRUE(same_bits(std::strtod(text.c_str(), nullptr), x)) << text;
  const auto [fewest, scientific] = fewest_digits(x);
  const bool whole = text.find_first_of(".e") == std::string::npos;
  if (whole && significant_digits(text) > fewest)
    EXPECT_LE(text.size(), scientific.size()) << text << " vs " << scientific;
  else
    EXPECT_EQ(significant_digits(text), fewest) << text << " vs " << scientific;
}

TEST(FormatDouble, RandomBitPatternsReadBackWithTheFewestDigits) {
  std::mt19937_64 rng(20261216);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    expect_shortest_round_trip(x);
  }
}

TEST(FormatDouble, OutputValuesReadBackWithTheFewestDigits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> metres(-2.0, 2.0);
  for (int i = 0; i < 20000; ++i) expect_shortest_round_trip(metres(rng));
  for (double x : {0.0, -0.0, 0.001, 0.02, 0.1034, -0.7854, 1e-4, 1e5, 1e6, 30.0, 50000000.0,
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min()})
    expect_shortest_round_trip(x);
}

TEST(FormatDouble, SpellingsOutputsDependOn) {
  EXPECT_EQ(vsnet::format_double(0.05), "0.05");
  EXPECT_EQ(vsnet::format_double(30), "30");
  EXPECT_EQ(vsnet::format_double(-0.0), "-0");
  EXPECT_EQ(vsnet::format_double(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(vsnet::format_double(1e-4), "1e-04");  // the shorter of 0.0001 and 1e-04
  EXPECT_EQ(vsnet::format_double(std::numeric_limits<double>::infinity()), "inf");
  std::string row = "t=";
  vsnet::append_double(row, 0.25);
  EXPECT_EQ(row, "t=0.25");
}

}  // namespace
