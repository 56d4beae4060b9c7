// The shipped LAMMPS inputs (examples/lammps/in.compress, the protocol, and
// in.fixed-rate, the benchmark's fixed-rate compression) must carry
// compress's defaults: a change on one side only fails here.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/params.hpp"

using namespace cellstress::solver;

namespace {

std::map<std::string, double> index_variables(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, name, style, value;
    if (words >> keyword >> name >> style >> value && keyword == "variable" && style == "index") {
      try {
        values[name] = std::stod(value);
      } catch (const std::exception&) {
      }  // non-numeric (file names, protocol)
    }
  }
  return values;
}

}  // namespace

TEST(LammpsInput, CarriesCompressDefaults) {
  const Params p;
  for (const char* input : {"in.compress", "in.fixed-rate"}) {
    SCOPED_TRACE(input);
    const auto v = index_variables(std::string(SOURCE_DIR) + "/examples/lammps/" + input);
    auto expect = [&](const std::string& name, double value) {
      ASSERT_TRUE(v.count(name)) << "variable " << name << " missing";
      EXPECT_DOUBLE_EQ(v.at(name), value) << name;
    };
    expect("kn", p.kn);
    expect("kt_over_kn", p.kt_over_kn);
    expect("zeta", LinearCoulombLaw::zeta_from_restitution(p.restitution));
    expect("drag", p.drag);
    expect("density", p.density);
    expect("r_min", p.r_min);
    expect("r_max", p.r_max);
    expect("dt_fraction", p.dt_fraction);
    expect("skin", p.skin);
    expect("mu", p.mu);
  }
  // The protocol's parameters (in.fixed-rate has a fixed rate and a step count instead).
  const auto v = index_variables(std::string(SOURCE_DIR) + "/examples/lammps/in.compress");
  EXPECT_DOUBLE_EQ(v.at("max_strain_per_step"), p.max_strain_per_step);
  EXPECT_DOUBLE_EQ(v.at("inertial_number"), p.inertial_number);
  EXPECT_DOUBLE_EQ(v.at("hold_target"), p.hold_target);
  EXPECT_DOUBLE_EQ(v.at("hold_band"), p.hold_band);
  EXPECT_DOUBLE_EQ(v.at("sigma_c_over_kn"), p.sigma_c_over_kn);
  EXPECT_DOUBLE_EQ(v.at("ek_over_kn"), p.ek_over_kn);
  EXPECT_DOUBLE_EQ(v.at("strain_rate"), p.strain_rate);
  EXPECT_EQ(p.local_damping, 0.0) << "LAMMPS has no local damping: the inputs assume it off";
}
