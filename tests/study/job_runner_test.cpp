#include "job_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace cellstress::study;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("cellstress_study_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A job that runs `script` in its own folder after appending its name to
// root/tally, which counts the runs.
Job shell_job(const fs::path& root, const std::string& name, const std::string& script, const std::string& key) {
  Job job;
  job.stage = Stage::compress;
  job.name = name;
  job.dir = (root / name).string();
  job.argv = {"/bin/sh", "-c",
              "cd " + job.dir + " && echo " + name + " >> " + (root / "tally").string() + "; " + script, "sh"};
  job.key = key;
  return job;
}

int count_lines(const fs::path& p, const std::string& word) {
  std::ifstream in(p);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line == word;
  return n;
}

}  // namespace

TEST(JobRunner, RunsDependenciesFirstAndSkipsFinishedJobsOnTheNextRun) {
  auto root = fresh_dir("deps");
  std::vector<Job> jobs = {shell_job(root, "a", "echo A > out.txt", "ka"),
                           shell_job(root, "b", "cat ../a/out.txt > out.txt", "kb")};
  jobs[1].dependencies = {0};
  std::ostringstream log;
  auto results = run_jobs(jobs, 2, log);
  ASSERT_EQ(results[0].status, JobStatus::ran) << log.str();
  ASSERT_EQ(results[1].status, JobStatus::ran) << log.str();
  EXPECT_EQ(slurp(root / "b" / "out.txt"), "A\n");
  EXPECT_EQ(slurp(root / "a" / "job.done"), "ka");

  results = run_jobs(jobs, 2, log);
  EXPECT_EQ(results[0].status, JobStatus::skipped);
  EXPECT_EQ(results[1].status, JobStatus::skipped);
  EXPECT_EQ(count_lines(root / "tally", "a"), 1);
  EXPECT_EQ(count_lines(root / "tally", "b"), 1);
}

TEST(JobRunner, AChangedKeyRedoesExactlyTheJobsWhoseKeyChanged) {
  auto root = fresh_dir("key");
  std::vector<Job> jobs = {shell_job(root, "a", "echo A > out.txt", "ka"),
                           shell_job(root, "b", "echo B > out.txt", "kb")};
  std::ostringstream log;
  run_jobs(jobs, 1, log);
  std::ofstream(root / "b" / "stale.txt") << "from the old parameters";
  jobs[1].key = "kb-changed";
  auto results = run_jobs(jobs, 1, log);
  EXPECT_EQ(results[0].status, JobStatus::skipped);
  EXPECT_EQ(results[1].status, JobStatus::ran);
  EXPECT_FALSE(fs::exists(root / "b" / "stale.txt")) << "a changed key must wipe the job's old outputs";
  EXPECT_EQ(count_lines(root / "tally", "b"), 2);
}

TEST(JobRunner, AFailedJobStopsItsDependentsButNotTheOthers) {
  auto root = fresh_dir("fail");
  std::vector<Job> jobs = {shell_job(root, "bad", "echo broken >&2; exit 3", "k1"),
                           shell_job(root, "after_bad", "true", "k2"), shell_job(root, "fine", "true", "k3")};
  jobs[1].dependencies = {0};
  std::ostringstream log;
  auto results = run_jobs(jobs, 1, log);
  EXPECT_EQ(results[0].status, JobStatus::failed);
  EXPECT_EQ(results[0].exit_code, 3);
  EXPECT_EQ(results[1].status, JobStatus::not_run);
  EXPECT_EQ(results[2].status, JobStatus::ran);
  EXPECT_NE(log.str().find("broken"), std::string::npos) << "the failure must show the log's last line";
  EXPECT_FALSE(fs::exists(root / "bad" / "job.done"));
}

TEST(JobRunner, AJobWithACheckpointOfTheSameKeyIsResumed) {
  auto root = fresh_dir("resume");
  Job job = shell_job(root, "c", "echo \"$@\" > args.txt; test -e checkpoint || { touch checkpoint; exit 9; }", "kc");
  job.checkpoint = (root / "c" / "checkpoint").string();
  std::ostringstream log;
  auto results = run_jobs({job}, 1, log);
  ASSERT_EQ(results[0].status, JobStatus::failed);  // killed half-way, say
  results = run_jobs({job}, 1, log);
  ASSERT_EQ(results[0].status, JobStatus::ran) << log.str();
  EXPECT_EQ(slurp(root / "c" / "args.txt"), "--resume\n");
}

TEST(JobRunner, AResumedJobsTimeAddsTheTimeOfTheRunsItResumes) {
  auto root = fresh_dir("resume_time");
  Job job = shell_job(root, "c", "test -e checkpoint || { sleep 0.6; touch checkpoint; exit 9; }; sleep 0.3", "kc");
  job.checkpoint = (root / "c" / "checkpoint").string();
  std::ostringstream log;
  ASSERT_EQ(run_jobs({job}, 1, log)[0].status, JobStatus::failed);
  const double first = std::stod(slurp(root / "c" / "job.elapsed"));
  EXPECT_GE(first, 0.6);
  const JobResult resumed = run_jobs({job}, 1, log)[0];
  ASSERT_EQ(resumed.status, JobStatus::ran) << log.str();
  EXPECT_GE(resumed.seconds, first + 0.3);
  EXPECT_NEAR(std::stod(slurp(root / "c" / "job.seconds")), resumed.seconds, 1e-5);  // 6 decimals written
  // Done: skipped with the same time.
  const JobResult skipped = run_jobs({job}, 1, log)[0];
  EXPECT_EQ(skipped.status, JobStatus::skipped);
  EXPECT_NEAR(skipped.seconds, resumed.seconds, 1e-5);
  // Started afresh (no checkpoint), the earlier time is not counted.
  fs::remove(root / "c" / "job.done");
  fs::remove(root / "c" / "checkpoint");
  ASSERT_EQ(run_jobs({job}, 1, log)[0].status, JobStatus::failed);
  EXPECT_LT(std::stod(slurp(root / "c" / "job.elapsed")), first + 0.3);
}

TEST(JobRunner, TwoRunnersSharingAFolderRunEachJobOnce) {
  auto root = fresh_dir("shared");
  std::vector<Job> jobs;
  for (int k = 0; k < 6; ++k) jobs.push_back(shell_job(root, "j" + std::to_string(k), "sleep 0.3", "k"));
  std::ostringstream log1, log2;
  std::vector<JobResult> r1, r2;
  std::thread first([&] { r1 = run_jobs(jobs, 2, log1); });
  std::thread second([&] { r2 = run_jobs(jobs, 2, log2); });
  first.join();
  second.join();
  int ran = 0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(count_lines(root / "tally", "j" + std::to_string(k)), 1) << "job " << k;
    ran += (r1[k].status == JobStatus::ran) + (r2[k].status == JobStatus::ran);
    EXPECT_NE(r1[k].status, JobStatus::failed);
    EXPECT_NE(r2[k].status, JobStatus::failed);
  }
  EXPECT_EQ(ran, 6);
}
