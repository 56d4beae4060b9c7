#include "cellstress/io/content_hash.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

using namespace cellstress::io;

TEST(ContentHash, IsXxh3Of64BitsSpelledAsSixteenHexDigits) {
  // XXH3-64 of no bytes (seed 0): the reference value of the xxHash test suite.
  EXPECT_EQ(content_hash(""), 0x2d06800538d394c2u);
  EXPECT_EQ(hash_text(0x2d06800538d394c2u), "2d06800538d394c2");
  EXPECT_EQ(hash_text(0xabu), "00000000000000ab");  // leading zeros kept
}

TEST(ContentHash, PiecesHashAsTheWhole) {
  std::string bytes;
  for (int i = 0; i < 100000; ++i) bytes += std::to_string(i * 7919 % 1000) + (i % 13 ? ',' : '\n');
  ContentHash pieces;
  for (std::size_t at = 0; at < bytes.size(); at += 1000 + at % 777)
    pieces.add(std::string_view(bytes).substr(at, 1000 + at % 777));
  EXPECT_EQ(pieces.value(), content_hash(bytes));
  std::istringstream stream(bytes);
  EXPECT_EQ(content_hash(stream, "s"), content_hash(bytes));
  EXPECT_NE(content_hash(bytes.substr(0, bytes.size() - 1)), content_hash(bytes));
}

TEST(ContentHash, TextReadsBackExactlyAndNothingElse) {
  for (const std::uint64_t h : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{0xffffffffffffffff}, content_hash("x")})
    EXPECT_EQ(parse_hash_text(hash_text(h)), h);
  for (const char* bad : {"", "2d06800538d394c", "2d06800538d394c2a", "2D06800538D394C2", "2d06800538d394cg", " d06800538d394c2",
                          "-d06800538d394c2"})
    EXPECT_FALSE(parse_hash_text(bad)) << bad;
}
