#pragma once
// The tables of the study: CSV files, tables.md (Markdown, ready for a
// report) and fits.json (machine-readable; schema in docs/stresscorr.md).
// Every file is written atomically into `outdir`.

#include <string>
#include <vector>

#include "analysis.hpp"

namespace stresscorr {

void write_tables(const std::string& outdir, const std::vector<SystemResult>& systems, const SystemResult& pooled,
                  const Options& options);
void write_fits_json(const std::string& path, const std::vector<SystemResult>& systems, const SystemResult& pooled);

// "0.123 ± 0.004": the error to two significant digits, the value to the same place.
std::string format_with_error(double value, double error);

}  // namespace stresscorr
