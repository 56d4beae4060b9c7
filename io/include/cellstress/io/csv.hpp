#pragma once
// CsvTable: a comma-separated file with one header line, columns looked up by
// name. Fields are not quoted (no field may contain a comma); surrounding
// spaces and a trailing '\r' are ignored; blank lines are skipped.
//
// Errors are io::InputError naming the file and line:
//   read():     file cannot be opened, no header, duplicate column names,
//               a row with a different number of fields than the header;
//   numbers():  "missing column 'h'" (line 1) or
//               "column 'h': not a number 'abc'" (the offending line).
// Numbers accept what printf("%.17g") writes plus nan/inf in any case.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cellstress::io {

class CsvTable {
 public:
  static CsvTable read(const std::string& path);
  // Parses text as if read from a file named `source` (for messages).
  static CsvTable parse(std::string text, const std::string& source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return row_lines_.size(); }
  bool has_column(const std::string& name) const;

  std::vector<double> numbers(const std::string& column) const;
  std::vector<std::int64_t> integers(const std::string& column) const;
  std::vector<std::string> strings(const std::string& column) const;
  // Input line (1 = header) of data row `row`, for messages.
  long line_of_row(std::size_t row) const { return row_lines_[row]; }

 private:
  std::size_t column_index(const std::string& name) const;
  std::string_view field(std::size_t row, std::size_t column) const;

  std::string source_;
  std::string text_;
  std::vector<std::string> columns_;
  std::vector<long> row_lines_;
  // Field f of row r is text_[starts_[r*C+f], starts_[r*C+f]+lengths_[r*C+f]).
  std::vector<std::uint32_t> starts_;
  std::vector<std::uint32_t> lengths_;
};

// Parses one number field ("1.5", "-2e-3", "nan", "inf"); false if it is not one.
bool parse_number(std::string_view text, double& value);

}  // namespace cellstress::io
