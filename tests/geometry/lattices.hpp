#pragma once
// Packings with known cells, built in memory for the geometry tests.
// Discs carry ids 0..N-1 in construction order; positions are wrapped into
// the box. None carries forces: contacts come from overlaps.

#include <cstdint>
#include <vector>

#include "cellstress/io/packing.hpp"

namespace cellstress::testing {

// Triangular lattice of spacing a, nx discs per row, ny rows (ny even),
// radius r (a < 2r < sqrt(3) a), everything moved by (shift_x, shift_y).
io::Packing hexagonal_lattice(int nx, int ny, double a, double r, double shift_x = 0, double shift_y = 0);

// Square lattice of spacing a, radius r (a < 2r < sqrt(2) a).
io::Packing square_lattice(int nx, int ny, double a, double r);

// Centred rectangular lattice: rows of spacing b along x, ny rows (even) at
// height c, odd rows moved by b/2; radius r with overlaps along the rows and
// the diagonals only. Cells are isosceles triangles of base b, height c.
io::Packing centred_rectangular_lattice(int nx, int ny, double b, double c, double r);

// Elongated triangular tiling: strips of squares and of equilateral
// triangles alternate; 4 rows per period, nx discs per row, spacing a.
io::Packing square_triangle_tiling(int nx, int periods, double a, double r);

// A triangular lattice of spacing 1 with random jitter of each centre
// (uniform in [-jitter, jitter]^2) and random radii in [r_min, r_max]:
// cells of many orders, and rattlers.
io::Packing jittered_packing(int nx, int ny, double jitter, double r_min, double r_max, std::uint64_t seed);

// Tilted boxes (box vectors (lx, 0) and (xy, ly)). Row j of nx sites lies
// at height j * sqrt(3)/2 * a, moved along x by j * xy / ny, so that row ny
// is row 0 moved by the box vector (xy, ly): with xy = ny a / 2 the sites
// are the triangular lattice of spacing a.
io::Packing tilted_hexagonal_lattice(int nx, int ny, double a, double r);
// The sites of spacing 1 with any tilt xy (close to ny/2 keeps neighbouring
// rows staggered), jittered and with random radii as jittered_packing.
io::Packing tilted_jittered_packing(int nx, int ny, double xy, double jitter, double r_min, double r_max,
                                    std::uint64_t seed);

// The same discs (the same points of the plane) in another box, wrapped
// into it by Box::wrap.
io::Packing in_box(const io::Packing& packing, const mechanics::Box& box);

// The packing without the discs at the given indices (ids kept).
io::Packing remove_discs(const io::Packing& packing, std::vector<std::size_t> indices);

}  // namespace cellstress::testing
