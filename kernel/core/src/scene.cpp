#include <ccm/core/scene.hpp>

namespace ccm {

const Animation* Scene::find_animation(const std::string& animation_name) const {
  for (const Animation& a : animations)
    if (a.name == animation_name) return &a;
  return nullptr;
}

}  // namespace ccm
