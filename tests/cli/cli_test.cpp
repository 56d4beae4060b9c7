// run_program: every exception becomes one message naming the program (and
// the input, for errors that do not name a file) and the documented exit code.
#include "cellstress/cli/cli.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellstress/io/input_error.hpp"

namespace cellstress::cli {
namespace {

struct Outcome {
  int code;
  std::string message;
};

Outcome run(const std::function<int()>& body) {
  ::testing::internal::CaptureStderr();
  const int code = run_program("prog", body);
  return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(RunProgram, ErrorsThatNameTheirFileOrOptionAreBadInput) {
  set_input("in.packing");
  const Outcome usage = run([]() -> int { throw UsageError("--kn must be positive"); });
  EXPECT_EQ(usage.code, exit_bad_input);
  EXPECT_EQ(usage.message, "prog: --kn must be positive\n(prog --help lists the options)\n");
  const Outcome input = run([]() -> int { throw io::InputError("in.packing", 7, "radius must be > 0"); });
  EXPECT_EQ(input.code, exit_bad_input);
  EXPECT_EQ(input.message, "prog: in.packing:7: radius must be > 0\n");
}

TEST(RunProgram, OutOfMemoryNamesTheInput) {
  set_input("in.packing");
  const Outcome outcome = run([]() -> int { throw std::bad_alloc(); });
  EXPECT_EQ(outcome.code, exit_run_failure);
  EXPECT_EQ(outcome.message, "prog: error: out of memory while working on in.packing\n");
#ifndef __SANITIZE_ADDRESS__
  // A real one: a petabyte. (AddressSanitizer ends the process on such a
  // request instead of throwing, so its build tests the thrown one only.)
  const Outcome real = run([]() -> int { return static_cast<int>(std::vector<char>(std::size_t{1} << 50).size()); });
  EXPECT_EQ(real.code, exit_run_failure);
  EXPECT_EQ(real.message, "prog: error: out of memory while working on in.packing\n");
#endif
}

TEST(RunProgram, LibraryExceptionsAreNamedAsInternalWithTheInput) {
  set_input("in.packing");
  const Outcome runtime = run([]() -> int { throw std::runtime_error("out.csv: cannot write: disk full"); });
  EXPECT_EQ(runtime.code, exit_run_failure);
  EXPECT_EQ(runtime.message, "prog: error: out.csv: cannot write: disk full (while working on in.packing)\n");
  const Outcome logic = run([]() -> int { return static_cast<int>(std::vector<int>{}.at(3)); });
  EXPECT_EQ(logic.code, exit_run_failure);
  EXPECT_EQ(logic.message.rfind("prog: internal error: ", 0), 0u) << logic.message;
  EXPECT_NE(logic.message.find("(while working on in.packing)\n"), std::string::npos) << logic.message;
  const Outcome unknown = run([]() -> int { throw 42; });
  EXPECT_EQ(unknown.code, exit_run_failure);
  EXPECT_EQ(unknown.message, "prog: internal error: an unknown exception while working on in.packing\n");
  // A filesystem error names its path.
  const Outcome filesystem = run([]() -> int {
    return static_cast<int>(std::filesystem::file_size("/no/such/file"));
  });
  EXPECT_NE(filesystem.message.find("/no/such/file"), std::string::npos) << filesystem.message;
}

TEST(RunProgram, WithoutAnInputTheMessageHasNoContext) {
  set_input("");
  EXPECT_EQ(run([]() -> int { throw std::bad_alloc(); }).message, "prog: error: out of memory\n");
  EXPECT_EQ(run([] { return 3; }).code, 3);
}

}  // namespace
}  // namespace cellstress::cli
