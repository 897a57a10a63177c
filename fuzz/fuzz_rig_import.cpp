// libFuzzer target: ccm::import_and_complete_rig (kernel/io/src/rig_import*.cpp, through
// Assimp's glTF, Collada, FBX, DirectX .x and OBJ readers, then rig_completion.cpp). The
// first byte picks the format (fuzz_input.hpp), the rest is the file. An InputError is the
// expected answer to bad input; anything else escaping, a sanitizer report, or an imported
// scene that would put a non-finite number into a report (bind, pose or a skinned position)
// is a finding.
#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/io/rig_import.hpp>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_input.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_rig_import: %s\n", what);
  std::abort();
}

void check_scene(const ccm::Scene& scene) {
  const ccm::Rig& rig = scene.rig;
  for (const ccm::Affine& b : rig.skeleton.world_bind())
    if (!b.matrix().allFinite()) finding("a non-finite bind transform was accepted");
  if (!std::isfinite(rig.limb_radius) || !(rig.limb_radius > 0.0))
    finding("the limb radius is not a positive number");
  if (scene.animations.empty()) finding("a scene without animation was returned");
  const ccm::LinearBlendSkinning lbs(rig);
  std::vector<ccm::Vec3> out(rig.bind_mesh.vertex_count());
  for (const ccm::Animation& anim : scene.animations) {
    if (anim.frames.empty()) finding("an animation without frames was returned");
    for (const ccm::Frame& frame : anim.frames) {
      if (frame.pose.local.size() != rig.skeleton.bone_count())
        finding("a pose does not match the skeleton");
      for (const ccm::Affine& a : frame.pose.local)
        if (!a.matrix().allFinite()) finding("a non-finite pose was accepted");
    }
    // Skinning every frame would make each run slow; the ends of each clip are enough to
    // catch a transform that blows up.
    for (const ccm::Frame* frame : {&anim.frames.front(), &anim.frames.back()}) {
      lbs.deform(frame->pose, out);
      for (const ccm::Vec3& p : out)
        if (!p.allFinite()) finding("LBS of an accepted pose gives a non-finite position");
    }
  }
}

}  // namespace

// Assimp 5.2's FBX reader leaks its token lists on some malformed files (allocated and lost
// inside libassimp, nothing of ours on the path that owns them). Bounded per file and
// harmless for a process that imports a handful of rigs, so LeakSanitizer ignores leaks
// allocated inside libassimp; a leak of our own code is still a finding.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libassimp.so\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static ccm::fuzz::InputFile file("fuzz-rig-import");
  const auto& formats = ccm::fuzz::kRigExtensions;
  const auto path = file.write(formats[data[0] % formats.size()], data + 1, size - 1);
  try {
    check_scene(ccm::import_and_complete_rig(path));
  } catch (const ccm::InputError& e) {
    // Rejected with a message: the right answer to bad input.
    ccm::fuzz::trace_rejection(e);
  }
  return 0;
}
