#pragma once
// InputError: bad input, located. what() reads "FILE:LINE: MESSAGE" (or
// "FILE: MESSAGE" when no line applies: line 0, as for a packing made in
// memory), so that every program can print it
// as it is and exit non-zero.

#include <stdexcept>
#include <string>

namespace cellstress::io {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, long line, const std::string& message);
  InputError(const std::string& file, const std::string& message);

  const std::string& file() const { return file_; }
  long line() const { return line_; }  // 0 when not tied to a line
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  long line_;
  std::string message_;
};

}  // namespace cellstress::io
