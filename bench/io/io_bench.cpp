// Speed of the packing readers and the writer on random packings of N
// discs with 2N contacts (about what a jammed frictional packing has),
// from and to memory, so that disc speed does not enter.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <sstream>

#include "cellstress/io/lammps_dump.hpp"
#include "cellstress/io/native_format.hpp"

using namespace cellstress::io;

namespace {

Packing random_packing(std::size_t n) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0, 1);
  Packing p;
  p.box = cellstress::mechanics::Box(std::sqrt(n * M_PI * 1.037 / 0.84), std::sqrt(n * M_PI * 1.037 / 0.84));  // area fraction 0.84, radii in [0.667, 1.333]
  p.has_velocities = true;
  p.has_forces = true;
  for (std::size_t k = 0; k < n; ++k)
    p.discs.push_back({static_cast<std::int64_t>(k + 1), unit(rng) * p.box.lx(), unit(rng) * p.box.ly(), 0.667 + 0.666 * unit(rng),
                       unit(rng), unit(rng), unit(rng)});
  for (std::size_t k = 0; k < 2 * n; ++k) {
    Contact c;
    c.i = k / 2;
    c.j = (k / 2 + 1 + k % 2) % n;
    c.fx = unit(rng);
    c.fy = unit(rng);
    p.contacts.push_back(c);
  }
  return p;
}

std::string native_text(const Packing& p) {
  std::ostringstream out;
  write_native_packing(p, out);
  return out.str();
}

std::string atom_dump_text(const Packing& p) {
  std::ostringstream out;
  out.precision(17);
  out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" << p.discs.size() << "\nITEM: BOX BOUNDS pp pp pp\n0 " << p.box.lx()
      << "\n0 " << p.box.ly() << "\n-0.5 0.5\nITEM: ATOMS id type x y z radius vx vy omegaz\n";
  for (const Disc& d : p.discs)
    out << d.id << " 1 " << d.x << ' ' << d.y << " 0 " << d.r << ' ' << d.vx << ' ' << d.vy << ' ' << d.omega << '\n';
  return out.str();
}

void BM_ReadNative(benchmark::State& state) {
  const std::string text = native_text(random_packing(state.range(0)));
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(read_native_packing(in, "bench"));
  }
  state.SetBytesProcessed(state.iterations() * text.size());
}

void BM_WriteNative(benchmark::State& state) {
  const Packing packing = random_packing(state.range(0));
  for (auto _ : state) {
    std::ostringstream out;
    write_native_packing(packing, out);
    benchmark::DoNotOptimize(out.str().size());
  }
}

void BM_ReadLammpsAtomDump(benchmark::State& state) {
  const std::string text = atom_dump_text(random_packing(state.range(0)));
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(read_lammps_atom_dump(in, "bench"));
  }
  state.SetBytesProcessed(state.iterations() * text.size());
}

}  // namespace

BENCHMARK(BM_ReadNative)->Arg(10000)->Arg(50000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteNative)->Arg(10000)->Arg(50000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadLammpsAtomDump)->Arg(10000)->Arg(50000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
