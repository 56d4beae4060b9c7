#include "text_input.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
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

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    if (pos == line.size()) break;
    std::size_t end = pos;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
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
