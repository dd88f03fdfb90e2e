#pragma once
// Errors that cross the library boundary. Parsers throw InputError (exit code 3),
// argument checks throw UsageError (exit code 2). The numeric core validates at
// its boundary and does not throw in hot loops.
#include <stdexcept>
#include <string>

namespace posegeo {

// Bad input data: carries the file and (1-based) line it was found at.
// what() is "FILE:LINE: message" (or "FILE: message" when line is 0, or just
// "message" when there is no file), as the CLI prints it after "posegeo: ".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, std::string message);
  explicit InputError(std::string message) : InputError({}, 0, std::move(message)) {}
  const std::string& file() const noexcept { return file_; }
  long line() const noexcept { return line_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  long line_;
  std::string message_;
};

// A bad argument or option (exit code 2). It is a std::invalid_argument, so the
// argument checks of the numeric layers (which throw std::invalid_argument for
// wrong sizes) reach the user the same way: exit 2 on the CLI, ValueError in Python.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace posegeo
