// solver_bench: throughput of the engine on a fixed-rate dense compression,
// the same run as examples/lammps/in.fixed-rate with fix deform (used by
// bench/solver_vs_lammps.sh).
//
//   solver_bench START.packing STEPS ERATE THREADS [iso|aniso]
//       runs STEPS steps at true strain rate ERATE from the packing (compress's
//       default parameters, mu from the packing's metadata or 0.5) and prints
//       "disc-steps/s R", the final phi, the neighbour-list rebuilds and the
//       listed pairs and contacts per disc.
//   solver_bench --lammps-data START.packing OUT.data
//       writes the packing as a LAMMPS data file (atom_style sphere, 2d).

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "cellstress/io/lammps_data.hpp"
#include "cellstress/io/read_packing.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/packing_adapter.hpp"

using namespace cellstress;

int main(int argc, char** argv) {
  try {
    if (argc == 4 && std::string(argv[1]) == "--lammps-data") {
      const io::Packing p = io::read_packing_file(argv[2], io::ReadOptions{});
      io::save_lammps_data(p, solver::Params{}.density, std::string("start packing ") + argv[2], argv[3]);
      return 0;
    }
    if (argc < 5) {
      std::cerr << "usage: solver_bench START.packing STEPS ERATE THREADS [iso|aniso]\n"
                   "       solver_bench --lammps-data START.packing OUT.data\n";
      return 2;
    }
    const io::Packing packing = io::read_packing_file(argv[1], io::ReadOptions{});
    const long steps = std::atol(argv[2]);
    const double erate = std::atof(argv[3]);
    omp_set_num_threads(std::atoi(argv[4]));
    solver::Params params;
    if (const std::string* mu = io::find_metadata(packing, "mu")) params.mu = std::stod(*mu);
    const bool iso = argc < 6 || std::string(argv[5]) == "iso";
    solver::Compression run(params, solver::start_from_packing(packing));
    solver::Engine engine = run.engine();
    const double scale = std::exp(-erate * engine.settings().dt);  // fix deform trate: L(t) = L0 exp(-erate t)
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) engine.step(iso ? scale : 1.0, scale);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double area = 0;
    for (double r : engine.r()) area += M_PI * r * r;
    const double n = static_cast<double>(engine.size());
    std::printf("disc-steps/s %.4g wall %.3f steps %ld N %zu threads %d phi %.5f rebuilds %ld pairs/disc %.2f "
                "contacts/disc %.2f\n",
                steps * n / wall, wall, steps, engine.size(), omp_get_max_threads(), area / (engine.lx() * engine.ly()),
                engine.rebuilds(), static_cast<double>(engine.pair_count()) / n,
                static_cast<double>(engine.totals().contacts) / n);
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "solver_bench: " << error.what() << "\n";
    return 1;
  }
}
