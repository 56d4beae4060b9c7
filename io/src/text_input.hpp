#pragma once
// Line-oriented text input shared by the packing readers (private to io).
// LineReader hands out lines with their 1-based numbers; the parse_* helpers
// turn one token into a number or throw InputError naming the file, the
// line and the column that was being read.

#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "cellstress/io/input_error.hpp"

namespace cellstress::io::detail {

class LineReader {
 public:
  LineReader(std::istream& in, std::string name);

  // Reads the next line into `line` (without the end of line, a trailing
  // '\r' removed). Returns false at the end of the input.
  bool next(std::string& line);
  // Like next(), but skips blank lines and lines whose first non-blank
  // character is '#'.
  bool next_content(std::string& line);

  long line_number() const { return line_number_; }  // of the last line read; 0 before any
  // Bytes left to read, or -1 when the input cannot tell (not seekable).
  std::int64_t remaining_bytes() const;
  const std::string& name() const { return name_; }

  // InputError at the last line read.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::istream& in_;
  std::int64_t size_ = -1;  // of the whole input, -1 if unknown
  std::string name_;
  long line_number_ = 0;
};

// The bytes of a whole file; an InputError naming it when it cannot be
// opened or read.
std::string read_whole_file(const std::string& path);

// Splits on spaces and tabs; the views point into `line`. The second form
// reuses `fields` (no allocation once it has grown).
std::vector<std::string_view> split_fields(std::string_view line);
void split_fields(std::string_view line, std::vector<std::string_view>& fields);
std::string_view trim(std::string_view text);

// A finite real number; `what` names the quantity in the message.
double parse_real(const LineReader& reader, std::string_view token, const std::string& what);
// A decimal integer that fits in int64.
std::int64_t parse_int(const LineReader& reader, std::string_view token, const std::string& what);
// An id: an integer, or a real with an exact integer value (tools that
// store ids as reals may print "12.0"; a value beyond 2^53 is refused since
// it may have been rounded).
std::int64_t parse_id(const LineReader& reader, std::string_view token, const std::string& what);
// A count in [0, limit].
std::int64_t parse_count(const LineReader& reader, std::string_view token, const std::string& what,
                         std::int64_t limit);

// Upper bound for counts read from headers: far above any real packing,
// low enough that count arithmetic cannot overflow. Memory is never
// reserved from a count alone (see reserve_for_count).
constexpr std::int64_t max_count = std::int64_t{1} << 40;
// How many elements to reserve for a claimed count of rows: the claim is
// trusted up to a size that is cheap to allocate, or, when the input's
// remaining size is known (remaining_bytes >= 0), up to the number of lines
// it can still hold (every row takes at least two bytes).
std::size_t reserve_for_count(std::int64_t count, std::int64_t remaining_bytes = -1);

// Number of significant digits written in a decimal real ("0.00120" -> 3,
// "1.5e-3" -> 2): tells how precisely a tool printed its numbers.
int significant_digits(std::string_view token);

std::string quoted(std::string_view text);  // 'text', shortened if very long

}  // namespace cellstress::io::detail
