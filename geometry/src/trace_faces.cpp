#include "cellstress/geometry/embedding.hpp"

namespace cellstress::geometry {

Faces trace_faces(const Embedding& em, const std::vector<ContactEdge>& edges) {
  const std::size_t n_half = em.n_half_edges();
  constexpr std::size_t unvisited = static_cast<std::size_t>(-1);
  Faces faces;
  faces.face_of.assign(n_half, unvisited);
  faces.source_image.resize(n_half);
  faces.walk.reserve(n_half);
  // Cells have at least 3 edges but for rare ones.
  faces.face_start.reserve(n_half / 3 + 2);
  faces.net_image.reserve(n_half / 3 + 1);
  faces.face_start.push_back(0);
  for (std::size_t first = 0; first < n_half; ++first) {
    if (faces.face_of[first] != unvisited) continue;
    const std::size_t f = faces.n_faces();
    mechanics::Image image;
    std::size_t h = first;
    do {
      faces.face_of[h] = f;
      faces.source_image[h] = image;
      faces.walk.push_back(h);
      image = image + em.shift(edges, h);
      h = em.ccw_prev(Embedding::twin(h));
    } while (h != first);
    faces.net_image.push_back(image);
    faces.face_start.push_back(faces.walk.size());
  }
  return faces;
}

}  // namespace cellstress::geometry
