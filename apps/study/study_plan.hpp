#pragma once
// The study as a list of jobs: one compress and one cellify per (protocol,
// mu, seed), then one stresscorr over all cell tables. Each job carries a key
// (everything its result depends on, upstream keys included), so that a
// changed parameter invalidates exactly the jobs that depend on it.

#include <cstddef>
#include <string>
#include <vector>

namespace cellstress::study {

struct StudyConfig {
  std::string preset;  // tiny | quick | paper
  int n_discs = 0;
  int seeds = 0;
  int first_seed = 1;
  std::vector<std::string> protocols;  // iso, aniso
  std::vector<std::string> mus;        // as given, e.g. "0.01": labels and arguments use the same text
  int jobs = 1;                        // processes run at once
  int threads_per_job = 1;             // --threads of each compress
  std::string out_dir;
  std::string bin_dir;                 // where compress, cellify and stresscorr are
  std::vector<std::string> compress_options;  // extra options handed to every compress
};

// Fills the preset's defaults; fields already set (non-zero, non-empty) win.
// Throws std::invalid_argument for an unknown preset or impossible values.
StudyConfig resolve_preset(StudyConfig config);

enum class Stage { compress, cellify, stresscorr };
const char* stage_name(Stage stage);

struct Job {
  Stage stage;
  std::string system;       // "iso_mu0.5" (empty for stresscorr)
  int seed = 0;
  std::string name;         // for progress lines: "compress iso mu=0.5 seed 1"
  std::string dir;          // the job's own folder: outputs, log, stamps
  std::vector<std::string> argv;  // full command, program path first
  std::string checkpoint;   // compress only: checkpoint file; --resume is added when it exists
  std::string key;          // everything the result depends on
  std::vector<std::size_t> dependencies;  // indices of jobs that must finish first
};

// The jobs of the study, in an order where dependencies come first.
std::vector<Job> plan_study(const StudyConfig& config);

// "iso_mu0.5_seed1": the label of one packing.
std::string packing_label(const std::string& protocol, const std::string& mu, int seed);

}  // namespace cellstress::study
