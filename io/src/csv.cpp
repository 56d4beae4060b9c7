#include "cellstress/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "cellstress/io/input_error.hpp"
#include "text_input.hpp"

namespace cellstress::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = char(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = char(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace

bool parse_number(std::string_view text, double& value) {
  text = trim(text);
  bool negative = false;
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  if (text.empty() || text.front() == '+' || text.front() == '-') return false;
  if (equals_ignoring_case(text, "nan")) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (equals_ignoring_case(text, "inf") || equals_ignoring_case(text, "infinity")) {
    value = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return false;
  if (negative) value = -value;
  return true;
}

CsvTable CsvTable::read(const std::string& path) { return parse(detail::read_whole_file(path), path); }

CsvTable CsvTable::parse(std::string text, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  table.text_ = std::move(text);
  if (table.text_.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(source, "file too large (4 GB limit)");
  const std::string_view all(table.text_);
  std::size_t pos = 0;
  long line = 0;
  bool have_header = false;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    ++line;
    const std::string_view row = all.substr(pos, eol - pos);
    const std::size_t row_start = pos;
    pos = eol + 1;
    if (trim(row).empty()) continue;
    if (!have_header) {
      std::size_t start = 0;
      while (true) {
        std::size_t comma = row.find(',', start);
        std::string name(trim(row.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (name.empty()) throw InputError(source, line, "empty column name in header");
        for (const auto& existing : table.columns_)
          if (existing == name) throw InputError(source, line, "duplicate column '" + name + "'");
        table.columns_.push_back(std::move(name));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      have_header = true;
      continue;
    }
    std::size_t start = 0, fields = 0;
    while (true) {
      std::size_t comma = row.find(',', start);
      std::size_t length = (comma == std::string_view::npos ? row.size() : comma) - start;
      ++fields;
      if (fields <= table.columns_.size()) {
        table.starts_.push_back(static_cast<std::uint32_t>(row_start + start));
        table.lengths_.push_back(static_cast<std::uint32_t>(length));
      }
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (fields != table.columns_.size())
      throw InputError(source, line,
                       "expected " + std::to_string(table.columns_.size()) + " fields, found " + std::to_string(fields));
    table.row_lines_.push_back(line);
  }
  if (!have_header) throw InputError(source, "empty file: no header line");
  return table;
}

bool CsvTable::has_column(const std::string& name) const {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

std::size_t CsvTable::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw InputError(source_, 1, "missing column '" + name + "'");
}

std::string_view CsvTable::field(std::size_t row, std::size_t column) const {
  const std::size_t k = row * columns_.size() + column;
  return trim(std::string_view(text_).substr(starts_[k], lengths_[k]));
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
  const std::size_t c = column_index(column);
  std::vector<double> values(rows());
  for (std::size_t r = 0; r < rows(); ++r) {
    if (!parse_number(field(r, c), values[r]))
      throw InputError(source_, row_lines_[r], "column '" + column + "': not a number '" + std::string(field(r, c)) + "'");
  }
  return values;
}

std::vector<std::int64_t> CsvTable::integers(const std::string& column) const {
  const std::size_t c = column_index(column);
  std::vector<std::int64_t> values(rows());
  for (std::size_t r = 0; r < rows(); ++r) {
    std::string_view text = field(r, c);
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, values[r]);
    if (text.empty() || ec != std::errc() || ptr != end)
      throw InputError(source_, row_lines_[r], "column '" + column + "': not an integer '" + std::string(field(r, c)) + "'");
  }
  return values;
}

std::vector<std::string> CsvTable::strings(const std::string& column) const {
  const std::size_t c = column_index(column);
  std::vector<std::string> values(rows());
  for (std::size_t r = 0; r < rows(); ++r) values[r] = std::string(field(r, c));
  return values;
}

}  // namespace cellstress::io
