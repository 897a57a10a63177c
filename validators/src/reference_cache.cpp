// ReferenceCache: the key (a hash of every input of the solve) and the binary file format:
// magic, version, frame and vertex counts, then per frame its figures and raw doubles, so a
// cached frame reads back bit for bit.
#include <fmt/format.h>

#include <ccm/util/atomic_file.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <type_traits>

namespace ccm::validators {
namespace {

constexpr char kMagic[8] = {'C', 'C', 'M', 'R', 'E', 'F', '0', '1'};

// FNV-1a over bytes, two streams with different offset bases.
class Hasher {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      a_ = (a_ ^ p[i]) * 0x100000001b3ull;
      b_ = (b_ ^ p[i]) * 0x100000001b3ull;
      b_ ^= b_ >> 29;
    }
  }
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) {
    value(s.size());
    bytes(s.data(), s.size());
  }
  void affine(const Affine& a) { bytes(a.matrix().data(), 16 * sizeof(double)); }
  std::string hex() const { return fmt::format("{:016x}{:016x}", a_, b_); }

 private:
  std::uint64_t a_ = 0xcbf29ce484222325ull;
  std::uint64_t b_ = 0x84222325cbf29ce4ull;
};

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Reader {
 public:
  explicit Reader(std::vector<char> data) : data_(std::move(data)) {}
  template <class T>
  bool get(T& v) {
    if (data_.size() - at_ < sizeof v) return false;
    std::memcpy(&v, data_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  bool done() const { return at_ == data_.size(); }

 private:
  std::vector<char> data_;
  std::size_t at_ = 0;
};

}  // namespace

std::string elastic_cache_key(const Rig& rig, const ElasticOptions& o,
                              std::span<const Pose> poses) {
  Hasher h;
  h.value(ElasticReference::kSolverVersion);
  for (const double v :
       {o.cell_size, o.facet_distance, o.core_radius, o.core_stop, o.poisson_ratio,
        o.contact_gap, o.contact_reach, o.contact_stiffness, o.solve_reach, o.max_step_deg,
        o.tolerance, o.step_tolerance})
    h.value(v);
  h.value(o.max_iterations);
  const Mesh& mesh = rig.bind_mesh;
  h.value(mesh.positions.size());
  h.bytes(mesh.positions.data(), mesh.positions.size() * sizeof(Vec3));
  h.value(mesh.triangles.size());
  h.bytes(mesh.triangles.data(), mesh.triangles.size() * sizeof(Triangle));
  h.value(rig.weights.vertex_count());
  for (std::size_t v = 0; v < rig.weights.vertex_count(); ++v)
    for (const Influence& i : rig.weights.of(v)) {
      h.value(i.bone);
      h.value(i.weight);
    }
  h.value(rig.skeleton.bone_count());
  for (const Bone& b : rig.skeleton.bones()) {
    h.value(b.parent);
    h.affine(b.local_bind);
  }
  for (const Joint& j : rig.joints) {
    h.value(j.parent_bone);
    h.value(j.child_bone);
    h.bytes(j.centre.data(), 3 * sizeof(double));
    h.bytes(j.limb_axis.data(), 3 * sizeof(double));
    h.value(j.bind_radius);
    h.value(j.region_half_width);
  }
  h.value(rig.limb_radius);
  h.value(poses.size());
  for (const Pose& p : poses) {
    h.value(p.local.size());
    for (const Affine& a : p.local) h.affine(a);
  }
  return h.hex();
}

ReferenceCache::ReferenceCache(std::filesystem::path folder) : folder_(std::move(folder)) {}

std::filesystem::path ReferenceCache::default_folder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "ccm-suite" / "reference";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "ccm-suite" / "reference";
  return {};
}

std::filesystem::path ReferenceCache::path_of(const std::string& key) const {
  return folder_ / (key + ".ccmref");
}

std::optional<std::vector<ElasticFrame>> ReferenceCache::load(const std::string& key,
                                                              std::size_t frame_count,
                                                              std::size_t vertex_count) const {
  if (!enabled()) return std::nullopt;
  std::ifstream in(path_of(key), std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<char> bytes;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  Reader r(std::move(bytes));
  char magic[8];
  std::uint64_t frames = 0, vertices = 0;
  for (char& c : magic)
    if (!r.get(c)) return std::nullopt;
  if (std::memcmp(magic, kMagic, 8) != 0 || !r.get(frames) || !r.get(vertices) ||
      frames != frame_count || vertices != vertex_count)
    return std::nullopt;
  std::vector<ElasticFrame> out(frame_count);
  for (ElasticFrame& f : out) {
    std::uint64_t inverted = 0;
    std::uint8_t converged = 0;
    if (!r.get(f.iterations) || !r.get(f.residual) || !r.get(inverted) || !r.get(converged))
      return std::nullopt;
    f.inverted_tets = inverted;
    f.converged = converged != 0;
    f.positions.resize(vertex_count);
    for (Vec3& p : f.positions)
      for (int k = 0; k < 3; ++k)
        if (!r.get(p[k])) return std::nullopt;
  }
  if (!r.done()) return std::nullopt;
  return out;
}

std::string ReferenceCache::store(const std::string& key,
                                  const std::vector<ElasticFrame>& frames) const {
  if (!enabled()) return {};
  std::string data(kMagic, 8);
  const std::uint64_t vertices = frames.empty() ? 0 : frames.front().positions.size();
  put(data, static_cast<std::uint64_t>(frames.size()));
  put(data, vertices);
  for (const ElasticFrame& f : frames) {
    if (f.positions.size() != vertices) return "frames of different sizes";
    put(data, f.iterations);
    put(data, f.residual);
    put(data, static_cast<std::uint64_t>(f.inverted_tets));
    put(data, static_cast<std::uint8_t>(f.converged));
    for (const Vec3& p : f.positions)
      for (int k = 0; k < 3; ++k) put(data, p[k]);
  }
  try {
    write_text_atomically(path_of(key), data, Overwrite::kYes);
  } catch (const std::exception& error) {
    return error.what();
  }
  return {};
}

}  // namespace ccm::validators
