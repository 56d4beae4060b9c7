#pragma once
// Compression: the study's protocol driving an Engine.
//
// Phases:
//   disperse - box fixed until the driven stress falls below Sigma_c (a
//              random start at phi0 overlaps; the damping relaxes it);
//   load     - affine compression (ISO: both lengths, ANISO: Ly only) at
//              the loading rate, first max_strain_per_step per step (gas),
//              until the driven stress S reaches Sigma_c;
//   hold     - a servo keeps S in a band around hold_target Sigma_c: the
//              box is still inside the band, above it the packing is
//              unloaded at rate_c = I sqrt(Sigma_c / density) / (2 rbar)
//              (the target inertial number I at Sigma_c); below it loading
//              resumes; when S has fallen below Sigma_c / 2 (the packing
//              was not jammed, its stress was mostly dynamic) it resumes at
//              a quarter of the previous rate,
//              never below rate_c; after 5000 steps of loading
//              without reaching the band it doubles again. So compression is fast in the gas and
//              slows down each time it meets jamming. Meanwhile the
//              damping drains the kinetic energy;
// The run stops (stop_reason set) when Ek per disc < ek_over_kn kn rbar^2
// and S >= Sigma_c (stable), or at the step limit (max_steps; a resumed
// run with a higher limit continues).
// With params.polish, stable needs more: then the state is polished to
// static equilibrium (equilibrium.hpp) and the run stops only if the polish
// converged (residual below polish_tolerance or the round-off floor,
// Coulomb satisfied) with S still >= Sigma_c; otherwise the run goes
// back to the state before the polish and the dynamics continue for one
// confirmation window before the next try. After a failed polish of a
// state that meets the Ek and stress criteria, each window at rest
// measures the static residual, and polishes again only once it has
// fallen 4x below that of the last polish that ran (a failed polish costs
// far more than a window). polish_attempts_at_rest windows at rest from
// that failure on, the residual falling, stop "stable" unpolished
// (last_polish.converged false, recorded in the packing): it is settling
// towards an equilibrium the polish cannot reach. A residual that grows
// between windows, or Ek above the threshold, starts the count again: the
// packing is not at rest, whatever its mean Ek.
// With polish_at_ek_over_kn > 0 the polish comes earlier: in the hold
// band, once Ek per disc falls below that level, the state is polished
// (velocities zero) and must then stay
// below the Ek threshold and in the band for a confirmation window of
// confirm_crossings sound-crossing times of the box (max(Lx, Ly) / c, c =
// 2 rbar sqrt(kn / m_mean)); a last polish at its end gives the packing.
// Everything the next step depends on is in Engine and CompressionState, so
// a run restored from a checkpoint continues bit for bit.
// A state that is not finite (NaN or infinite box lengths, energies or
// stresses: a NaN position or velocity reaches them within a step) ends
// the run: advance() throws NonFiniteState after the step that made it.

#include <stdexcept>
#include <string>
#include <vector>

#include "cellstress/solver/engine.hpp"
#include "cellstress/solver/equilibrium.hpp"
#include "cellstress/solver/params.hpp"

namespace cellstress::solver {

// The values are those of the checkpoints.
enum class Phase : int { disperse = 0, load = 1, hold = 2 };
// Why a run stopped (running: it has not).
enum class StopReason { running, stable, max_steps };
// The names written to the trace, the packing's records and the log:
// "disperse", "load", "hold"; "running", "stable", "max-steps".
std::string to_string(Phase phase);
std::string to_string(StopReason reason);

struct CompressionState {
  Phase phase = Phase::disperse;
  long step = 0;
  double strain_rate = 0;            // rate of the last step (> 0 compresses)
  double rate_level = 0;             // current loading rate (0: not yet set)
  long steps_at_level = 0;           // steps loaded at rate_level since it last changed
  double inertial_at_load_end = -1;  // inertial number when S first reached Sigma_c (-1: not yet)
  StopReason stop_reason = StopReason::running;
  // Polish bookkeeping (params.polish).
  long confirm_until = -1;           // step at which the confirmation window ends (-1: not confirming)
  long next_polish_step = 0;         // no polish before this step (after a failed try)
  long polish_attempts = 0;          // polishes that ran
  long failed_confirmations = 0;
  long windows_at_rest = 0;          // windows at rest since a failed polish of a state that met the
                                     // Ek and stress criteria, the static residual falling (0: none)
  PolishReport last_polish;          // of the last polish that ran (or the residual it grew to)
};

// Discs for a start given from outside (--from): box, centres, radii, velocities.
struct StartDiscs {
  double lx = 0, ly = 0;
  std::vector<double> x, y, r, vx, vy, omega;
  std::vector<std::int64_t> id;
};

// The step at which the state stopped being finite, and what was not
// (the first of: box lengths, kinetic energy, elastic energy, stress; and
// the first disc whose position or velocity is not finite, if one is).
struct NonFiniteState : std::runtime_error {
  NonFiniteState(long step, const std::string& cause);
  long step;
};

class Compression {
 public:
  // Random start: radii uniform in [r_min, r_max], centres uniform, square box
  // of side sqrt(sum pi r^2 / phi0). Validates params.
  explicit Compression(const Params& params);
  // A start from outside; throws std::invalid_argument for a disc whose
  // radius is not below both box lengths (the engine searches images of
  // the box up to the largest disc's reach).
  Compression(const Params& params, const StartDiscs& start);
  // Restores a saved run (checkpoint).
  Compression(const Params& params, Engine engine, CompressionState state);

  // Advances one step (no-op when done). Returns true while not done.
  bool advance();
  bool done() const { return state_.stop_reason != StopReason::running; }
  // Raises the step limit of a run stopped by it (for a resumed run).
  void set_max_steps(long max_steps);
  // One static-equilibrium polish of the current state, without dynamics
  // (compress --polish-only, for a packing made elsewhere), from the
  // tangential springs given (pair order of engine().pairs(); empty: as
  // they are, zero after a start from a packing): when it converges with
  // S >= Sigma_c the run is done ("stable") and the engine holds the
  // polished state; otherwise the engine keeps the springs given and the
  // run is not done. The report is recorded as the last polish.
  PolishReport polish_only(std::vector<double> springs);

  const Params& params() const { return params_; }
  const Engine& engine() const { return engine_; }
  const CompressionState& state() const { return state_; }

  double dt() const { return engine_.settings().dt; }
  double phi() const;
  double driven_stress() const;    // ISO: (Sxx + Syy) / 2, ANISO: Syy
  double pressure() const;         // (Sxx + Syy) / 2
  double ek_per_disc() const;
  double ek_threshold() const;     // per disc
  double ek_to_elastic() const;    // kinetic / elastic energy
  double inertial_number() const;  // current rate * 2 rbar * sqrt(density / S)
  double mean_contacts() const;    // 2 * contacts / N (all discs)
  long confirm_steps() const;      // length of the confirmation window

 private:
  void control();
  void check_stop();
  void check_finite() const;  // throws NonFiniteState
  bool in_hold_band() const;
  // Polishes the engine; true when converged with S in the band. Otherwise
  // the engine is restored and the next try waits a confirmation window.
  // at_rest (Ek and stress criteria met), after a failure: polishes only
  // once the static residual has fallen 4x since the last polish that ran,
  // and counts the window in windows_at_rest while the residual falls.
  bool try_polish(bool at_rest);

  Params params_;
  Engine engine_;
  CompressionState state_;
};

// Engine settings derived from the parameters (dt, dashpot, drag).
EngineSettings engine_settings(const Params& params);

}  // namespace cellstress::solver
