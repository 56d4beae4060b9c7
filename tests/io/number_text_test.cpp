// write_shortest must spell every double exactly as std::to_chars does (the
// tables are byte-identical to those written with it) and read back to the
// same double; write_integer as std::to_chars on integers.
#include "cellstress/io/number_text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cellstress/io/csv.hpp"

namespace cellstress::io {
namespace {

std::string shortest(double x) {
  char text[number_text_room];
  return {text, write_shortest(text, x)};
}

std::string standard(double x) {
  char text[64];
  return {text, std::to_chars(text, text + sizeof text, x).ptr};
}

std::uint64_t bits_of(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

double from_bits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// Same text as std::to_chars, at most 24 characters, and std::from_chars
// gives back the same bits. Counts mismatches so that a failure shows a few
// examples, not millions.
struct Checker {
  int failures = 0;
  void check(double x) {
    const std::string text = shortest(x);
    const bool same_text = text == standard(x);
    double back = 0;
    const auto parsed = std::from_chars(text.data(), text.data() + text.size(), back);
    const bool same_value = parsed.ec == std::errc() && parsed.ptr == text.data() + text.size() &&
                            bits_of(back) == bits_of(x);
    if ((!same_text || !same_value || text.size() > 24) && ++failures <= 10)
      ADD_FAILURE() << "bits " << std::hex << bits_of(x) << ": wrote '" << text << "', std::to_chars '"
                    << standard(x) << "'";
  }
};

TEST(NumberText, HandPickedValuesAreSpelledAsStdToChars) {
  EXPECT_EQ(shortest(0.0), "0");
  EXPECT_EQ(shortest(-0.0), "-0");
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(0.99), "0.99");
  EXPECT_EQ(shortest(1e-5), "1e-05");
  EXPECT_EQ(shortest(2.5e-05), "2.5e-05");
  EXPECT_EQ(shortest(0.0001), "1e-04");
  EXPECT_EQ(shortest(0.001), "0.001");
  EXPECT_EQ(shortest(0.00012), "0.00012");
  EXPECT_EQ(shortest(100000.0), "1e+05");
  EXPECT_EQ(shortest(123456.0), "123456");
  EXPECT_EQ(shortest(1200000.0), "1200000");
  EXPECT_EQ(shortest(1e22), "1e+22");
  EXPECT_EQ(shortest(-1.5), "-1.5");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");  // 17 digits needed
  EXPECT_EQ(shortest(1152921504606846976.0), "1152921504606846976");  // 2^60, exact
  EXPECT_EQ(shortest(5e-324), "5e-324");
  EXPECT_EQ(shortest(1.7976931348623157e308), "1.7976931348623157e+308");
  Checker checker;
  for (double x : {0.0, -0.0, 1.0, -1.0, 0.1, 0.3, 1e-5, 1e15, 1e16, 1e17, 1e21, 1e22, 1e23, 9007199254740993.0,
                   123456789012345678e4, 2.2250738585072014e-308, 2.2250738585072009e-308, 1e-300, 1e300, 1e100,
                   1e-100, 1e99, 1e-99, std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon()})
    checker.check(x);
  EXPECT_EQ(checker.failures, 0);
}

TEST(NumberText, InfinityAsStdToCharsAndNanAlwaysPlain) {
  EXPECT_EQ(shortest(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortest(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(shortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(shortest(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(shortest(std::numeric_limits<double>::signaling_NaN()), "nan");
  EXPECT_EQ(shortest(from_bits(0xfff0000000000001ull)), "nan");
}

TEST(NumberText, RandomBitPatternsOverEveryExponentMatchStdToChars) {
  std::mt19937_64 random(20261212);
  Checker checker;
  for (int k = 0; k < 2000000; ++k) {
    const double x = from_bits(random());
    if (!std::isnan(x)) checker.check(x);
  }
  // Subnormals and the smallest normals.
  for (int k = 0; k < 200000; ++k) checker.check(from_bits(random() >> (12 + random() % 52)));
  EXPECT_EQ(checker.failures, 0);
}

TEST(NumberText, DecimalLookingValuesAndIntegersMatchStdToChars) {
  std::mt19937_64 random(7);
  Checker checker;
  for (int k = 0; k < 500000; ++k) {
    // Short decimals d * 10^e, both signs: the fixed-versus-exponent choice.
    const double decimal = static_cast<double>(random() % 1000000) * std::pow(10.0, static_cast<int>(random() % 60) - 30);
    checker.check(random() % 2 ? decimal : -decimal);
    // Integers of every length, including above 2^53 (written exactly).
    checker.check(static_cast<double>(random() >> (random() % 64)));
    // Uniform in [0, 1000): the positions, areas and stresses of the tables.
    checker.check(std::ldexp(static_cast<double>(random() >> 11), -53) * 1000.0);
  }
  for (int e = -325; e <= 308; ++e) {
    const double power = std::pow(10.0, e);
    checker.check(power);
    checker.check(std::nextafter(power, 0.0));
    checker.check(std::nextafter(power, 2 * power));
  }
  EXPECT_EQ(checker.failures, 0);
}

TEST(NumberText, TheCsvReaderReadsBackTheSameDoubles) {
  std::mt19937_64 random(11);
  std::vector<double> values = {0.0, -0.0, 0.1, 1e-5, 1e22, 5e-324, -1.7976931348623157e308, 1152921504606846976.0};
  for (int k = 0; k < 20000; ++k) {
    const double x = from_bits(random());
    if (std::isfinite(x)) values.push_back(x);
  }
  std::string text = "value\n";
  for (double x : values) text += shortest(x) + "\n";
  const std::vector<double> back = CsvTable::parse(text, "shortest.csv").numbers("value");
  ASSERT_EQ(back.size(), values.size());
  int different = 0;
  for (std::size_t k = 0; k < values.size(); ++k) different += bits_of(back[k]) != bits_of(values[k]);
  EXPECT_EQ(different, 0);
}

TEST(NumberText, IntegersMatchStdToChars) {
  std::vector<std::int64_t> values = {0, 1, -1, 9, 10, -10, std::numeric_limits<std::int64_t>::max(),
                                      std::numeric_limits<std::int64_t>::min()};
  std::int64_t power = 1;  // 10^0 to 10^18, each digit count's edges
  for (int k = 0; k <= 18; ++k, power *= k <= 18 ? 10 : 1)
    for (std::int64_t v : {power - 1, power, power + 1}) {
      values.push_back(v);
      values.push_back(-v);
    }
  std::mt19937_64 random(3);
  for (int k = 0; k < 100000; ++k) values.push_back(static_cast<std::int64_t>(random() >> (random() % 64)));
  for (std::int64_t v : values) {
    char ours[number_text_room], theirs[32];
    const std::string written(ours, write_integer(ours, v));
    ASSERT_EQ(written, std::string(theirs, std::to_chars(theirs, theirs + sizeof theirs, v).ptr));
  }
}

}  // namespace
}  // namespace cellstress::io
