#pragma once
// The study's figures: for each, a gnuplot script NAME.gp and its data files
// NAME*.dat are written into `figdir`; running the scripts (gnuplot's svg and
// pngcairo terminals) makes NAME.svg and NAME.png beside them.

#include <string>
#include <vector>

#include "cellstress/analysis/system_analysis.hpp"

namespace stresscorr {

using namespace cellstress::analysis;

// Writes the scripts and data; returns the script file names.
std::vector<std::string> write_figure_scripts(const std::string& figdir, const std::vector<SystemResult>& systems,
                                              const SystemResult& pooled, const Options& options);

// The gnuplot executable: `requested` if not empty, else "gnuplot" from
// PATH; "" when none is found.
std::string find_gnuplot(const std::string& requested);

// Runs the scripts in figdir with two gnuplot processes; gnuplot's messages
// go to gnuplot0.log and gnuplot1.log there. Returns "" when both succeed,
// else the name of the log of one that failed.
std::string run_gnuplot(const std::string& gnuplot, const std::string& figdir, const std::vector<std::string>& scripts);

}  // namespace stresscorr
