// validate_rig: the checks every deformer relies on before it indexes anything.
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/rig.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <limits>
#include <string>

namespace ccm {
namespace {

Scene small_cylinder() {
  CylinderParams p;
  p.rings = 24;
  p.segments = 16;
  return make_cylinder_scene(p);
}

std::uint32_t first_procedural_vertex(const Rig& rig) {
  for (std::size_t v = 0; v < rig.layout.kind.size(); ++v)
    if (rig.layout.kind[v] == ClusterKind::kProcedural) return static_cast<std::uint32_t>(v);
  return 0;
}

TEST(ValidateRig, AcceptsTheGeneratedCylinder) {
  const Scene scene = small_cylinder();
  EXPECT_NO_THROW(validate_rig(scene.rig));
}

TEST(ValidateRig, RejectsANonFiniteProceduralWeightNamingTheVertex) {
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Scene scene = small_cylinder();
    Rig& rig = scene.rig;
    ASSERT_EQ(rig.layout.procedural_weight.size(), rig.bind_mesh.vertex_count());
    const std::uint32_t v = first_procedural_vertex(rig);
    ASSERT_EQ(rig.layout.kind[v], ClusterKind::kProcedural);
    rig.layout.procedural_weight[v] = bad;
    try {
      validate_rig(rig);
      FAIL() << "expected InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("vertex " + std::to_string(v)), std::string::npos)
          << e.what();
    }
    // Before the check, CCM bound this rig and bulged the procedural cluster into NaN.
    EXPECT_THROW(ControlClusterMethod(rig, {}, {}), InputError);
  }
}

}  // namespace
}  // namespace ccm
