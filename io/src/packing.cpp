#include "cellstress/io/packing.hpp"

namespace cellstress::io {

double distance_inside(const mechanics::Box& box, BoxFace face, double x, double y) {
  switch (face) {
    case BoxFace::xlo: return x;
    case BoxFace::xhi: return box.lx() - x;
    case BoxFace::ylo: return y;
    case BoxFace::yhi: return box.ly() - y;
  }
  return 0;
}

const std::string* find_metadata(const Packing& packing, const std::string& key) {
  for (const auto& [k, v] : packing.metadata)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace cellstress::io
