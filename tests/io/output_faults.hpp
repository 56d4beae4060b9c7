#pragma once
// Fault injection for the programs' output folders (docs/io.md, "An output
// folder is one unit"): running a program with a write that fails
// (tests/io/write_fault.cpp, preloaded) or killing it after a delay, and
// reading back a folder tree to compare it byte for byte.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace cellstress::output_faults {

namespace fs = std::filesystem;

// Every entry under folder: relative path -> content ("<folder>" for a folder).
using Tree = std::map<std::string, std::string>;

inline Tree read_tree(const fs::path& folder) {
  Tree tree;
  if (!fs::exists(folder)) return tree;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).string();
    if (entry.is_directory()) {
      tree[name] = "<folder>";
      continue;
    }
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream content;
    content << in.rdbuf();
    tree[name] = content.str();
  }
  return tree;
}

inline void write_tree(const fs::path& folder, const Tree& tree) {
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const auto& [name, content] : tree) {
    if (content == "<folder>") {
      fs::create_directories(folder / name);
      continue;
    }
    std::ofstream(folder / name, std::ios::binary) << content;
  }
}

inline std::size_t regular_files(const Tree& tree) {
  std::size_t n = 0;
  for (const auto& [name, content] : tree) n += content != "<folder>";
  return n;
}

inline std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

// Starts argv[0] with argv, `environment` added (NAME=VALUE), stdout to
// /dev/null and stderr to `errors`.
inline pid_t start(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
                   const fs::path& errors) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  for (const auto& setting : environment) ::putenv(const_cast<char*>(setting.c_str()));
  const int null = ::open("/dev/null", O_WRONLY);
  const int err = ::open(errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(null, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execv(args[0], args.data());
  ::_exit(127);
}

// The exit code, or 128 + the signal that ended the process.
inline int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The environment that makes the `failing`-th file a program writes fail
// halfway (tests/io/write_fault.cpp, built as `library`). AddressSanitizer
// builds want their runtime first among the loaded libraries; they are told
// that the preloaded one may come before it.
inline std::vector<std::string> failing_write(const std::string& library, int failing) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  return {"LD_PRELOAD=" + library, "CELLSTRESS_FAIL_WRITE=" + std::to_string(failing),
          "ASAN_OPTIONS=verify_asan_link_order=0" + (asan ? ":" + std::string(asan) : std::string())};
}

inline int run(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
               const fs::path& errors) {
  return wait_for(start(argv, environment, errors));
}

struct Ended {
  pid_t pid;
  int code;  // as wait_for
};

// Runs the program and sends it `signal` `delay` after it started or, when
// `after_path` is given (a function of the PID), `delay` after that path
// appeared; a program that ends before gets no signal.
template <class PathOfPid>
Ended run_and_signal(const std::vector<std::string>& argv, int signal, std::chrono::microseconds delay,
                     const fs::path& errors, PathOfPid after_path) {
  const pid_t pid = start(argv, {}, errors);
  int status = 0;
  const auto ended = [&] { return ::waitpid(pid, &status, WNOHANG) == pid; };
  const fs::path path = after_path(pid);
  bool done = false;
  while (!path.empty() && !fs::exists(path) && !(done = ended()))
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  if (!done) {
    std::this_thread::sleep_for(delay);
    ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
  }
  return {pid, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)};
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream content;
  content << in.rdbuf();
  return content.str();
}

// What the signalled runs of check_signals left in the target.
struct Outcomes {
  int earlier = 0, complete = 0, staged_left = 0;
};

// Runs argv, which writes into target, and sends it `signal` at random points:
// for each seed, delays drawn from [0, 1.3 run_time) after the start and from
// [0, write_time) after its staged folder .NAME.partial-PID appeared. After
// each run target must hold `earlier` or `complete`, byte for byte (it is put
// back to `earlier` for the next run), and beside target there may be only
// staged folders of SIGKILLed runs, none after another signal; a last whole
// run removes those.
inline Outcomes check_signals(const std::vector<std::string>& argv, const fs::path& target, const Tree& earlier,
                              const Tree& complete, int signal, std::chrono::microseconds run_time,
                              std::chrono::microseconds write_time, const fs::path& errors) {
  Outcomes outcomes;
  const fs::path parent = target.parent_path();
  const auto staged = [&](pid_t pid) { return parent / ("." + target.filename().string() + ".partial-" + std::to_string(pid)); };
  std::set<std::string> killed_staged;
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 random(seed);
    for (int k = 0; k < 6; ++k) {
      const bool from_staging = k % 2 == 1;
      const auto longest = from_staging ? write_time : run_time * 13 / 10;
      const auto delay = std::chrono::microseconds(std::uniform_int_distribution<long>(0, longest.count() - 1)(random));
      const Ended run = run_and_signal(argv, signal, delay, errors,
                                       [&](pid_t pid) { return from_staging ? staged(pid) : fs::path(); });
      const std::string where = "seed " + std::to_string(seed) + ", delay " + std::to_string(delay.count()) + " us" +
                                (from_staging ? " after staging" : "") + ", exit " + std::to_string(run.code);
      EXPECT_TRUE(run.code == 0 || run.code == 128 + signal) << where << ": " << read_text(errors);
      const Tree now = read_tree(target);
      if (now == earlier) {
        ++outcomes.earlier;
      } else if (now == complete) {
        ++outcomes.complete;
        write_tree(target, earlier);
      } else {
        ADD_FAILURE() << where << ": " << target << " holds neither the earlier nor the complete new output";
        write_tree(target, earlier);
      }
      if (signal == SIGKILL && fs::exists(staged(run.pid))) {
        ++outcomes.staged_left;
        killed_staged.insert(staged(run.pid).filename().string());
      }
      for (const std::string& name : names_in(parent))
        EXPECT_TRUE(name == target.filename() || killed_staged.count(name)) << where << ": " << name << " left behind";
    }
  }
  EXPECT_EQ(run(argv, {}, errors), 0) << read_text(errors);
  EXPECT_EQ(names_in(parent), std::set<std::string>{target.filename().string()});
  write_tree(target, earlier);
  return outcomes;
}

// Runs argv, which writes into target, with the k-th file it writes failing
// halfway (k = 1, 2, ... up to max_writes, until a run writes fewer files and
// succeeds): each failed run must exit 1 saying so and leave `earlier` in
// target, byte for byte, with nothing beside it. Returns how many runs
// failed, that is how many files the program writes.
inline int check_failing_writes(const std::vector<std::string>& argv, const fs::path& target, const Tree& earlier,
                                const std::string& fault_library, int max_writes, const fs::path& errors) {
  int failing = 1;
  for (; failing <= max_writes; ++failing) {
    const int code = run(argv, failing_write(fault_library, failing), errors);
    if (code == 0) break;  // fewer files than `failing`: nothing failed
    EXPECT_EQ(code, 1) << "write " << failing << ": " << read_text(errors);
    EXPECT_NE(read_text(errors).find("No space left on device"), std::string::npos) << read_text(errors);
    EXPECT_EQ(read_tree(target), earlier) << "write " << failing;
    EXPECT_EQ(names_in(target.parent_path()), std::set<std::string>{target.filename().string()}) << "write " << failing;
  }
  return failing - 1;
}

}  // namespace cellstress::output_faults
