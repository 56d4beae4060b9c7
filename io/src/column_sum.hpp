#pragma once
// Column expressions of the contact mappings (private to io): "NAME",
// "-NAME", "NAME+NAME-NAME", ... (see io::parse_contact_columns).

#include <string>
#include <string_view>
#include <vector>

namespace cellstress::io::detail {

struct SumTerm {
  bool negative = false;
  std::string column;
};

// The terms of `expression`; std::invalid_argument naming `key` when it is
// not a signed sum of column names.
std::vector<SumTerm> parse_sum(std::string_view expression, const std::string& key);

}  // namespace cellstress::io::detail
