// Writes the seed corpora of the mesh and rig fuzz targets from the suite's own generated
// scenes (small cylinders and an arm): every mesh format OpenMesh reads, every rig format
// the suite exports, each file prefixed with the format byte the targets expect
// (fuzz_input.hpp). Nothing binary is committed; scripts/run-fuzz.sh runs this.
//
// Usage: ccm-fuzz-seeds MESH_SEED_DIR RIG_SEED_DIR
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_seed(const fs::path& dir, const std::string& name, std::size_t format,
                const std::string& bytes) {
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.put(static_cast<char>(format));
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += digits[(v >> (6 * k)) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// A .gltf refers to its buffer by file name; the fuzz target sees one file, so the buffer is
// inlined as a data URI (which glTF allows) to keep the seed complete.
std::string inline_gltf_buffer(const fs::path& gltf) {
  std::string text = read_bytes(gltf);
  for (const auto& entry : fs::directory_iterator(gltf.parent_path())) {
    if (entry.path().extension() != ".bin") continue;
    const std::string uri = "\"" + entry.path().filename().string() + "\"";
    const auto at = text.find(uri);
    if (at == std::string::npos) continue;
    text.replace(
        at, uri.size(),
        "\"data:application/octet-stream;base64," + base64(read_bytes(entry.path())) + "\"");
  }
  return text;
}

struct NamedScene {
  std::string name;
  ccm::Scene scene;
};

std::vector<NamedScene> seed_scenes() {
  std::vector<NamedScene> scenes;
  scenes.push_back({"cylinder4x4", ccm::make_cylinder_scene({.rings = 4,
                                                             .segments = 4,
                                                             .bend_first_deg = 0.0,
                                                             .bend_last_deg = 90.0,
                                                             .bend_step_deg = 45.0})});
  scenes.push_back({"cylinder8x6", ccm::make_cylinder_scene({.rings = 8,
                                                             .segments = 6,
                                                             .bend_first_deg = 0.0,
                                                             .bend_last_deg = 150.0,
                                                             .bend_step_deg = 75.0})});
  scenes.push_back({"arm", ccm::make_arm_scene({.rings = 8,
                                                .segments = 5,
                                                .bend_first_deg = 0.0,
                                                .bend_last_deg = 90.0,
                                                .bend_step_deg = 90.0,
                                                .twist_first_deg = 0.0,
                                                .twist_last_deg = 90.0,
                                                .twist_step_deg = 90.0})});
  return scenes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ccm-fuzz-seeds MESH_SEED_DIR RIG_SEED_DIR\n");
    return 2;
  }
  try {
    const fs::path mesh_dir = argv[1], rig_dir = argv[2];
    fs::create_directories(mesh_dir);
    fs::create_directories(rig_dir);
    const fs::path scratch =
        fs::temp_directory_path() / ("ccm-fuzz-seeds-" + std::to_string(::getpid()));
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    std::size_t mesh_seeds = 0, rig_seeds = 0;
    for (const auto& [name, scene] : seed_scenes()) {
      const ccm::Mesh& mesh = scene.rig.bind_mesh;
      for (const std::string_view ext : ccm::fuzz::kMeshExtensions) {
        const fs::path file = scratch / (name + "." + std::string(ext));
        ccm::write_mesh(file, mesh, ccm::Overwrite::kNo);
        write_seed(mesh_dir, name + "." + std::string(ext),
                   ccm::fuzz::format_index(ccm::fuzz::kMeshExtensions, ext), read_bytes(file));
        ++mesh_seeds;
      }
      // Rigs: Collada holds one clip (see rig_export.hpp), so it gets the first clip only.
      ccm::Scene one_clip = scene;
      one_clip.animations.resize(1);
      for (const std::string_view ext : {"glb", "gltf", "dae", "fbx"}) {
        const fs::path dir = scratch / (name + "-" + std::string(ext));
        fs::create_directories(dir);
        const fs::path file = dir / (name + "." + std::string(ext));
        ccm::export_rig_scene(file, ext == "dae" ? one_clip : scene, ccm::Overwrite::kNo);
        const std::string bytes = ext == "gltf" ? inline_gltf_buffer(file) : read_bytes(file);
        write_seed(rig_dir, name + "." + std::string(ext),
                   ccm::fuzz::format_index(ccm::fuzz::kRigExtensions, ext), bytes);
        ++rig_seeds;
      }
      // A static OBJ through Assimp's reader too (no skeleton: the unskinned path).
      const fs::path obj = scratch / (name + "-static.obj");
      ccm::export_frame(obj, mesh, ccm::Overwrite::kNo);
      write_seed(rig_dir, name + ".obj", ccm::fuzz::format_index(ccm::fuzz::kRigExtensions, "obj"),
                 read_bytes(obj));
      ++rig_seeds;
    }
    fs::remove_all(scratch);
    std::printf("ccm-fuzz-seeds: %zu mesh seeds in %s, %zu rig seeds in %s\n", mesh_seeds,
                mesh_dir.c_str(), rig_seeds, rig_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ccm-fuzz-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
