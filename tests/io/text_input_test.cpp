// split_fields: the fields of a line separated by runs of spaces and tabs,
// at every position the eight-byte scan can meet a blank.
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "text_input.hpp"

using cellstress::io::detail::split_fields;

namespace {

// The fields, split one character at a time.
std::vector<std::string_view> split_slowly(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    std::size_t end = pos;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
    if (end > pos) fields.push_back(line.substr(pos, end - pos));
    pos = end;
  }
  return fields;
}

}  // namespace

TEST(SplitFields, SpacesAndTabsSeparateOtherBytesDoNot) {
  const std::vector<std::string_view> expected = {"0.98210777365395030", "-1e-300", "\r\x80\xff\x08\x0a\x1f!\x21",
                                                  "x"};
  EXPECT_EQ(split_fields("  0.98210777365395030\t-1e-300 \t \r\x80\xff\x08\x0a\x1f!\x21\tx\t"), expected);
  EXPECT_TRUE(split_fields("").empty());
  EXPECT_TRUE(split_fields(" \t  \t\t        ").empty());
}

TEST(SplitFields, ABlankAtEveryPositionOfTheFirstThreeWords) {
  // A token of 1 to 23 characters, then a blank, then more: the blank lands
  // at every byte of the first, second and third eight-byte word.
  for (const char blank : {' ', '\t'})
    for (std::size_t length = 1; length <= 23; ++length) {
      const std::string token(length, 'a' + static_cast<char>(length % 26));
      const std::string line = token + blank + "1234567890123456" + blank + token;
      const std::vector<std::string_view> fields = split_fields(line);
      ASSERT_EQ(fields.size(), 3u) << line;
      EXPECT_EQ(fields[0], token);
      EXPECT_EQ(fields[1], "1234567890123456");
      EXPECT_EQ(fields[2], token);
      EXPECT_EQ(fields, split_slowly(line)) << line;
    }
}
