#include "cellstress/io/packing.hpp"

namespace cellstress::io {

const std::string* find_metadata(const Packing& packing, const std::string& key) {
  for (const auto& [k, v] : packing.metadata)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace cellstress::io
