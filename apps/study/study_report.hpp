#pragma once
// write_study_report: OUTDIR/REPORT.md, OUTDIR/packings.csv (the same
// per-packing table for scripts) and OUTDIR/study.json (the study's
// settings) from the settings and the files the jobs left: packing metadata,
// each cellify summary.json, stresscorr's tables and figures, and the jobs'
// run times. Reads files only; computes no physics.

#include <string>
#include <vector>

#include "job_runner.hpp"
#include "study_plan.hpp"

namespace cellstress::study {

struct InvariantCheck {
  std::string packing;
  bool passed = false;
  std::string failures;  // which invariants failed, "" when passed
};

// Returns the invariant check of every analysed packing (also written into the report).
std::vector<InvariantCheck> write_study_report(const StudyConfig& config, const std::string& command_line,
                                               const std::vector<Job>& jobs, const std::vector<JobResult>& results,
                                               double wall_seconds);

}  // namespace cellstress::study
