#include "study_plan.hpp"

#include <sstream>
#include <stdexcept>

#include "cellstress/version.hpp"

namespace cellstress::study {
namespace {

const std::vector<std::string> all_protocols = {"iso", "aniso"};
const std::vector<std::string> all_mus = {"0.01", "0.1", "0.2", "0.5", "1", "10"};

std::string join(const std::vector<std::string>& words, const char* separator) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k) out += (k ? separator : "") + words[k];
  return out;
}

}  // namespace

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::compress: return "compress";
    case Stage::cellify: return "cellify";
    case Stage::stresscorr: return "stresscorr";
  }
  return "?";
}

StudyConfig resolve_preset(StudyConfig config) {
  int n = 0, seeds = 0;
  std::vector<std::string> mus = all_mus;
  if (config.preset == "tiny") {
    n = 300, seeds = 1, mus = {"0.01", "10"};
  } else if (config.preset == "quick") {
    n = 1000, seeds = 2;
  } else if (config.preset == "paper") {
    n = 50000, seeds = 1;
  } else {
    throw std::invalid_argument("unknown preset '" + config.preset + "' (known: tiny, quick, paper)");
  }
  if (config.n_discs == 0) config.n_discs = n;
  if (config.seeds == 0) config.seeds = seeds;
  if (config.mus.empty()) config.mus = mus;
  if (config.protocols.empty()) config.protocols = all_protocols;
  if (config.n_discs < 1) throw std::invalid_argument("-N must be at least 1");
  if (config.seeds < 1) throw std::invalid_argument("--seeds must be at least 1");
  if (config.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  for (const auto& p : config.protocols)
    if (p != "iso" && p != "aniso") throw std::invalid_argument("unknown protocol '" + p + "' (known: iso, aniso)");
  for (const auto& mu : config.mus) {
    std::size_t used = 0;
    double value = -1;
    try {
      value = std::stod(mu, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != mu.size() || !(value >= 0))
      throw std::invalid_argument("friction '" + mu + "' is not a non-negative number");
  }
  return config;
}

std::string packing_label(const std::string& protocol, const std::string& mu, int seed) {
  return protocol + "_mu" + mu + "_seed" + std::to_string(seed);
}

std::vector<Job> plan_study(const StudyConfig& config) {
  const std::string out = config.out_dir;
  const std::string compress = config.bin_dir + "/compress";
  const std::string cellify = config.bin_dir + "/cellify";
  const std::string stresscorr = config.bin_dir + "/stresscorr";
  const std::string extra = join(config.compress_options, " ");

  std::vector<Job> jobs;
  std::vector<std::size_t> cellify_jobs;
  for (const auto& protocol : config.protocols) {
    for (const auto& mu : config.mus) {
      for (int seed = config.first_seed; seed < config.first_seed + config.seeds; ++seed) {
        const std::string label = packing_label(protocol, mu, seed);
        Job pack;
        pack.stage = Stage::compress;
        pack.system = protocol + "_mu" + mu;
        pack.seed = seed;
        pack.name = "compress " + protocol + " mu=" + mu + " seed " + std::to_string(seed);
        pack.dir = out + "/packings/" + label;
        pack.checkpoint = pack.dir + "/checkpoint";
        pack.argv = {compress, "--protocol", protocol, "--mu", mu, "-N", std::to_string(config.n_discs),
                     "--seed", std::to_string(seed), "--threads", std::to_string(config.threads_per_job),
                     "--checkpoint", pack.checkpoint, "-o", pack.dir + "/packing.txt"};
        pack.argv.insert(pack.argv.end(), config.compress_options.begin(), config.compress_options.end());
        // Thread count is not in the key: it changes speed, not the physics
        // asked for. The program version is: a new solver may make other packings.
        std::ostringstream key;
        key << "compress " << cellstress::version << " protocol=" << protocol << " mu=" << mu
            << " N=" << config.n_discs << " seed=" << seed << " options=[" << extra << "]";
        pack.key = key.str();
        jobs.push_back(pack);

        Job cells;
        cells.stage = Stage::cellify;
        cells.system = pack.system;
        cells.seed = seed;
        cells.name = "cellify " + protocol + " mu=" + mu + " seed " + std::to_string(seed);
        cells.dir = out + "/cells/" + label;
        cells.argv = {cellify, pack.dir + "/packing.txt", "-o", cells.dir};
        cells.key = "cellify " + std::string(cellstress::version) + " of {" + pack.key + "}";
        cells.dependencies = {jobs.size() - 1};
        jobs.push_back(cells);
        cellify_jobs.push_back(jobs.size() - 1);
      }
    }
  }

  Job stats;
  stats.stage = Stage::stresscorr;
  stats.name = "stresscorr over " + std::to_string(cellify_jobs.size()) + " packings";
  stats.dir = out + "/stats";
  stats.argv = {stresscorr};
  stats.key = "stresscorr " + std::string(cellstress::version) + " of";
  for (std::size_t k : cellify_jobs) {
    stats.argv.push_back(jobs[k].dir);
    stats.key += " {" + jobs[k].key + "}";
  }
  stats.argv.insert(stats.argv.end(), {"-o", stats.dir});
  stats.dependencies = cellify_jobs;
  jobs.push_back(stats);
  return jobs;
}

}  // namespace cellstress::study
