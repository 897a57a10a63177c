// libFuzzer target: ccm::read_mesh (kernel/io/src/mesh_io.cpp, OpenMesh's OBJ / PLY / OFF / STL
// readers). The first byte picks the format (fuzz_input.hpp), the rest is the file.
// A MeshError (InputError) is the expected answer to bad input; anything else escaping,
// a sanitizer report, or a returned mesh that breaks the Mesh invariants is a finding.
#include <OpenMesh/Core/System/omstream.hh>
#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_io.hpp>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_mesh_io: %s\n", what);
  std::abort();
}

void check_invariants(const ccm::Mesh& mesh) {
  if (mesh.positions.empty() || mesh.triangles.empty()) finding("an empty mesh was accepted");
  for (const ccm::Vec3& p : mesh.positions)
    if (!p.allFinite()) finding("a non-finite position was accepted");
  const auto n = mesh.positions.size();
  for (const ccm::Triangle& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) finding("a triangle index is out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) finding("a triangle repeats a vertex");
  }
}

}  // namespace

// OpenMesh logs every line it cannot parse: on fuzzed input that is megabytes per second of
// stderr, which makes the target write-bound (10 executions per second instead of hundreds).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omlog().disable();
  omout().disable();
  omerr().disable();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static ccm::fuzz::InputFile file("fuzz-mesh-io");
  const auto& formats = ccm::fuzz::kMeshExtensions;
  const auto path = file.write(formats[data[0] % formats.size()], data + 1, size - 1);
  try {
    check_invariants(ccm::read_mesh(path));
  } catch (const ccm::InputError& e) {
    // Rejected with a message: the right answer to bad input.
    ccm::fuzz::trace_rejection(e);
  }
  return 0;
}
