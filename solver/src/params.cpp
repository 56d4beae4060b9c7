#include "cellstress/solver/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cellstress::solver {

std::string to_string(Protocol protocol) { return protocol == Protocol::iso ? "iso" : "aniso"; }

Protocol protocol_from_string(const std::string& name) {
  if (name == "iso") return Protocol::iso;
  if (name == "aniso") return Protocol::aniso;
  throw std::invalid_argument("protocol must be iso or aniso, got '" + name + "'");
}

namespace {

void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream message;
  message.precision(17);
  message << name << " = " << value << ": must be " << allowed;
  throw std::invalid_argument(message.str());
}

}  // namespace

void validate(const Params& p) {
  auto finite = [](double v) { return std::isfinite(v); };
  require(p.n_discs >= 1 && p.n_discs <= max_discs, "N", static_cast<double>(p.n_discs),
          "in [1, " + std::to_string(max_discs) + "]");
  require(finite(p.mu) && p.mu >= 0, "mu", p.mu, ">= 0");
  require(finite(p.kn) && p.kn > 0, "kn", p.kn, "> 0");
  require(finite(p.kt_over_kn) && p.kt_over_kn > 0, "kt/kn", p.kt_over_kn, "> 0");
  require(finite(p.restitution) && p.restitution > min_restitution && p.restitution <= 1, "restitution",
          p.restitution, "in (exp(-2), 1] (exp(-2) = 0.135: critical damping)");
  require(finite(p.local_damping) && p.local_damping >= 0 && p.local_damping < 1, "local damping",
          p.local_damping, "in [0, 1)");
  require(finite(p.drag) && p.drag >= 0, "drag", p.drag, ">= 0");
  require(finite(p.density) && p.density > 0, "density", p.density, "> 0");
  require(finite(p.phi0) && p.phi0 > 0 && p.phi0 < 1, "phi0", p.phi0, "in (0, 1)");
  require(finite(p.r_min) && p.r_min > 0, "r_min", p.r_min, "> 0");
  require(finite(p.r_max) && p.r_max >= p.r_min, "r_max", p.r_max, ">= r_min");
  require(finite(p.dt_fraction) && p.dt_fraction > 0 && p.dt_fraction <= max_dt_fraction, "dt fraction",
          p.dt_fraction, "in (0, " + std::to_string(max_dt_fraction) + "] of the contact time (stability limit)");
  require(finite(p.skin) && p.skin > 0, "skin", p.skin, "> 0");
  require(finite(p.strain_rate) && p.strain_rate >= 0, "strain rate", p.strain_rate, ">= 0 (0: adaptive)");
  require(finite(p.max_strain_per_step) && p.max_strain_per_step > 0 && p.max_strain_per_step < 0.01,
          "max strain per step", p.max_strain_per_step, "in (0, 0.01)");
  require(finite(p.inertial_number) && p.inertial_number > 0, "inertial number", p.inertial_number, "> 0");
  require(finite(p.hold_band) && p.hold_band > 0, "hold band", p.hold_band, "> 0");
  require(finite(p.hold_target) && p.hold_target - p.hold_band >= 1, "hold target", p.hold_target,
          ">= 1 + hold band (the held stress must stay above Sigma_c)");
  require(finite(p.sigma_c_over_kn) && p.sigma_c_over_kn > 0, "Sigma_c/kn", p.sigma_c_over_kn, "> 0");
  require(finite(p.ek_over_kn) && p.ek_over_kn > 0, "Ek/kn", p.ek_over_kn, "> 0");
  require(finite(p.polish_tolerance) && p.polish_tolerance > 0 && p.polish_tolerance < 1, "polish tolerance",
          p.polish_tolerance, "in (0, 1)");
  require(finite(p.polish_at_ek_over_kn) && (p.polish_at_ek_over_kn == 0 || p.polish_at_ek_over_kn > p.ek_over_kn),
          "polish at Ek/kn", p.polish_at_ek_over_kn, "0 (off) or above the stability threshold Ek/kn");
  require(finite(p.confirm_crossings) && p.confirm_crossings > 0, "confirm crossings", p.confirm_crossings, "> 0");
  require(p.polish_attempts_at_rest >= 1, "polish attempts at rest", p.polish_attempts_at_rest, ">= 1");
  require(p.polish_max_iterations >= 1, "polish max iterations", p.polish_max_iterations, ">= 1");
  require(p.max_steps >= 0, "max steps", static_cast<double>(p.max_steps), ">= 0 (0: no limit)");
}

}  // namespace cellstress::solver
