#pragma once
// The one place where the solver's state meets the io data model.
//
// to_packing: discs in id order (wrapped into the box), velocities and spins,
// every pair with a repulsive normal force (fn > 0) as a contact with its
// image shift, total force on i from j and contact point, plus the
// metadata records that say how the packing was made (parameters, seed,
// version, final phi and stress, steps, wall time, stop reason, inertial
// number and kinetic/elastic energy ratio reached; the last polish's
// residuals and sliding contacts; the rigidity analysis when given).
// start_from_packing: a packing read from a file as a start for compress.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cellstress/io/packing.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/rigidity.hpp"

namespace cellstress::solver {

struct RunRecord {
  double wall_seconds = 0;
  int threads = 1;
  std::string start;  // "random" or the --from path
  std::optional<RigidityReport> rigidity;  // of the final state, when analysed
};

io::Packing to_packing(const Compression& run, const RunRecord& record);
StartDiscs start_from_packing(const io::Packing& packing);

// Parameters as (key, value) records, values with 17 significant digits;
// keys are the compress option names.
std::vector<std::pair<std::string, std::string>> parameter_records(const Params& params);

}  // namespace cellstress::solver
