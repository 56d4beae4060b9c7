#pragma once
// Static-equilibrium polish: Newton steps on the contact network's stiffness
// matrix, factorised with CHOLMOD, from a near-stable engine state.
//
// Input: an Engine whose pair list and springs describe a near-static
// packing (box held fixed). Unknowns: dx, dy, dtheta of every backbone disc
// (backbone.hpp); rattlers are pinned where they are. The static contact
// law is the engine's at zero velocity: fn = kn delta; the trial spring is
// xi = xi_0 + the tangential relative displacement since the start; within
// Coulomb the contact sticks, ft = -kt xi; beyond it it slides, ft = s mu fn
// along the trial direction s, with no tangential stiffness (the engine's
// return map, at every iterate: contacts start and stop sliding as the
// iteration goes, and every contact satisfies Coulomb). A pair that comes
// into contact during the polish has xi = 0 (as the engine would give it).
//
// Each iteration assembles K = kn w w^T - (fn / |d|) w_t w_t^T (+ kt b b^T
// for sticking contacts) over the contacts, with w, w_t, b the normal,
// tangential-translation and tangential-slip vectors of a contact; the
// second term is the geometric stiffness of the normal force. The step
// solves (K + lambda D) dq = F (D = diag K; Levenberg-Marquardt shift
// lambda raised while CHOLMOD finds the matrix not positive definite or the
// step does not lower the residual; halving line search on the residual).
// Sliding contacts add the unsymmetric -s mu kn b w^T (their tangential
// force follows fn); then the step is solved by SuiteSparseQR instead.
//
// Rounds: a pinned rattler that the polished backbone comes to touch joins
// the backbone; the polish then runs again from the polished state with
// the new backbone (at most 4 rounds).
//
// Output: the report below; on success the engine holds the polished
// positions and springs, velocities zero, forces re-evaluated by the engine
// (the residual after is measured on the engine's own forces).

#include <cmath>
#include <string>
#include <vector>

#include "cellstress/solver/engine.hpp"

namespace cellstress::solver {

struct PolishOptions {
  // Converged when the largest net force on a backbone disc is below
  // tolerance times the mean contact force, and the largest net torque below
  // tolerance times (mean contact force * mean radius) -- or below the
  // round-off floor when that is higher (see round_off_floor).
  double tolerance = 1e-9;
  // A state that needs more is not near an equilibrium; the polish also
  // gives up when the squared residual has not halved in 10 iterations.
  int max_iterations = 50;
  int min_contacts = 2;  // rattler threshold of the backbone
  // A state whose starting residual (force) is above this is not polished
  // (message "residual grew since the last try"): the caller knows it is
  // moving away from equilibrium, and the Newton steps would be wasted.
  double skip_above = INFINITY;
};

struct EquilibriumResidual {
  double force = 0;   // max |net force| over backbone discs / mean contact force
  double torque = 0;  // max |net torque| over backbone discs / (mean contact force * mean radius)
};

struct PolishReport {
  EquilibriumResidual before, after;
  double floor = 0;        // the round-off floor of the residual for this box and force scale
  int iterations = 0;      // Newton iterations (factorisations that gave an accepted step)
  long sliding = 0;        // contacts at the Coulomb limit at the end
  long contacts = 0;       // contacts touching the backbone at the end
  long backbone = 0;       // backbone discs
  bool converged = false;  // residual below max(tolerance, floor), Coulomb satisfied
  std::string message;     // why not converged (empty when converged)
};

// The net forces of a set of discs (discs[i] != 0), from the engine's
// stored forces (fx, fy, torque: damping included, so a static residual
// only when the velocities are zero): the largest net force and torque on
// a disc of the set, and the mean force |f| of the contacts with at least
// one disc in the set (0 when there are none).
struct NetForces {
  double max_force = 0, max_torque = 0;
  double mean_contact_force = 0;
  long contacts = 0;  // contacts touching the set
};
NetForces net_forces_of_discs(const Engine& engine, const std::vector<char>& discs);

// net_forces_of_discs over the backbone (min_contacts its rattler
// threshold), relative: force over the mean contact force, torque over the
// mean contact force times the mean radius of all discs.
EquilibriumResidual engine_residual(const Engine& engine, int min_contacts = 2);

// Smallest residual the engine's force evaluation can resolve: the force of
// one unit in the last place of the largest coordinate, kn ulp(max(lx, ly)),
// times 4 (a disc sums several such errors), over the mean contact force.
double round_off_floor(const Engine& engine, double mean_contact_force);

// Polishes in place (see above). On failure the engine is left as it was.
PolishReport polish_equilibrium(Engine& engine, const PolishOptions& options = {});

}  // namespace cellstress::solver
