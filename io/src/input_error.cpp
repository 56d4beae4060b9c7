#include "cellstress/io/input_error.hpp"

namespace cellstress::io {

InputError::InputError(const std::string& file, long line, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message),
      file_(file),
      line_(line),
      message_(message) {}

InputError::InputError(const std::string& file, const std::string& message)
    : std::runtime_error(file + ": " + message), file_(file), line_(0), message_(message) {}

}  // namespace cellstress::io
