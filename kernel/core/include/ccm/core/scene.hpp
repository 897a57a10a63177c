#pragma once
// A scene: a rig and the animations run on it.
#include <ccm/core/animation.hpp>
#include <ccm/core/rig.hpp>
#include <string>
#include <vector>

namespace ccm {

struct Scene {
  std::string name;  // "cylinder", "arm", or the imported file's stem
  Rig rig;
  std::vector<Animation> animations;

  const Animation* find_animation(const std::string& animation_name) const;
};

}  // namespace ccm
