#pragma once
// Progress: one status line for long work: stage, how far, rate, time left.
// On a terminal the line is redrawn in place; otherwise (logs, CI) a line is
// printed at most every `interval_seconds`. Output goes to stderr by default
// so that it never mixes with a program's results.

#include <chrono>
#include <iosfwd>
#include <string>

namespace cellstress::io {

class Progress {
 public:
  // total <= 0 means unknown: no percentage or time left is shown.
  Progress(std::string stage, double total, std::string unit, std::ostream& out, double interval_seconds);
  Progress(std::string stage, double total, std::string unit);

  // The count this run starts from (a resumed run): the rate and the time
  // left count only the units done since.
  void start_from(double done);
  // Reports that `done` units are finished; `detail` is appended (e.g. "phi 0.82").
  // Prints only when the interval has passed since the last line.
  void update(double done, const std::string& detail = "");
  // Prints the closing line: units done, wall time, mean rate.
  void finish(const std::string& detail = "");

  double elapsed_seconds() const;

 private:
  void print(double done, const std::string& detail, bool final_line);

  std::string stage_;
  double total_;
  std::string unit_;
  std::ostream& out_;
  double interval_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  double first_done_ = 0;
  double last_done_ = 0;
};

// "1h02m", "3m05s", "12.3s"
std::string format_duration(double seconds);

}  // namespace cellstress::io
