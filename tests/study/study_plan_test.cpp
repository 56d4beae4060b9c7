#include "study_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace cellstress::study;

namespace {
StudyConfig base(const std::string& preset) {
  StudyConfig c;
  c.preset = preset;
  c.out_dir = "/out";
  c.bin_dir = "/bin";
  return c;
}
const Job& find(const std::vector<Job>& jobs, Stage stage, const std::string& system, int seed) {
  auto it = std::find_if(jobs.begin(), jobs.end(),
                         [&](const Job& j) { return j.stage == stage && j.system == system && j.seed == seed; });
  EXPECT_NE(it, jobs.end());
  return *it;
}
}  // namespace

TEST(StudyPlan, QuickPresetRunsTheTwelveSystems) {
  auto config = resolve_preset(base("quick"));
  auto jobs = plan_study(config);
  const std::size_t packings = 12 * static_cast<std::size_t>(config.seeds);
  EXPECT_EQ(jobs.size(), 2 * packings + 1);
  EXPECT_EQ(jobs.back().stage, Stage::stresscorr);
  EXPECT_EQ(jobs.back().dependencies.size(), packings);
  for (std::size_t k = 0; k < jobs.size(); ++k)
    for (std::size_t d : jobs[k].dependencies) EXPECT_LT(d, k) << "dependencies must come first";
}

TEST(StudyPlan, ExplicitValuesOverrideThePreset) {
  auto c = base("tiny");
  c.n_discs = 123;
  c.mus = {"0.5"};
  c.protocols = {"aniso"};
  auto jobs = plan_study(resolve_preset(c));
  ASSERT_EQ(jobs.size(), 3u);
  const auto& argv = jobs[0].argv;
  EXPECT_NE(std::find(argv.begin(), argv.end(), "123"), argv.end());
  EXPECT_EQ(jobs[0].dir, "/out/packings/aniso_mu0.5_seed1");
}

TEST(StudyPlan, AChangedParameterChangesTheKeysOfExactlyWhatDependsOnIt) {
  auto c = base("quick");
  auto before = plan_study(resolve_preset(c));
  c.seeds = 3;  // one more seed: old packings stay, statistics are redone
  auto after = plan_study(resolve_preset(c));
  EXPECT_EQ(find(before, Stage::compress, "iso_mu0.5", 1).key, find(after, Stage::compress, "iso_mu0.5", 1).key);
  EXPECT_EQ(find(before, Stage::cellify, "iso_mu0.5", 2).key, find(after, Stage::cellify, "iso_mu0.5", 2).key);
  EXPECT_NE(before.back().key, after.back().key);

  auto d = base("quick");
  d.n_discs = 999;  // another N: everything is redone
  auto other = plan_study(resolve_preset(d));
  EXPECT_NE(find(before, Stage::compress, "iso_mu0.5", 1).key, find(other, Stage::compress, "iso_mu0.5", 1).key);
  EXPECT_NE(find(before, Stage::cellify, "iso_mu0.5", 1).key, find(other, Stage::cellify, "iso_mu0.5", 1).key);
}

TEST(StudyPlan, RejectsBadValues) {
  EXPECT_THROW(resolve_preset(base("huge")), std::invalid_argument);
  auto c = base("tiny");
  c.mus = {"-1"};
  EXPECT_THROW(resolve_preset(c), std::invalid_argument);
  c.mus = {"abc"};
  EXPECT_THROW(resolve_preset(c), std::invalid_argument);
  c = base("tiny");
  c.protocols = {"shear"};
  EXPECT_THROW(resolve_preset(c), std::invalid_argument);
}
