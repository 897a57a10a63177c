#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ccm/kernel/cylinder_scene.hpp>
#include <ccm/kernel/errors.hpp>
#include <ccm/kernel/mesh_io.hpp>
#include <ccm/kernel/mesh_topology.hpp>
#include <filesystem>
#include <fstream>
#include <limits>

namespace ccm {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ccm-mesh-io-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

class MeshRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshRoundTrip, PreservesPositionsAndTriangles) {
  const Mesh mesh = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  const fs::path path = scratch("cyl." + GetParam());
  fs::remove(path);
  write_mesh(path, mesh);
  const Mesh back = read_mesh(path);
  ASSERT_EQ(back.vertex_count(), mesh.vertex_count());
  ASSERT_EQ(back.triangle_count(), mesh.triangle_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    EXPECT_LT((back.positions[v] - mesh.positions[v]).norm(), 1e-6) << v;
  EXPECT_NEAR(signed_volume(back), signed_volume(mesh), 1e-6);
}

// STL stores a triangle soup; OpenMesh's reader joins its vertices again, so it is covered by
// volume rather than by index order.
INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip, ::testing::Values("obj", "ply", "off"));

TEST(MeshIo, StlRoundTripKeepsTheVolume) {
  const Mesh mesh = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  const fs::path path = scratch("cyl.stl");
  fs::remove(path);
  write_mesh(path, mesh);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.triangle_count(), mesh.triangle_count());
  EXPECT_NEAR(signed_volume(back), signed_volume(mesh), 1e-4);
}

TEST(MeshIo, RefusesToOverwriteUnlessAsked) {
  const Mesh mesh = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  const fs::path path = scratch("twice.obj");
  fs::remove(path);
  write_mesh(path, mesh);
  EXPECT_THROW(write_mesh(path, mesh), InputError);
  EXPECT_NO_THROW(write_mesh(path, mesh, true));
}

TEST(MeshIo, MissingFileIsAClearError) {
  try {
    read_mesh("/nonexistent/arm.obj");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/arm.obj: no such file"));
  }
}

TEST(MeshIo, MalformedFileIsAClearError) {
  const fs::path path = scratch("garbage.off");
  std::ofstream(path) << "OFF\n3 1 0\n0 0 0\n1 0\nthis is not a number\n";
  EXPECT_THROW(read_mesh(path), MeshError);
}

TEST(MeshIo, NaNCoordinatesAreRejectedNamingTheVertex) {
  Mesh mesh = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  mesh.positions[5].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    validate_mesh(mesh, "nan.obj");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nan.obj: vertex 5 has a non-finite coordinate"));
  }
}

TEST(MeshTopology, DetectsNonManifoldAndOpenMeshes) {
  Mesh fin;  // three triangles sharing one edge: non-manifold
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const auto t = analyse_topology(fin);
  EXPECT_FALSE(t.manifold);
  EXPECT_FALSE(t.closed);
  Mesh open = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  open.triangles.pop_back();
  const auto o = analyse_topology(open);
  EXPECT_TRUE(o.manifold);
  EXPECT_FALSE(o.closed);
  EXPECT_EQ(o.boundary_edges, 3u);
}

}  // namespace
}  // namespace ccm
