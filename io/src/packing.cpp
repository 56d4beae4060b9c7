#include "cellstress/io/packing.hpp"

#include <utility>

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

namespace {
constexpr std::pair<BoxFace, const char*> face_names[] = {
    {BoxFace::xlo, "xlo"}, {BoxFace::xhi, "xhi"}, {BoxFace::ylo, "ylo"}, {BoxFace::yhi, "yhi"}};
}  // namespace

const char* face_name(BoxFace face) {
  for (const auto& [f, name] : face_names)
    if (f == face) return name;
  return "?";
}

std::optional<BoxFace> face_named(std::string_view name) {
  for (const auto& [face, n] : face_names)
    if (name == n) return face;
  return std::nullopt;
}

const std::string* find_metadata(const Packing& packing, const std::string& key) {
  for (const auto& [k, v] : packing.metadata)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace cellstress::io
