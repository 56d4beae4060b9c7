#include "cellstress/cli/cli.hpp"

#include <iostream>
#include <new>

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
    std::cerr << program << ": error: out of memory\n";
    return exit_run_failure;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return exit_run_failure;
  }
}

}  // namespace cellstress::cli
