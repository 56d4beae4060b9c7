#pragma once
// Physical and protocol parameters of a compression run, their defaults
// (reasons in docs/solver.md) and their validation.
//
// Units: mean radius rbar = 1 is the length unit, the disc material density
// (mass per unit area) is `density`, and stiffnesses are in force per length.
// Only ratios matter physically (kn sets the force scale, Sigma_c = 1e-5 kn).

#include <cstdint>
#include <string>

namespace cellstress::solver {

enum class Protocol { iso, aniso };

std::string to_string(Protocol protocol);
Protocol protocol_from_string(const std::string& name);  // throws std::invalid_argument

struct Params {
  Protocol protocol = Protocol::iso;
  double mu = 0.5;              // Coulomb friction coefficient, |ft| <= mu fn
  long n_discs = 1000;          // N
  std::uint64_t seed = 1;       // random start (centres and radii)

  // Contact law.
  double kn = 1e7;              // normal spring stiffness
  double kt_over_kn = 2.0 / 7;  // tangential spring stiffness kt = kt_over_kn * kn
  double restitution = 0.2;     // normal restitution of a binary collision (sets the dashpot)
  double local_damping = 0.0;   // Cundall non-viscous damping coefficient alpha in [0, 1)
  double drag = 0.001;          // background viscous drag rate, in units of sqrt(kn / m_mean)
  double density = 1.0;         // mass per unit area (2D discs: m = density * pi r^2)

  // Start.
  double phi0 = 0.7;            // area fraction of the random start
  double r_min = 0.667, r_max = 1.333;  // radii uniform in [r_min, r_max]

  // Integration and neighbour search.
  double dt_fraction = 0.04;    // dt = dt_fraction * t_c, t_c = pi sqrt(m_eff,min / kn)
  double skin = 0.3;            // Verlet skin, in rbar

  // Compression control (strain rates in 1/time).
  double strain_rate = 0.0;     // > 0: fixed compression rate in the loading phase; 0: adaptive
  double max_strain_per_step = 1e-5;  // adaptive rate cap while the packing is a gas
  double inertial_number = 1e-3;      // target inertial number when the driven stress reaches Sigma_c
  double hold_target = 1.3;     // servo target, in units of Sigma_c, after loading
  double hold_band = 0.25;      // box held still while |S/Sigma_c - hold_target| < hold_band

  // Stop criteria (reduced by kn and rbar).
  double sigma_c_over_kn = 1e-5;  // driven stress to reach
  double ek_over_kn = 1e-17;      // kinetic energy per disc below which the packing is stable
  long max_steps = 0;             // > 0: stop after this many steps and write the state

  // Static-equilibrium polish in the stop criterion (compression.hpp).
  bool polish = true;                // stable only after a converged polish
  double polish_tolerance = 1e-9;    // residual (net force / mean contact force) to reach
  double polish_at_ek_over_kn = 0;   // > 0: polish early, once Ek per disc < this * kn, then confirm
  double confirm_crossings = 5;      // confirmation window, in sound-crossing times of the box
  long polish_attempts_at_rest = 12;  // windows at rest from a failed polish on before it stops unpolished
  int polish_max_iterations = 50;    // Newton iterations of one polish before it gives up

  double kt() const { return kt_over_kn * kn; }
  double sigma_c() const { return sigma_c_over_kn * kn; }
};

// The stability limit on dt_fraction: the velocity-Verlet limit is omega dt < 2;
// a disc with up to six stiffest neighbours has omega up to about
// sqrt(6) * omega_pair, omega_pair * t_c = pi, so dt must stay below
// 2 / (pi sqrt 6) t_c ~= 0.26 t_c; 0.2 t_c leaves a margin.
inline constexpr double max_dt_fraction = 0.2;
// A linear dashpot whose force is cut at zero cannot give a restitution
// below exp(-2) (critical damping).
inline constexpr double min_restitution = 0.1353352832366127;

// The engine's neighbour list holds disc indices in 32 bits.
inline constexpr long max_discs = 2147483647;
// Memory a run takes at least per disc: the engine's state and neighbour
// list (resident size of compress at N = 20,000 to 80,000 during the
// dynamics, 780 bytes a disc); the polish and the rigidity rank take more.
inline constexpr double min_bytes_per_disc = 780;

// Throws std::invalid_argument naming the parameter and the allowed range.
void validate(const Params& params);

}  // namespace cellstress::solver
