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
// springs_from_contact_forces: the tangential spring elongations that give
// the engine's contacts the tangential forces the packing lists (the
// history a file does not carry otherwise).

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
// For each pair of the engine (started from `packing`, pair order of
// Engine::pairs()) in contact: xi = -(f . t) / kt, with f the packing's
// listed force on the pair's first disc and t the pair's tangent, the
// static sticking spring of that force; 0 for a pair the packing does not
// list, or when the packing has no forces. A listed contact is matched by
// its two discs' ids and its branch vector (to 1e-6 mean radii, so that
// contacts with one neighbour through different images stay apart).
// `matched` (optional) gets the number of pairs given a spring.
std::vector<double> springs_from_contact_forces(const Engine& engine, const io::Packing& packing,
                                                std::size_t* matched = nullptr);

// Parameters as (key, value) records, values with 17 significant digits;
// keys are the compress option names.
std::vector<std::pair<std::string, std::string>> parameter_records(const Params& params);

}  // namespace cellstress::solver
