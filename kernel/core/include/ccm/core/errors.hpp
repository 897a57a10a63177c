#pragma once
// The exception types of the whole suite, and the one rule for choosing between them:
// - anything a file, a scenario or a command-line value can cause is an InputError (or one of
//   its kinds below), whose message names the source (file, line, key, vertex) so the command
//   line can print it verbatim and exit 3 or 4;
// - a broken caller contract (spans of different sizes, an index out of range, a violated
//   precondition) is a LogicError: a bug in the caller, reported as internal (exit 7).
// Library code throws nothing else.
#include <stdexcept>
#include <string>

namespace ccm {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct MeshError : InputError {
  using InputError::InputError;
};
struct WeightError : InputError {
  using InputError::InputError;
};
struct SkeletonError : InputError {
  using InputError::InputError;
};
struct LogicError : std::logic_error {
  using std::logic_error::logic_error;
};

}  // namespace ccm
