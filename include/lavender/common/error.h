// Errors that cross module boundaries.
//
// InputError is bad input from a user (a file, a key, a flag): the program
// reports its message and exits with status 2. Every other exception is a
// defect or an environment failure (exit status 1).
#pragma once

#include <stdexcept>
#include <string>

namespace lavender {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit statuses of the `lavender` program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    // a run failed, a regression, an internal error
inline constexpr int kExitBadInput = 2;   // an InputError

}  // namespace lavender
