#pragma once
// Benchmarks of the libraries that may be absent from a build (validators, renderers): each
// registers itself only when CMake found its library target.
namespace ccm::bench {

void register_optional_benchmarks();

}  // namespace ccm::bench
