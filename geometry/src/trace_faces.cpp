#include "cellstress/geometry/embedding.hpp"

namespace cellstress::geometry {

std::size_t Embedding::ccw_prev(std::size_t h) const {
  const std::size_t g = source[h];
  const std::size_t pos = ring_position[h];
  return ring[pos == ring_start[g] ? ring_start[g + 1] - 1 : pos - 1];
}

Faces trace_faces(const Embedding& em) {
  const std::size_t n_half = em.n_half_edges();
  constexpr std::size_t unvisited = static_cast<std::size_t>(-1);
  Faces faces;
  faces.face_of.assign(n_half, unvisited);
  faces.walk_index.resize(n_half);
  faces.walk.reserve(n_half);
  faces.walk_image.reserve(n_half);
  faces.face_start.push_back(0);
  for (std::size_t first = 0; first < n_half; ++first) {
    if (faces.face_of[first] != unvisited) continue;
    const std::size_t f = faces.n_faces();
    Image image;
    std::size_t h = first;
    do {
      faces.face_of[h] = f;
      faces.walk_index[h] = faces.walk.size();
      faces.walk.push_back(h);
      faces.walk_image.push_back(image);
      image = image + em.shift[h];
      h = em.ccw_prev(Embedding::twin(h));
    } while (h != first);
    faces.net_image.push_back(image);
    faces.face_start.push_back(faces.walk.size());
  }
  return faces;
}

}  // namespace cellstress::geometry
