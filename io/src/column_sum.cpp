#include "column_sum.hpp"

#include <stdexcept>

#include "text_input.hpp"

namespace cellstress::io::detail {

std::vector<SumTerm> parse_sum(std::string_view expression, const std::string& key) {
  std::vector<SumTerm> terms;
  std::string_view rest = trim(expression);
  if (rest.empty()) throw std::invalid_argument("'" + key + "' has no column");
  bool negative = false;
  if (rest.front() == '+' || rest.front() == '-') {
    negative = rest.front() == '-';
    rest.remove_prefix(1);
  }
  while (true) {
    std::size_t end = rest.find_first_of("+-");
    std::string_view name = trim(rest.substr(0, end));
    if (name.empty() || name.find_first_of(" \t") != std::string_view::npos)
      throw std::invalid_argument("'" + key + "=" + std::string(trim(expression)) +
                                  "' is not a signed sum of column names");
    terms.push_back({negative, std::string(name)});
    if (end == std::string_view::npos) return terms;
    negative = rest[end] == '-';
    rest.remove_prefix(end + 1);
  }
}

}  // namespace cellstress::io::detail
