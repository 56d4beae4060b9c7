#include "cellstress/io/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

using cellstress::io::format_duration;
using cellstress::io::Progress;

TEST(Progress, ShowsStageFractionRateAndTimeLeft) {
  std::ostringstream out;
  Progress progress("compress", 100, "steps", out, 0.0);
  progress.update(50, "phi 0.80");
  const std::string line = out.str();
  EXPECT_NE(line.find("[compress] 50/100 steps (50.0%)"), std::string::npos) << line;
  EXPECT_NE(line.find("steps/s"), std::string::npos) << line;
  EXPECT_NE(line.find("left"), std::string::npos) << line;
  EXPECT_NE(line.find("phi 0.80"), std::string::npos) << line;
}

TEST(Progress, AResumedRunCountsItsRateFromWhereItStarted) {
  std::ostringstream out;
  Progress progress("compress", 2000, "steps", out, 0.0);
  progress.start_from(1000);
  while (progress.elapsed_seconds() < 0.01) {
  }
  progress.update(1001);
  const std::string line = out.str();
  // One step in at least 10 ms: at most 100 steps/s (1001 / 0.01 s would be 1e5).
  const auto rate_at = line.find(", ") + 2;
  EXPECT_LE(std::stod(line.substr(rate_at)), 100.0) << line;
  EXPECT_NE(line.find("1001/2000 steps"), std::string::npos) << line;
}

TEST(Progress, RespectsTheInterval) {
  std::ostringstream out;
  Progress progress("stage", 10, "items", out, 3600.0);
  progress.update(1);
  progress.update(2);
  EXPECT_TRUE(out.str().empty());
  progress.finish("ok");
  EXPECT_NE(out.str().find("[stage] done in"), std::string::npos);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(12.34), "12.3s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
}
