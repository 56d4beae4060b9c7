#include "text_input.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <system_error>

namespace cellstress::io::detail {

LineReader::LineReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {
  const std::istream::pos_type here = in_.tellg();
  if (here == std::istream::pos_type(-1)) return;
  if (in_.seekg(0, std::ios::end)) size_ = static_cast<std::int64_t>(in_.tellg());
  in_.clear();
  in_.seekg(here);
}

std::int64_t LineReader::remaining_bytes() const {
  if (size_ < 0) return -1;
  const std::istream::pos_type here = in_.tellg();
  return here == std::istream::pos_type(-1) ? -1 : std::max<std::int64_t>(0, size_ - static_cast<std::int64_t>(here));
}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool LineReader::next_content(std::string& line) {
  while (next(line)) {
    std::string_view content = trim(line);
    if (!content.empty() && content.front() != '#') return true;
  }
  return false;
}

void LineReader::fail(const std::string& message) const { throw InputError(name_, line_number_, message); }

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  split_fields(line, fields);
  return fields;
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "find_blank takes the first byte of a word as its lowest");

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// The position of the first blank in [from, size) of text, or size. Eight
// bytes at a time while they are there (a token of a packing file is about
// 18 characters, and this scan is most of reading one): a byte of a word is
// a blank where its XOR with ' ' or '\t' is zero, and the classic zero-byte
// test marks the first zero byte exactly (a false mark only ever lies above
// a true one).
std::size_t find_blank(const char* text, std::size_t from, std::size_t size) {
  constexpr std::uint64_t ones = 0x0101010101010101ull, highs = 0x8080808080808080ull;
  const auto zero_bytes = [](std::uint64_t v) { return (v - ones) & ~v & highs; };
  for (; from + 8 <= size; from += 8) {
    std::uint64_t word;
    std::memcpy(&word, text + from, 8);
    if (const std::uint64_t blanks = zero_bytes(word ^ (' ' * ones)) | zero_bytes(word ^ ('\t' * ones)))
      return from + static_cast<std::size_t>(__builtin_ctzll(blanks)) / 8;  // little-endian: the first byte is lowest
  }
  while (from < size && !is_blank(text[from])) ++from;
  return from;
}

}  // namespace

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && is_blank(line[pos])) ++pos;
    if (pos == line.size()) break;
    const std::size_t end = find_blank(line.data(), pos, line.size());
    fields.push_back(line.substr(pos, end - pos));
    pos = end;
  }
}

std::string_view trim(std::string_view text) {
  const char* blanks = " \t";
  auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  auto last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

std::string quoted(std::string_view text) {
  constexpr std::size_t shown = 40;
  if (text.size() <= shown) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, shown)) + "...'";
}

double parse_real(const LineReader& reader, std::string_view token, const std::string& what) {
  // from_chars rejects a leading '+', which other tools may write.
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  double value = 0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range)
    reader.fail(what + ": " + quoted(token) + " is out of the range of a double");
  if (error != std::errc() || end != digits.data() + digits.size())
    reader.fail(what + ": " + quoted(token) + " is not a number");
  if (!std::isfinite(value)) reader.fail(what + ": " + quoted(token) + " is not finite");
  return value;
}

std::int64_t parse_int(const LineReader& reader, std::string_view token, const std::string& what) {
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) reader.fail(what + ": " + quoted(token) + " is too large");
  if (error != std::errc() || end != digits.data() + digits.size())
    reader.fail(what + ": " + quoted(token) + " is not an integer");
  return value;
}

std::int64_t parse_id(const LineReader& reader, std::string_view token, const std::string& what) {
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error == std::errc() && end == token.data() + token.size()) return value;
  constexpr double exact_limit = 9007199254740992.0;  // 2^53
  double real = parse_real(reader, token, what);
  if (real != std::floor(real) || std::fabs(real) > exact_limit)
    reader.fail(what + ": " + quoted(token) + " is not an integer id");
  return static_cast<std::int64_t>(real);
}

int significant_digits(std::string_view token) {
  int digits = 0, pending_zeros = 0;
  bool leading = true;
  for (char c : token) {
    if (c == 'e' || c == 'E') break;
    if (c < '0' || c > '9') continue;
    if (c == '0') {
      if (!leading) ++pending_zeros;
      continue;
    }
    leading = false;
    digits += pending_zeros + 1;
    pending_zeros = 0;
  }
  // Trailing zeros after a decimal point are significant: "0.50" has 2.
  if (token.find('.') != std::string_view::npos) digits += pending_zeros;
  return digits;
}

std::int64_t parse_count(const LineReader& reader, std::string_view token, const std::string& what,
                         std::int64_t limit) {
  std::int64_t count = parse_int(reader, token, what);
  if (count < 0) reader.fail(what + ": " + quoted(token) + " is negative");
  if (count > limit) reader.fail(what + ": " + quoted(token) + " exceeds the limit of " + std::to_string(limit));
  return count;
}

std::size_t reserve_for_count(std::int64_t count, std::int64_t remaining_bytes) {
  const std::int64_t trusted = std::max<std::int64_t>(1 << 16, remaining_bytes / 2);
  return static_cast<std::size_t>(std::max<std::int64_t>(0, std::min(count, trusted)));
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path, "cannot open file");
  const std::streamoff size = in.tellg();
  std::string text(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) throw InputError(path, "cannot read file");
  return text;
}

}  // namespace cellstress::io::detail
