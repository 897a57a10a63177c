#pragma once
// What the fuzz targets share: the formats an input's first byte selects, and the file the
// rest of the input is written to. The targets go through the suite's real entry points,
// which take paths (the extension chooses the reader), so each input becomes a file in a
// per-process directory in /dev/shm (memory, not disk), removed at exit.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace ccm::fuzz {

// Formats of the mesh loader (OpenMesh) and of the rig importer (Assimp), indexed by the
// input's first byte modulo the count. make_seed_corpus.cpp writes seeds with these bytes.
inline constexpr std::array<std::string_view, 4> kMeshExtensions{"obj", "ply", "off", "stl"};
inline constexpr std::array<std::string_view, 6> kRigExtensions{"gltf", "glb", "dae",
                                                                "fbx",  "x",   "obj"};

template <std::size_t N>
std::size_t format_index(const std::array<std::string_view, N>& formats, std::string_view ext) {
  for (std::size_t i = 0; i < N; ++i)
    if (formats[i] == ext) return i;
  std::abort();
}

// With CCM_FUZZ_VERBOSE set (when replaying inputs by hand), prints why an input was
// rejected; silent while fuzzing, where millions of rejections are the normal case.
inline void trace_rejection(const std::exception& e) {
  static const bool verbose = std::getenv("CCM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
}

class InputFile {
 public:
  explicit InputFile(std::string_view target) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path base =
        fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    dir_ = base / ("ccm-" + std::string(target) + "-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Writes `size` bytes as input.<extension> (replacing the previous input) and returns it.
  std::filesystem::path write(std::string_view extension, const std::uint8_t* data,
                              std::size_t size) {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    path_ = dir_ / ("input." + std::string(extension));
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();  // the harness, not the input, is broken
    return path_;
  }

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
};

}  // namespace ccm::fuzz
