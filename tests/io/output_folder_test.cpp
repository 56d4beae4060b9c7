#include "cellstress/io/output_folder.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cellstress/io/atomic_file.hpp"

namespace fs = std::filesystem;
using cellstress::io::OutputFolder;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A fresh, empty parent folder for one test.
fs::path fresh_parent(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("cellstress_output_folder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

// The PID of a process that has ended and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

std::string staged_name(const std::string& target, pid_t pid) { return "." + target + ".partial-" + std::to_string(pid); }

}  // namespace

TEST(OutputFolder, NewTargetAppearsOnlyOnCommit) {
  const fs::path parent = fresh_parent("new");
  const fs::path target = parent / "out";
  OutputFolder folder(target.string());
  EXPECT_EQ(folder.target(), fs::canonical(parent) / "out");
  EXPECT_EQ(fs::path(folder.path()).filename(), staged_name("out", ::getpid()));
  put(fs::path(folder.path()) / "a.csv", "new\n");
  EXPECT_FALSE(fs::exists(target));
  folder.commit();
  EXPECT_EQ(slurp(target / "a.csv"), "new\n");
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
  EXPECT_THROW(folder.commit(), std::logic_error);
}

TEST(OutputFolder, CommitReplacesTheEarlierOutputWholeAndKeepsEntriesTheRunDoesNotWrite) {
  const fs::path parent = fresh_parent("replace");
  const fs::path target = parent / "out";
  put(target / "a.csv", "old a\n");
  put(target / "b.csv", "old b\n");
  put(target / "figures" / "old.dat", "old figure\n");
  put(target / "job.log", "the log of whoever runs the program\n");
  put(target / "notes" / "n.txt", "notes\n");
  put(target / "a.csv.tmp.1", "");  // not a process's temporary: PID 1 is alive
  const fs::path stale_temporary = target / ("b.csv.tmp." + std::to_string(dead_pid()));
  put(stale_temporary, "torn");
  struct stat log_before {};
  ASSERT_EQ(::stat((target / "job.log").c_str(), &log_before), 0);
  ::chmod(target.c_str(), 0750);

  OutputFolder folder(target.string());
  put(fs::path(folder.path()) / "a.csv", "new a\n");
  put(fs::path(folder.path()) / "figures" / "new.dat", "new figure\n");
  folder.commit();

  EXPECT_EQ(slurp(target / "a.csv"), "new a\n");
  EXPECT_EQ(slurp(target / "b.csv"), "old b\n");  // not written by this run: kept
  EXPECT_EQ(names_in(target / "figures"), std::set<std::string>{"new.dat"});  // replaced whole
  EXPECT_EQ(slurp(target / "notes" / "n.txt"), "notes\n");
  struct stat log_after {};
  ASSERT_EQ(::stat((target / "job.log").c_str(), &log_after), 0);
  EXPECT_EQ(log_after.st_ino, log_before.st_ino);  // the same file, so an open log or a lock stays valid
  EXPECT_TRUE(fs::exists(target / "a.csv.tmp.1"));
  EXPECT_FALSE(fs::exists(stale_temporary));
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms(0750));
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
}

TEST(OutputFolder, DestroyedBeforeCommitLeavesTheEarlierOutputAndNoStagedFolder) {
  const fs::path parent = fresh_parent("abandon");
  const fs::path target = parent / "out";
  put(target / "a.csv", "old\n");
  try {
    OutputFolder folder(target.string());
    put(fs::path(folder.path()) / "a.csv", "new, unfinished");
    throw std::runtime_error("a write failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(names_in(target), std::set<std::string>{"a.csv"});
  EXPECT_EQ(slurp(target / "a.csv"), "old\n");
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
}

TEST(OutputFolder, StagedFoldersOfEndedProcessesAreRemovedAndThoseOfLiveOnesKept) {
  const fs::path parent = fresh_parent("stale");
  const std::string dead = staged_name("out", dead_pid()), alive = staged_name("out", ::getppid()),
                    other_target = staged_name("other", dead_pid());
  for (const auto& name : {dead, alive, other_target}) put(parent / name / "cells.csv", "torn");
  {
    OutputFolder folder((parent / "out").string());
    EXPECT_EQ(names_in(parent), (std::set<std::string>{alive, other_target, staged_name("out", ::getpid())}));
  }
  EXPECT_EQ(names_in(parent), (std::set<std::string>{alive, other_target}));
}

TEST(OutputFolder, AnEarlierOutputSetAsideByAnEndedRunGoesBackWhenTheTargetIsMissing) {
  // What a run on a file system without RENAME_EXCHANGE leaves when it is
  // killed between its two renames.
  const fs::path parent = fresh_parent("aside");
  const std::string aside = ".out.replaced-" + std::to_string(dead_pid());
  put(parent / aside / "a.csv", "earlier\n");
  { OutputFolder folder((parent / "out").string()); }
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
  EXPECT_EQ(slurp(parent / "out" / "a.csv"), "earlier\n");
  // Killed after the second rename: the new output is in place, the aside one goes.
  put(parent / aside / "a.csv", "earlier still\n");
  { OutputFolder folder((parent / "out").string()); }
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
  EXPECT_EQ(slurp(parent / "out" / "a.csv"), "earlier\n");
}

TEST(OutputFolder, StagedPathOfMapsFilesInsideTheTargetOnly) {
  const fs::path parent = fresh_parent("inside");
  OutputFolder folder((parent / "out").string() + "/");  // a trailing separator names the same folder
  EXPECT_EQ(folder.target(), fs::canonical(parent) / "out");
  EXPECT_EQ(folder.staged_path_of((parent / "out" / "p.svg").string()), (fs::path(folder.path()) / "p.svg").string());
  EXPECT_EQ(folder.staged_path_of((parent / "out" / "sub" / ".." / "p.svg").string()),
            (fs::path(folder.path()) / "p.svg").string());
  EXPECT_EQ(folder.staged_path_of((parent / "p.svg").string()), (parent / "p.svg").string());
  EXPECT_EQ(folder.staged_path_of((parent / "outside" / "p.svg").string()), (parent / "outside" / "p.svg").string());
  EXPECT_EQ(folder.staged_path_of((parent / "out").string()), (parent / "out").string());
}

TEST(OutputFolder, AFileInTheWayIsAnErrorNamingTheTarget) {
  const fs::path parent = fresh_parent("file");
  put(parent / "out", "a file, not a folder");
  try {
    OutputFolder folder((parent / "out").string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((fs::canonical(parent) / "out").string() + ": exists and is not a folder"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
}

// A child stages a folder and holds an unfinished AtomicFile, then waits
// for the signal: both temporaries go, the earlier output stays, and the
// child ends by that signal.
class OutputFolderSignal : public ::testing::TestWithParam<int> {};

TEST_P(OutputFolderSignal, RemovesTheTemporariesAndEndsTheProgramBySignal) {
  const int signal = GetParam();
  const fs::path parent = fresh_parent("signal" + std::to_string(signal));
  const fs::path target = parent / "out";
  put(target / "a.csv", "old\n");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    OutputFolder folder(target.string());
    put(fs::path(folder.path()) / "figures" / "a.dat", "new");
    cellstress::io::AtomicFile single((parent / "single.txt").string());
    single.write("unfinished");
    [[maybe_unused]] const auto written = ::write(ready[1], "r", 1);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  EXPECT_EQ(names_in(parent),
            (std::set<std::string>{"out", staged_name("out", child), "single.txt.tmp." + std::to_string(child)}));
  ::kill(child, signal);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << status;
  EXPECT_EQ(names_in(parent), std::set<std::string>{"out"});
  EXPECT_EQ(names_in(target), std::set<std::string>{"a.csv"});
  EXPECT_EQ(slurp(target / "a.csv"), "old\n");
}

INSTANTIATE_TEST_SUITE_P(Signals, OutputFolderSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP));

TEST(OutputFolder, AnIgnoredSignalStaysIgnored) {
  const fs::path parent = fresh_parent("ignored");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGHUP, SIG_IGN);  // as nohup leaves it
    {
      OutputFolder folder((parent / "out").string());
      ::raise(SIGHUP);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_TRUE(names_in(parent).empty());  // the destructor removed the staged folder
}
