#pragma once
// run_jobs: runs a study's jobs as child processes, at most `parallel` at
// once, dependencies first, and makes the study resumable and shareable.
//
// Each job's folder holds:
//   job.lock   flock()ed while a process owns the job: another study process
//              sharing the output folder skips it and waits for it at the end;
//   job.key    the key the folder's contents were made with; a different key
//              (a changed parameter) wipes the folder and starts afresh;
//   job.done   the key, written atomically once the job has succeeded: the
//              job is then skipped by every later run;
//   job.log    the program's stdout and stderr;
//   job.elapsed  wall time of the job so far, rewritten at each progress
//              interval while it runs;
//   job.seconds  wall time of the successful run: with a resumed job, the
//              sum over its runs (job.elapsed of the runs it resumes, plus
//              its own; a killed run's last interval is not counted).
// A compress job whose checkpoint exists (same key) is resumed from it.

#include <iosfwd>
#include <string>
#include <vector>

#include "study_plan.hpp"

namespace cellstress::study {

enum class JobStatus { pending, skipped, ran, failed, not_run };

struct JobResult {
  JobStatus status = JobStatus::pending;
  double seconds = 0;  // wall time that made the result, over resumed runs (from job.seconds when skipped)
  int exit_code = 0;
};

// Runs every job; returns one result per job, in the same order. Progress
// lines (job started, finished, running jobs with the last line of their log,
// jobs done, time left) go to `progress`.
std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel, std::ostream& progress);

const char* status_name(JobStatus status);

}  // namespace cellstress::study
