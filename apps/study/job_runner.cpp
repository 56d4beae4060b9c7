#include "job_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cellstress/io/atomic_file.hpp"
#include "read_text.hpp"
#include "cellstress/io/progress.hpp"

namespace fs = std::filesystem;

namespace cellstress::study {
namespace {

using Clock = std::chrono::steady_clock;

void write_text(const fs::path& path, const std::string& text) {
  io::write_file_atomically(path.string(), [&](std::ostream& out) { out << text; });
}

// The last non-empty line of a log, with terminal redraws removed.
std::string last_log_line(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > 4096 ? size - 4096 : 0;
  in.seekg(start);
  std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : tail)
    if (c == '\r') c = '\n';
  std::istringstream lines(tail);
  std::string line, last;
  while (std::getline(lines, line))
    if (line.find_first_not_of(" \t\033[K") != std::string::npos) last = line;
  return last;
}

// Holds an exclusive flock on a job's lock file, released on destruction.
class JobLock {
 public:
  explicit JobLock(const fs::path& path) {
    fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot open lock file: " + std::strerror(errno));
  }
  ~JobLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  JobLock(const JobLock&) = delete;
  JobLock& operator=(const JobLock&) = delete;
  bool try_lock() { return ::flock(fd_, LOCK_EX | LOCK_NB) == 0; }

 private:
  int fd_ = -1;
};

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid > 0) return pid;
  // Child: dies with the study, so that a killed study leaves no job behind
  // writing into a folder that the next run will own.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);
  const int fd = ::open(log.c_str(), O_CREAT | O_WRONLY | O_APPEND, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  const int null_in = ::open("/dev/null", O_RDONLY);
  if (null_in >= 0) ::dup2(null_in, STDIN_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execv(args[0], args.data());
  const std::string message = "cannot run " + argv[0] + ": " + std::strerror(errno) + "\n";
  [[maybe_unused]] auto written = ::write(STDERR_FILENO, message.data(), message.size());
  ::_exit(127);
}

struct Running {
  std::size_t job;
  Clock::time_point start;
  double earlier_seconds;  // spent by the interrupted runs this one resumes
  std::unique_ptr<JobLock> lock;
  double seconds() const { return earlier_seconds + std::chrono::duration<double>(Clock::now() - start).count(); }
};

// A number written by this program, or 0 for an empty or unreadable file.
double read_seconds(const fs::path& path) {
  const std::string text = read_text(path);
  try {
    return text.empty() ? 0 : std::stod(text);
  } catch (const std::exception&) {
    return 0;
  }
}

class Scheduler {
 public:
  Scheduler(const std::vector<Job>& jobs, int parallel, std::ostream& progress)
      : jobs_(jobs), results_(jobs.size()), parallel_(parallel), progress_(progress), start_(Clock::now()) {}

  std::vector<JobResult> run() {
    auto last_status = Clock::now();
    while (true) {
      bool blocked_elsewhere = false;
      for (std::size_t k = 0; k < jobs_.size() && running_.size() < static_cast<std::size_t>(parallel_); ++k) {
        if (results_[k].status != JobStatus::pending || running_.count(k) || !dependencies_done(k)) continue;
        if (dependency_failed(k)) {
          results_[k].status = JobStatus::not_run;
          continue;
        }
        if (!start(k)) blocked_elsewhere = true;
      }
      if (running_.empty() && !blocked_elsewhere && !any_startable()) break;
      reap();
      if (Clock::now() - last_status > std::chrono::seconds(status_interval())) {
        print_running();
        last_status = Clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return results_;
  }

 private:
  static int status_interval() { return ::isatty(STDERR_FILENO) ? 5 : 30; }

  bool dependencies_done(std::size_t k) const {
    for (std::size_t d : jobs_[k].dependencies) {
      JobStatus s = results_[d].status;
      if (s == JobStatus::pending) return false;
    }
    return true;
  }
  bool dependency_failed(std::size_t k) const {
    for (std::size_t d : jobs_[k].dependencies) {
      JobStatus s = results_[d].status;
      if (s == JobStatus::failed || s == JobStatus::not_run) return true;
    }
    return false;
  }
  bool any_startable() const {
    for (std::size_t k = 0; k < jobs_.size(); ++k)
      if (results_[k].status == JobStatus::pending && dependencies_done(k)) return true;
    return false;
  }

  // Starts job k, or settles it as skipped. False when another process owns it.
  bool start(std::size_t k) {
    const Job& job = jobs_[k];
    const fs::path dir = job.dir;
    fs::create_directories(dir);
    auto lock = std::make_unique<JobLock>(dir / "job.lock");
    if (!lock->try_lock()) return false;
    if (read_text(dir / "job.done") == job.key) {
      results_[k].status = JobStatus::skipped;
      results_[k].seconds = read_seconds(dir / "job.seconds");
      say(job.name + ": already done, skipped");
      return true;
    }
    std::vector<std::string> argv = job.argv;
    double earlier_seconds = 0;
    if (read_text(dir / "job.key") != job.key) {
      for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename() != "job.lock") fs::remove_all(entry.path());
      write_text(dir / "job.key", job.key);
    } else if (!job.checkpoint.empty() && fs::exists(job.checkpoint)) {
      argv.push_back("--resume");
      earlier_seconds = read_seconds(dir / "job.elapsed");
      say(job.name + ": resuming from its checkpoint, after " + io::format_duration(earlier_seconds) + " before");
    }
    const pid_t pid = spawn(argv, dir / "job.log");
    pids_[pid] = k;
    running_[k] = Running{k, Clock::now(), earlier_seconds, std::move(lock)};
    write_text(dir / "job.elapsed", std::to_string(earlier_seconds));
    say(job.name + ": started");
    return true;
  }

  void reap() {
    // Only this scheduler's own children: waitpid(-1) would reap processes
    // started by other code in the same program.
    for (auto it = pids_.begin(); it != pids_.end();) {
      int status = 0;
      if (::waitpid(it->first, &status, WNOHANG) != it->first) {
        ++it;
        continue;
      }
      const std::size_t k = it->second;
      it = pids_.erase(it);
      const Job& job = jobs_[k];
      const double seconds = running_[k].seconds();
      // The lock is held until job.done is written, so that no other study
      // process sees the job unfinished and redoes it.
      const auto lock = std::move(running_[k].lock);
      running_.erase(k);  // before the progress line, which counts the running jobs
      JobResult& result = results_[k];
      result.seconds = seconds;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        result.status = JobStatus::ran;
        write_text(fs::path(job.dir) / "job.seconds", std::to_string(seconds));
        write_text(fs::path(job.dir) / "job.done", job.key);
        say(job.name + ": done in " + io::format_duration(seconds));
      } else {
        // Its checkpoint, if it left one, carries this time to the resumed run.
        write_text(fs::path(job.dir) / "job.elapsed", std::to_string(seconds));
        result.status = JobStatus::failed;
        result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        say(job.name + ": FAILED (exit " + std::to_string(result.exit_code) + "), see " + job.dir +
            "/job.log: " + last_log_line(fs::path(job.dir) / "job.log"));
      }
    }
  }

  std::string time_left() const {
    // Mean run time per stage of the jobs run so far, times the jobs left,
    // shared over the parallel slots.
    std::map<Stage, std::pair<double, int>> per_stage;
    for (std::size_t k = 0; k < jobs_.size(); ++k)
      if (results_[k].status == JobStatus::ran) {
        per_stage[jobs_[k].stage].first += results_[k].seconds;
        per_stage[jobs_[k].stage].second += 1;
      }
    // A stage with no job run yet counts as nothing: the estimate is then a
    // lower bound, marked so.
    double left = 0;
    bool lower_bound = false;
    for (std::size_t k = 0; k < jobs_.size(); ++k) {
      if (results_[k].status != JobStatus::pending) continue;
      auto it = per_stage.find(jobs_[k].stage);
      if (it == per_stage.end()) {
        lower_bound = true;
        continue;
      }
      double mean = it->second.first / it->second.second;
      left += mean;
      auto r = running_.find(k);
      if (r != running_.end())
        left -= std::min(mean, r->second.seconds());
    }
    if (lower_bound && left == 0) return "?";
    return (lower_bound ? ">" : "") + io::format_duration(left / parallel_);
  }

  void say(const std::string& what) {
    std::size_t done = 0;
    for (const auto& r : results_)
      if (r.status != JobStatus::pending) ++done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    progress_ << "[study] " << what << "  (" << done << "/" << jobs_.size() << " jobs done, " << running_.size()
              << " running, " << io::format_duration(elapsed) << " elapsed, " << time_left() << " left)"
              << std::endl;
  }

  // Also records each running job's time so far (job.elapsed), which a
  // resumed run adds to its own: a killed study loses at most one interval.
  void print_running() {
    for (const auto& [k, run] : running_) {
      const double seconds = run.seconds();
      write_text(fs::path(jobs_[k].dir) / "job.elapsed", std::to_string(seconds));
      progress_ << "[study]   running " << jobs_[k].name << " for " << io::format_duration(seconds) << ": "
                << last_log_line(fs::path(jobs_[k].dir) / "job.log") << std::endl;
    }
  }

  const std::vector<Job>& jobs_;
  std::vector<JobResult> results_;
  int parallel_;
  std::ostream& progress_;
  Clock::time_point start_;
  std::map<std::size_t, Running> running_;
  std::map<pid_t, std::size_t> pids_;
};

}  // namespace

const char* status_name(JobStatus status) {
  switch (status) {
    case JobStatus::pending: return "pending";
    case JobStatus::skipped: return "skipped (done before)";
    case JobStatus::ran: return "ran";
    case JobStatus::failed: return "FAILED";
    case JobStatus::not_run: return "not run (an input failed)";
  }
  return "?";
}

std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel, std::ostream& progress) {
  return Scheduler(jobs, parallel, progress).run();
}

}  // namespace cellstress::study
