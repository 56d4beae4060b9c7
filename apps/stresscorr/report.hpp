#pragma once
// The tables of the study: CSV files, tables.md (Markdown, ready for a
// report) and fits.json (machine-readable; schema in docs/stresscorr.md).
// Every file is written atomically into `outdir`.

#include <string>
#include <vector>

#include "cellstress/analysis/system_analysis.hpp"

namespace stresscorr {

using namespace cellstress::analysis;

// `figures`: the names of the figures drawn into outdir/figures (NAME.svg,
// NAME.png), linked from tables.md beside their tables.
void write_tables(const std::string& outdir, const std::vector<SystemResult>& systems, const SystemResult& pooled,
                  const Options& options, const std::vector<std::string>& figures);
// Orders with fewer than options.min_cells cells with both angles are left
// out of phi, phi_axial and alignment, as in the tables.
void write_fits_json(const std::string& path, const std::vector<SystemResult>& systems, const SystemResult& pooled,
                     const Options& options);

// "0.123 ± 0.004": the error to two significant digits, the value to the same place.
std::string format_with_error(double value, double error);

}  // namespace stresscorr
