#include "cellstress/io/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace cellstress::io {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  if (seconds < 60) {
    std::snprintf(buffer, sizeof buffer, "%.1fs", seconds);
  } else if (seconds < 3600) {
    long s = std::lround(seconds);
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  } else {
    long m = std::lround(seconds / 60);
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", m / 60, m % 60);
  }
  return buffer;
}

Progress::Progress(std::string stage, double total, std::string unit, std::ostream& out, double interval_seconds)
    : stage_(std::move(stage)),
      total_(total),
      unit_(std::move(unit)),
      out_(out),
      interval_(interval_seconds),
      terminal_(&out == &std::cerr && ::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::Progress(std::string stage, double total, std::string unit)
    : Progress(std::move(stage), total, std::move(unit), std::cerr, ::isatty(STDERR_FILENO) ? 0.25 : 10.0) {}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::start_from(double done) { first_done_ = last_done_ = done; }

void Progress::update(double done, const std::string& detail) {
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_) return;
  last_print_ = now;
  print(done, detail, false);
  last_done_ = done;
}

void Progress::finish(const std::string& detail) { print(last_done_, detail, true); }

void Progress::print(double done, const std::string& detail, bool final_line) {
  const double elapsed = elapsed_seconds();
  std::ostringstream line;
  line << "[" << stage_ << "] ";
  if (final_line) {
    line << "done in " << format_duration(elapsed);
  } else {
    line << done;
    if (total_ > 0) {
      char pct[16];
      std::snprintf(pct, sizeof pct, " (%.1f%%)", 100.0 * done / total_);
      line << "/" << total_ << " " << unit_ << pct;
    } else {
      line << " " << unit_;
    }
    const double since_start = done - first_done_;
    if (elapsed > 0 && since_start > 0) {
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.3g", since_start / elapsed);
      line << ", " << rate << " " << unit_ << "/s";
      if (total_ > 0) line << ", " << format_duration((total_ - done) * elapsed / since_start) << " left";
    }
  }
  if (!detail.empty()) line << ", " << detail;
  if (terminal_ && !final_line) {
    out_ << "\r\033[K" << line.str() << std::flush;
  } else {
    if (terminal_) out_ << "\r\033[K";
    out_ << line.str() << std::endl;
  }
}

}  // namespace cellstress::io
