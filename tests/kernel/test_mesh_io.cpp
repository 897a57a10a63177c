#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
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
  write_mesh(path, mesh, Overwrite::kNo);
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
  write_mesh(path, mesh, Overwrite::kNo);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.triangle_count(), mesh.triangle_count());
  EXPECT_NEAR(signed_volume(back), signed_volume(mesh), 1e-4);
}

TEST(MeshIo, RefusesToOverwriteUnlessAsked) {
  const Mesh mesh = make_cylinder_scene({.rings = 8, .segments = 8}).rig.bind_mesh;
  const fs::path path = scratch("twice.obj");
  fs::remove(path);
  write_mesh(path, mesh, Overwrite::kNo);
  EXPECT_THROW(write_mesh(path, mesh, Overwrite::kNo), InputError);
  EXPECT_NO_THROW(write_mesh(path, mesh, Overwrite::kYes));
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

// Bad files: each is refused with a MeshError that names the file and the problem.
std::string read_error(const std::string& name, const std::string& contents) {
  const fs::path path = scratch(name);
  std::ofstream(path, std::ios::binary) << contents;
  try {
    read_mesh(path);
  } catch (const MeshError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(path.string() + ": ")) << name;
    return message;
  }
  ADD_FAILURE() << name << " was read without an error";
  return {};
}

const char* const kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
    "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(MeshIoBadInput, NonFiniteCoordinates) {
  EXPECT_THAT(read_error("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("line 4: 'nan' is not a finite number (vertex 1)"));
  EXPECT_THAT(read_error("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n"),
              HasSubstr("line 3: vertex 3 has a non-finite coordinate '1e999'"));
  EXPECT_THAT(read_error("nan.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"),
              HasSubstr("line 12: '-inf' is not a finite number"));
  EXPECT_THAT(read_error("nan.stl",
                         "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                         "vertex 1 0 0\nvertex 0 NaN 0\nendloop\nendfacet\nendsolid x\n"),
              HasSubstr("line 6: 'NaN' is not a finite number"));
}

TEST(MeshIoBadInput, NonFiniteCoordinatesInABinaryPly) {
  // Binary floats pass the text scan; the mesh check after reading names the vertex.
  std::string ply(kPlyHeader);
  ply.replace(ply.find("ascii"), 5, "binary_little_endian");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, nan, 0};
  ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const unsigned char three = 3;
  const std::int32_t face[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&three), 1);
  ply.append(reinterpret_cast<const char*>(face), sizeof face);
  EXPECT_THAT(read_error("nan_binary.ply", ply), HasSubstr("vertex 2 has a non-finite coordinate"));
}

TEST(MeshIoBadInput, FaceIndicesOutOfRange) {
  EXPECT_THAT(read_error("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
              HasSubstr("line 6: face 0 refers to vertex 3 but the file has 3 vertices"));
  EXPECT_THAT(read_error("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"),
              HasSubstr("line 4: face refers to vertex -4 but only 3 vertices are defined"));
  // PLY indices are left to OpenMesh, whose complaint becomes the message.
  EXPECT_THAT(read_error("index.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
              HasSubstr("faces that cannot be added"));
}

TEST(MeshIoBadInput, DegenerateAndZeroAreaFaces) {
  EXPECT_THAT(read_error("repeat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 2\n"),
              HasSubstr("a degenerate face (it repeats a vertex)"));
  EXPECT_THAT(read_error("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 4\nf 2 1 3\n"),
              HasSubstr("triangle 1 (vertices 1, 0, 2) has zero area: a degenerate face"));
}

TEST(MeshIoBadInput, NonManifoldEdge) {
  // Three triangles on the edge 0-1: OpenMesh would split vertices to read it, silently.
  const std::string fin =
      "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  EXPECT_THAT(read_error("fin.off", fin), HasSubstr("a non-manifold edge"));
}

TEST(MeshIoBadInput, EmptyMeshes) {
  EXPECT_THAT(read_error("empty.off", "OFF\n0 0 0\n"), HasSubstr("empty mesh"));
  EXPECT_THAT(read_error("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), HasSubstr("empty mesh"));
}

TEST(MeshIoBadInput, HugeDeclaredCountsAreRefusedBeforeReading) {
  // Each would make OpenMesh allocate for 2^31 or more elements (std::bad_alloc).
  EXPECT_THAT(
      read_error("huge.off", "OFF\n2147483648 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      HasSubstr("the header declares 2147483648 vertices and 1 faces but the file has only"));
  std::string ply(kPlyHeader);
  ply.replace(ply.find("vertex 3"), 8, "vertex 3000000000");
  EXPECT_THAT(read_error("huge.ply", ply + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("the header declares 3000000000 vertex, 1 face elements"));
  std::string stl(80, ' ');
  const std::uint32_t triangles = 0x80000000u;
  stl.append(reinterpret_cast<const char*>(&triangles), 4);
  stl.append(50, '\0');
  EXPECT_THAT(read_error("huge.stl", stl), HasSubstr("the header declares 2147483648 triangles"));
  EXPECT_THAT(read_error("count.off", "OFF\n-3 1 0\n"),
              HasSubstr("the counts '-3 1' are not non-negative integers"));
}

TEST(MeshIoBadInput, TruncatedFiles) {
  EXPECT_THAT(
      read_error("cut.off",
                 "OFF\n4 2 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n0.0 0.0 1.0\n3 0 1 2\n"),
      HasSubstr("the file ends after 1 of its 2 faces: truncated"));
  // A binary PLY cut inside its vertices.
  std::string ply(kPlyHeader);
  ply.replace(ply.find("ascii"), 5, "binary_little_endian");
  EXPECT_THAT(read_error("cut.ply", ply + std::string(20, '\0')),
              HasSubstr("truncated or corrupt"));
  EXPECT_THAT(read_error("noheader.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
              HasSubstr("no end_header"));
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
