// compress: makes a jammed packing of frictional discs by the study's
// protocol (random start at phi0, quasi-static affine compression, stop at
// mechanical stability and the target stress) and writes it in the native
// packing format. See docs/solver.md.

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cellstress/cli/cli.hpp"
#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/lammps_data.hpp"
#include "cellstress/io/native_format.hpp"
#include "cellstress/io/progress.hpp"
#include "cellstress/io/read_packing.hpp"
#include "cellstress/solver/checkpoint.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/packing_adapter.hpp"
#include "cellstress/solver/trace.hpp"
#include "cellstress/version.hpp"

namespace po = boost::program_options;
using namespace cellstress;
using solver::Params;

namespace {

struct CheckpointInterval {
  double seconds = 0;
  long steps = 0;
};

// "120s" -> every 120 s of wall time; "50000" -> every 50000 steps.
CheckpointInterval parse_interval(const std::string& text) {
  CheckpointInterval interval;
  try {
    std::size_t used = 0;
    if (!text.empty() && text.back() == 's') {
      interval.seconds = std::stod(text.substr(0, text.size() - 1), &used);
      if (used == text.size() - 1 && interval.seconds > 0) return interval;
    } else {
      interval.steps = std::stol(text, &used);
      if (used == text.size() && interval.steps > 0) return interval;
    }
  } catch (const std::exception&) {
  }
  throw cli::UsageError("--checkpoint-interval '" + text + "': give seconds as '120s' or steps as '50000'");
}

std::string fmt(const char* format, double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// Steps until Ek per disc falls below the threshold, from the slope of ln Ek
// against the step over the last `window` reports of the hold phase (least
// squares): Ek there decays unevenly, and a slope from two reports made
// the estimate swing tenfold from line to line.
class EkTrend {
 public:
  void add(long step, double ek) {
    if (ek > 0) samples_.push_back({static_cast<double>(step), std::log(ek)});
    if (samples_.size() > window) samples_.erase(samples_.begin());
  }
  void clear() { samples_.clear(); }
  // < 0 when Ek is not falling or there are too few reports to tell.
  double steps_left(double threshold) const {
    if (samples_.size() < window / 4) return -1;
    double ms = 0, ml = 0;
    for (const auto& s : samples_) ms += s.step, ml += s.log_ek;
    ms /= samples_.size();
    ml /= samples_.size();
    double sxy = 0, sxx = 0;
    for (const auto& s : samples_) sxy += (s.step - ms) * (s.log_ek - ml), sxx += (s.step - ms) * (s.step - ms);
    const double slope = sxy / sxx;
    if (!(slope < 0)) return -1;
    return std::max(0.0, (samples_.back().log_ek - std::log(threshold)) / -slope);
  }

 private:
  static constexpr std::size_t window = 40;
  struct Sample {
    double step, log_ek;
  };
  std::vector<Sample> samples_;
};

// Refuses now, naming the path, an output that could not be written at the
// end: a missing or unwritable folder (the probe is the temporary file the
// write itself uses, removed again), or a folder in the file's place.
void check_writable(const std::string& option, const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(path + ": " + option + " names a folder, not a file");
  try {
    io::AtomicFile probe(path);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(std::string(error.what()) + " (" + option + " is checked before the run starts)");
  }
}

// Why n discs cannot run here, or "" when they can: the engine's least
// memory per disc against the machine's physical memory.
std::string memory_shortfall(long n) {
  const double needed = static_cast<double>(n) * solver::min_bytes_per_disc;
  const double physical = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (physical <= 0 || needed <= physical) return "";
  return std::to_string(n) + " discs need at least " + fmt("%.3g", needed / 1e9) + " GB of memory (" +
         fmt("%.0f", solver::min_bytes_per_disc) + " bytes a disc), more than this machine's " +
         fmt("%.3g", physical / 1e9) + " GB";
}

// The polish's part of the progress line: confirmation under way, last residual.
std::string polish_status(const solver::CompressionState& state) {
  std::string status;
  if (state.confirm_until >= 0) status += ", confirming to step " + std::to_string(state.confirm_until);
  if (state.polish_attempts > 0)
    status += ", polish " + std::to_string(state.polish_attempts) + ": residual " +
              fmt("%.1e", state.last_polish.before.force) + " -> " + fmt("%.1e", state.last_polish.after.force);
  return status;
}

}  // namespace

int run(int argc, char** argv) {
  Params p;
  std::string protocol = "iso", output, params_file, from, contacts, checkpoint_path, interval_text = "300s",
              trace_path, lammps_data;
  long trace_interval = 10000;
  std::string polish = "on", rigidity = "on";
  int threads = 1;
  po::options_description run("Run");
  run.add_options()
      ("help,h", "show this help")
      ("protocol", po::value(&protocol)->default_value(protocol), "iso (Lx and Ly shrink) or aniso (Ly only)")
      ("mu", po::value(&p.mu)->default_value(p.mu), "friction coefficient")
      ("N,N", po::value(&p.n_discs)->default_value(p.n_discs), "number of discs")
      ("seed", po::value(&p.seed)->default_value(p.seed), "seed of the random start")
      ("output,o", po::value(&output), "packing file to write (native format)")
      ("params", po::value(&params_file), "file of 'option = value' lines (command line wins)")
      ("from", po::value(&from), "start from this packing (native, or a LAMMPS atom dump with velocities if present) instead of a random one")
      ("contacts", po::value(&contacts),
       "with --from a LAMMPS atom dump: its local dump of contacts (the columns of data/lammps/README.md), whose "
       "tangential forces --polish-only starts from")
      ("polish-only", "with --from: no dynamics, only the static-equilibrium polish of that packing (its contact "
       "network; tangential springs start at zero); -o gets it if it converges with S >= Sigma_c")
      ("write-lammps-data", po::value(&lammps_data),
       "write the start state (the random start, or --from) as a LAMMPS data file for examples/lammps/ and stop: "
       "no run, no -o")
      ("strain-rate", po::value(&p.strain_rate)->default_value(p.strain_rate),
       "fixed compression rate (1/time) while loading; 0: adaptive")
      ("max-steps", po::value(&p.max_steps)->default_value(p.max_steps), "stop after this many steps (0: no limit)")
      ("threads", po::value(&threads)->default_value(threads), "OpenMP threads")
      ("checkpoint", po::value(&checkpoint_path), "checkpoint file (written atomically at the interval)")
      ("checkpoint-interval", po::value(&interval_text)->default_value(interval_text),
       "'120s' (wall seconds) or '50000' (steps)")
      ("resume", "continue the run saved in --checkpoint")
      ("trace", po::value(&trace_path), "CSV time series of the run (phase, phi, stresses, Ek, Ek/elastic, rate, inertial number, z)")
      ("trace-interval", po::value(&trace_interval)->default_value(trace_interval), "steps between trace rows");
  po::options_description physics("Physical parameters (defaults and reasons in docs/solver.md)");
  physics.add_options()
      ("kn", po::value(&p.kn)->default_value(p.kn), "normal stiffness")
      ("kt-over-kn", po::value(&p.kt_over_kn)->default_value(p.kt_over_kn), "tangential / normal stiffness")
      ("restitution", po::value(&p.restitution)->default_value(p.restitution), "normal restitution (dashpot)")
      ("local-damping", po::value(&p.local_damping)->default_value(p.local_damping),
       "Cundall local damping coefficient in [0, 1)")
      ("drag", po::value(&p.drag)->default_value(p.drag), "background drag rate in sqrt(kn / m_mean)")
      ("density", po::value(&p.density)->default_value(p.density), "mass per unit area")
      ("phi0", po::value(&p.phi0)->default_value(p.phi0), "area fraction of the random start")
      ("r-min", po::value(&p.r_min)->default_value(p.r_min), "smallest radius")
      ("r-max", po::value(&p.r_max)->default_value(p.r_max), "largest radius")
      ("dt-fraction", po::value(&p.dt_fraction)->default_value(p.dt_fraction),
       "timestep as a fraction of the stiffest contact time")
      ("skin", po::value(&p.skin)->default_value(p.skin), "Verlet skin")
      ("max-strain-per-step", po::value(&p.max_strain_per_step)->default_value(p.max_strain_per_step),
       "adaptive loading: largest strain per step (gas)")
      ("inertial-number", po::value(&p.inertial_number)->default_value(p.inertial_number),
       "adaptive loading: inertial number at Sigma_c")
      ("hold-target", po::value(&p.hold_target)->default_value(p.hold_target), "held stress / Sigma_c")
      ("hold-band", po::value(&p.hold_band)->default_value(p.hold_band), "half width of the held band / Sigma_c")
      ("sigma-c-over-kn", po::value(&p.sigma_c_over_kn)->default_value(p.sigma_c_over_kn), "target stress / kn")
      ("ek-over-kn", po::value(&p.ek_over_kn)->default_value(p.ek_over_kn),
       "stability: kinetic energy per disc / (kn rbar^2)")
      ("polish", po::value(&polish)->default_value(polish),
       "on: stable only after a converged static-equilibrium polish (Newton, CHOLMOD); off: Ek and stress only")
      ("polish-tolerance", po::value(&p.polish_tolerance)->default_value(p.polish_tolerance),
       "polish: largest net force / mean contact force to reach (or the round-off floor, if higher)")
      ("polish-at-ek-over-kn", po::value(&p.polish_at_ek_over_kn)->default_value(p.polish_at_ek_over_kn),
       "polish early, once Ek per disc < this * kn, then confirm at rest; 0: polish when Ek is below the threshold")
      ("confirm-crossings", po::value(&p.confirm_crossings)->default_value(p.confirm_crossings),
       "confirmation window after an early polish, in sound-crossing times of the box")
      ("polish-attempts-at-rest", po::value(&p.polish_attempts_at_rest)->default_value(p.polish_attempts_at_rest),
       "confirmation windows at rest above Sigma_c from a failed polish on, the static residual falling, after "
       "which the run stops unpolished (recorded); a retry polishes once the residual has fallen 4x")
      ("polish-max-iterations", po::value(&p.polish_max_iterations)->default_value(p.polish_max_iterations),
       "Newton iterations of one polish before it gives up (it also gives up when the residual stalls)");
  run.add_options()("rigidity", po::value(&rigidity)->default_value(rigidity),
                    "on: rank of the final equilibrium matrix (SPQR): floppy modes, self-stress, isostatic");
  po::options_description all("compress " + std::string(cellstress::version) +
                              ": makes a jammed packing of frictional discs\n\n"
                              "compress --protocol iso|aniso --mu MU -N N --seed S -o PACKING [options]");
  all.add(run).add(physics);

  {
    po::variables_map vm;
    try {
      po::store(po::parse_command_line(argc, argv, all), vm);
    } catch (const po::error& error) {
      throw cli::UsageError(error.what());
    }
    if (vm.count("params")) {
      const std::string path = vm["params"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw io::InputError(path, "cannot open parameter file");
      try {
        po::store(po::parse_config_file(in, physics), vm);
      } catch (const po::error& error) {
        throw io::InputError(path, error.what());
      }
    }
    if (vm.count("help")) {
      std::cout << all << "\n";
      return cli::exit_success;
    }
    try {
      po::notify(vm);
    } catch (const po::error& error) {
      throw cli::UsageError(error.what());
    }
    const bool polish_only = vm.count("polish-only") > 0;
    const bool resume = vm.count("resume") > 0;
    if (output.empty() && lammps_data.empty())
      throw cli::UsageError("no output file: give -o PACKING (or --write-lammps-data FILE)");
    if (!lammps_data.empty() && (resume || polish_only || !output.empty()))
      throw cli::UsageError("--write-lammps-data writes the start state and stops: it takes no -o, --resume or --polish-only");
    if (!contacts.empty() && !polish_only)
      throw cli::UsageError("--contacts gives the tangential forces --polish-only starts from: use it with --polish-only");
    if (polish_only && (from.empty() || resume))
      throw cli::UsageError("--polish-only polishes a packing given with --from (and no --resume)");
    if (threads < 1) throw cli::UsageError("--threads must be >= 1");
    if (trace_interval < 1) throw cli::UsageError("--trace-interval must be >= 1");
    try {
      p.protocol = solver::protocol_from_string(protocol);
      solver::validate(p);
    } catch (const std::invalid_argument& error) {
      throw cli::UsageError(error.what());
    }
    auto on_off = [](const std::string& name, const std::string& value) {
      if (value != "on" && value != "off") throw cli::UsageError("--" + name + " must be on or off, got '" + value + "'");
      return value == "on";
    };
    if (const std::string shortfall = memory_shortfall(p.n_discs); !shortfall.empty())
      throw cli::UsageError("-N: " + shortfall);
    p.polish = on_off("polish", polish);
    if (polish_only && !p.polish) throw cli::UsageError("--polish-only with --polish off leaves nothing to do");
    const bool analyse_rigidity = on_off("rigidity", rigidity);
    const CheckpointInterval interval = parse_interval(interval_text);
    if (resume && checkpoint_path.empty()) throw cli::UsageError("--resume needs --checkpoint FILE");
    if (resume) cli::set_input(checkpoint_path);
    else if (!from.empty()) cli::set_input(from);
    if (!lammps_data.empty()) check_writable("--write-lammps-data", lammps_data);
    else check_writable("-o", output);
    if (!checkpoint_path.empty()) check_writable("--checkpoint", checkpoint_path);
    omp_set_num_threads(threads);

    std::optional<solver::Compression> run;
    std::vector<double> start_springs;  // --polish-only: from the listed tangential forces
    std::string start = "random";
    if (resume) {
      run.emplace(solver::load_checkpoint(checkpoint_path));
      // Options given now must agree with the run being resumed.
      const auto saved = solver::parameter_records(run->params());
      const auto given = solver::parameter_records(p);
      for (std::size_t k = 0; k < saved.size(); ++k) {
        const std::string& name = saved[k].first;
        if (vm.count(name) && !vm[name].defaulted() && saved[k].second != given[k].second)
          throw io::InputError(checkpoint_path, "checkpoint was made with --" + name + " " + saved[k].second +
                                                    ", the command line asks for " + given[k].second);
      }
      if (!vm["max-steps"].defaulted()) run->set_max_steps(p.max_steps);
      start = "checkpoint";
      std::cerr << "resuming " << checkpoint_path << " at step " << run->state().step << "\n";
    } else if (!from.empty()) {
      io::ReadOptions read_options;
      read_options.contacts_path = contacts;
      const io::Packing packing = io::read_packing_file(from, read_options);
      if (const std::string shortfall = memory_shortfall(static_cast<long>(packing.discs.size())); !shortfall.empty())
        throw io::InputError(from, shortfall);
      try {
        run.emplace(p, solver::start_from_packing(packing));
      } catch (const std::invalid_argument& error) {
        throw io::InputError(from, error.what());
      }
      start = from;
      if (polish_only) {
        std::size_t matched = 0;
        start_springs = solver::springs_from_contact_forces(run->engine(), packing, &matched);
        std::cerr << "compress: " << (packing.has_forces ? std::to_string(matched) + " contacts start from the "
                                                           "tangential forces listed in " +
                                                           (contacts.empty() ? from : contacts)
                                                     : std::string("no contact forces listed: every tangential "
                                                                   "spring starts at zero"))
                  << "\n";
      }
    } else {
      run.emplace(p);
    }
    const Params& params = run->params();
    if (!lammps_data.empty()) {
      const io::Packing start_state = solver::to_packing(*run, solver::RunRecord{});
      io::save_lammps_data(start_state, params.density,
                           "cellstress start state: compress " + std::string(cellstress::version) + ", " +
                               solver::to_string(params.protocol) + ", N " + std::to_string(params.n_discs) +
                               ", seed " + std::to_string(params.seed) + ", from " + start + ", kn " +
                               fmt("%.17g", params.kn),
                           lammps_data);
      std::cerr << "compress: wrote the start state, " << params.n_discs << " discs in a box "
                << fmt("%.6g", run->engine().lx()) << " x " << fmt("%.6g", run->engine().ly()) << " (phi "
                << fmt("%.5f", run->phi()) << "), to " << lammps_data << "\n";
      return cli::exit_success;
    }
    std::cerr << "compress: " << solver::to_string(params.protocol) << " mu " << params.mu << ", N "
              << params.n_discs << ", dt " << fmt("%.4g", run->dt()) << " (" << params.dt_fraction
              << " of the stiffest contact time " << fmt("%.4g", run->dt() / params.dt_fraction)
              << "), box " << fmt("%.6g", run->engine().lx()) << " x " << fmt("%.6g", run->engine().ly()) << ", "
              << threads << " thread(s)\n";

    io::Progress progress("compress", static_cast<double>(params.max_steps), "steps");
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds_since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    auto last_checkpoint = t0;
    const long first_step = run->state().step;
    progress.start_from(static_cast<double>(first_step));
    long last_checkpoint_step = first_step;
    EkTrend ek_trend;
    std::optional<solver::TraceFile> trace;
    if (!trace_path.empty()) {
      trace.emplace(trace_path, trace_interval, first_step);
      trace->record(*run);
    }
    // A state that is no longer finite ends the run: the step, the cause,
    // and which checkpoint is left (none is written from such a state).
    const auto advance = [&] {
      try {
        return run->advance();
      } catch (const solver::NonFiniteState& error) {
        throw std::runtime_error(
            std::string(error.what()) + "; " +
            (checkpoint_path.empty()
                 ? std::string("no checkpoint (--checkpoint) was asked for")
                 : last_checkpoint_step > first_step || resume
                       ? "the last checkpoint, " + checkpoint_path + " at step " + std::to_string(last_checkpoint_step) +
                             ", is kept"
                       : "no checkpoint was written (" + checkpoint_path + " is untouched)") +
            "; " + output + " was not written");
      }
    };
    if (polish_only) {
      const solver::PolishReport report = run->polish_only(std::move(start_springs));
      if (!run->done())
        throw std::runtime_error(
            from + ": " +
            (report.converged ? "the polished state's driven stress is " +
                                    fmt("%.4g", run->driven_stress() / params.sigma_c()) + " Sigma_c, below Sigma_c"
                              : "the static-equilibrium polish did not converge (" + report.message +
                                    "; net force / mean contact force " + fmt("%.2e", report.before.force) +
                                    " -> " + fmt("%.2e", report.after.force) + ")") +
            "; " + output + " was not written");
    }
    while (!polish_only && advance()) {
      const long step = run->state().step;
      // The trace first: a checkpoint never gets ahead of the trace's rows.
      if (trace) trace->record(*run);
      if (!checkpoint_path.empty() &&
          ((interval.steps > 0 && step - last_checkpoint_step >= interval.steps) ||
           (interval.seconds > 0 && seconds_since(last_checkpoint) >= interval.seconds))) {
        solver::save_checkpoint(*run, checkpoint_path);
        last_checkpoint = std::chrono::steady_clock::now();
        last_checkpoint_step = step;
      }
      if (step % 2000 == 0) {
        const double ek = run->ek_per_disc(), rate = (step - first_step) / std::max(1e-9, seconds_since(t0));
        std::string eta;
        if (run->state().phase == solver::Phase::hold) {
          ek_trend.add(step, ek);
          const double steps_left = ek_trend.steps_left(run->ek_threshold());
          if (steps_left >= 0) eta = ", eta " + io::format_duration(steps_left / rate);
        } else {
          ek_trend.clear();
        }
        progress.update(static_cast<double>(step),
                        solver::to_string(run->state().phase) + " phi " + fmt("%.5f", run->phi()) + " S/kn " +
                            fmt("%.3e", run->driven_stress() / params.kn) + " P/kn " +
                            fmt("%.3e", run->pressure() / params.kn) + " Ek/kn " +
                            fmt("%.2e", ek / params.kn) + " z " + fmt("%.3f", run->mean_contacts()) + eta +
                            polish_status(run->state()));
      }
    }
    if (trace) trace->record(*run);
    if (!checkpoint_path.empty()) solver::save_checkpoint(*run, checkpoint_path);
    const double wall = seconds_since(t0);
    solver::RunRecord record;
    record.wall_seconds = wall;
    record.threads = threads;
    record.start = start;
    if (analyse_rigidity) {
      solver::RigidityOptions rigidity_options;
      rigidity_options.frictionless = params.mu == 0;
      record.rigidity = solver::analyse_rigidity(run->engine(), rigidity_options);
    }
    io::save_native_packing(solver::to_packing(*run, record), output);
    const long steps = run->state().step - first_step;
    progress.finish(solver::to_string(run->state().stop_reason) + ", phi " + fmt("%.5f", run->phi()));
    std::cerr << "steps " << steps << ", wall " << fmt("%.2f", wall) << " s, disc-steps/s "
              << fmt("%.3e", steps * static_cast<double>(params.n_discs) / std::max(wall, 1e-9)) << ", stop "
              << solver::to_string(run->state().stop_reason) << ", I at load end "
              << (run->state().inertial_at_load_end < 0 ? std::string("(not reached)")
                                                        : fmt("%.2e", run->state().inertial_at_load_end))
              << ", Ek/elastic " << fmt("%.2e", run->ek_to_elastic()) << "\n";
    const solver::CompressionState& state = run->state();
    if (state.polish_attempts > 0) {
      const solver::PolishReport& polish_report = state.last_polish;
      std::cerr << "polish: " << (polish_report.converged ? "converged" : "not converged: " + polish_report.message)
                << " in " << polish_report.iterations << " iterations (" << state.polish_attempts << " attempts, "
                << state.failed_confirmations << " failed confirmations), net force / mean contact force "
                << fmt("%.2e", polish_report.before.force) << " -> " << fmt("%.2e", polish_report.after.force)
                << ", torque " << fmt("%.2e", polish_report.before.torque) << " -> "
                << fmt("%.2e", polish_report.after.torque) << " (round-off floor " << fmt("%.1e", polish_report.floor)
                << "), sliding contacts " << polish_report.sliding << "\n";
    }
    if (record.rigidity) {
      const solver::RigidityReport& r = *record.rigidity;
      std::cerr << "rigidity (" << (params.mu == 0 ? "frictionless" : "frictional") << "): backbone " << r.discs
                << " discs (" << r.rattlers << " rattlers excluded), dof " << r.dof << ", constraints "
                << r.constraints << " (" << r.sliding << " sliding), rank " << r.rank << ", floppy modes "
                << r.floppy_modes << " (2 global translations excluded), self-stress states " << r.self_stress
                << ", isostatic " << (r.isostatic ? "yes" : "no") << "\n";
    }
    return cli::exit_success;
  }
}

int main(int argc, char** argv) { return cli::run_program("compress", [&] { return run(argc, argv); }); }
