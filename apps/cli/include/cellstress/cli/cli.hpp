#pragma once
// What every program of the toolkit shares on its command line: the exit
// codes, the error for bad usage, choosing an option's value from a list,
// parsing with Boost.Program_options, and the one place where an error
// becomes a message and an exit code.
//
// Exit codes (README, "Exit codes"):
//   0  success;
//   1  run failure: the inputs were accepted but the work could not be done
//      (a write failed, a job of the study failed, the figures were required
//      and could not be drawn);
//   2  bad input or usage: an unknown or impossible option, or an input file
//      that cannot be read or breaks the method's rules (the message names
//      the file and line). Nothing was written.

#include <boost/program_options.hpp>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace cellstress::cli {

enum ExitCode : int { exit_success = 0, exit_run_failure = 1, exit_bad_input = 2 };

// A command line that cannot be run: an unknown option, a missing one, a
// value outside its range.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The choice named `value` for --option among `choices`; UsageError naming
// the choices otherwise.
template <typename Choice>
Choice pick(const std::string& option, const std::string& value,
            std::initializer_list<std::pair<const char*, Choice>> choices) {
  std::string known;
  for (const auto& [name, choice] : choices) {
    if (value == name) return choice;
    known += (known.empty() ? "" : "|") + std::string(name);
  }
  throw UsageError("--" + option + " must be " + known + ", not '" + value + "'");
}

// Parses and notifies; Boost's errors become UsageError.
boost::program_options::variables_map parse_command_line(
    int argc, const char* const* argv, const boost::program_options::options_description& options,
    const boost::program_options::positional_options_description& positional = {});

// Runs body and turns what it throws into a message on stderr prefixed with
// `program` and an exit code: UsageError and io::InputError (which name the
// option or the file) give exit_bad_input; any other exception gives
// exit_run_failure with the input named by set_input, if any:
// "PROGRAM: error: out of memory while working on INPUT" for std::bad_alloc,
// "PROGRAM: error: WHAT (while working on INPUT)" for std::runtime_error
// (ours name their files; the system's name the path), and
// "PROGRAM: internal error: WHAT (while working on INPUT)" for any other
// exception (the standard library's own text, e.g. a length_error).
// Returns body's code when it returns.
int run_program(const char* program, const std::function<int()>& body);

// The input the program works on (a file, a folder list), for the messages
// of run_program; set once the command line is parsed.
void set_input(std::string input);

}  // namespace cellstress::cli
