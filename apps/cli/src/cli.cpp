#include "cellstress/cli/cli.hpp"

#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "cellstress/io/input_error.hpp"

namespace po = boost::program_options;

namespace cellstress::cli {

po::variables_map parse_command_line(int argc, const char* const* argv, const po::options_description& options,
                                     const po::positional_options_description& positional) {
  po::variables_map values;
  try {
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), values);
    po::notify(values);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return values;
}

namespace {

std::string& current_input() {
  static std::string input;
  return input;
}

std::string while_working_on() {
  return current_input().empty() ? std::string() : " while working on " + current_input();
}

}  // namespace

void set_input(std::string input) { current_input() = std::move(input); }

int run_program(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n(" << program << " --help lists the options)\n";
    return exit_bad_input;
  } catch (const io::InputError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": error: out of memory" << while_working_on() << "\n";
    return exit_run_failure;
  } catch (const std::runtime_error& e) {
    const std::string context = while_working_on();
    std::cerr << program << ": error: " << e.what() << (context.empty() ? "" : " (" + context.substr(1) + ")") << "\n";
    return exit_run_failure;
  } catch (const std::exception& e) {
    const std::string context = while_working_on();
    std::cerr << program << ": internal error: " << e.what() << (context.empty() ? "" : " (" + context.substr(1) + ")")
              << "\n";
    return exit_run_failure;
  } catch (...) {
    std::cerr << program << ": internal error: an unknown exception" << while_working_on() << "\n";
    return exit_run_failure;
  }
}

}  // namespace cellstress::cli
