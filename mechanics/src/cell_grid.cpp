#include "cellstress/mechanics/cell_grid.hpp"

namespace cellstress::mechanics {

void CellGrid::sort_into_cells() {
  start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  for (std::size_t c : cell_of_) ++start_[c + 1];
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  members_.resize(cell_of_.size());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < cell_of_.size(); ++k) members_[fill[cell_of_[k]]++] = k;
}

}  // namespace cellstress::mechanics
