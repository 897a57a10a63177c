#pragma once
// The exception types through which bad input is reported. Each message names the source
// (file or generator) and the offending element, so the command line can print it verbatim.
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

}  // namespace ccm
