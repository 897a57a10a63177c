#include "import_result_wire.hpp"

#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <cstdint>
#include <cstring>
#include <map>
#include <new>
#include <type_traits>

namespace ccm::detail {
namespace {

enum class Outcome : std::uint8_t {
  kScene = 0,
  kInputError,
  kMeshError,
  kWeightError,
  kSkeletonError,
  kLogicError,
};

class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_size(std::size_t n) { put(static_cast<std::uint64_t>(n)); }
  void put_string(const std::string& s) {
    put_size(s.size());
    bytes_.append(s);
  }
  template <class T>
  void put_array(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_size(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  // Affine3d keeps its full 4x4 matrix: sent as it is, so the scene comes back bit for bit.
  void put_affine(const Affine& a) { bytes_.append(as_bytes(a.matrix()), sizeof(double) * 16); }
  void put_vec3(const Vec3& v) { bytes_.append(as_bytes(v), sizeof(double) * 3); }
  std::string take() { return std::move(bytes_); }

 private:
  template <class M>
  static const char* as_bytes(const M& m) {
    return reinterpret_cast<const char*>(m.data());
  }
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof value), sizeof value);
    return value;
  }
  // A count, checked against the bytes left (each item takes at least `item_bytes`), so that a
  // damaged message cannot ask for an absurd allocation.
  std::size_t get_size(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes) malformed();
    return static_cast<std::size_t>(n);
  }
  std::string get_string() {
    const std::size_t n = get_size(1);
    return std::string(take(n), n);
  }
  template <class T>
  std::vector<T> get_array() {
    std::vector<T> values(get_size(sizeof(T)));
    if (!values.empty())
      std::memcpy(values.data(), take(values.size() * sizeof(T)), values.size() * sizeof(T));
    return values;
  }
  Affine get_affine() {
    Affine a;
    std::memcpy(a.matrix().data(), take(sizeof(double) * 16), sizeof(double) * 16);
    return a;
  }
  Vec3 get_vec3() {
    Vec3 v;
    std::memcpy(v.data(), take(sizeof(double) * 3), sizeof(double) * 3);
    return v;
  }
  bool at_end() const { return at_ == bytes_.size(); }
  [[noreturn]] void malformed() const {
    throw InputError(
        fmt::format("{}: the importer's child process sent a malformed result", source_));
  }

 private:
  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_) malformed();
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::string& bytes_;
  const std::string& source_;
  std::size_t at_ = 0;
};

// A fresh log's examples are the first adds of each kind, in order, so replaying them and
// then the remaining counts through add() leaves `into` as the import would have.
void put_warnings(Writer& w, const WarningLog& log) {
  w.put_size(log.counts().size());
  for (const auto& [kind, count] : log.counts()) {
    w.put_string(kind);
    w.put_size(count);
  }
  w.put_size(log.examples().size());
  for (const std::string& example : log.examples()) w.put_string(example);
}

void replay_warnings(Reader& r, WarningLog* into) {
  std::map<std::string, std::size_t> counts;
  for (std::size_t i = 0, n = r.get_size(16); i < n; ++i) {
    std::string kind = r.get_string();
    counts[kind] = r.get_size(0);
  }
  std::vector<std::string> examples(r.get_size(8));
  for (std::string& example : examples) example = r.get_string();
  if (!into) return;
  for (const std::string& example : examples) {
    // An example is "kind: detail"; the longest kind that prefixes it is its own.
    const std::string* best = nullptr;
    for (const auto& [kind, count] : counts)
      if (count > 0 && example.starts_with(kind + ": ") && (!best || kind.size() > best->size()))
        best = &kind;
    if (!best) continue;
    into->add(*best, example.substr(best->size() + 2));
    --counts[*best];
  }
  for (const auto& [kind, left] : counts)
    for (std::size_t i = 0; i < left; ++i) into->add(kind, {});
}

void put_scene(Writer& w, const ImportedScene& imported) {
  const Scene& scene = imported.scene;
  w.put_string(scene.name);
  const Rig& rig = scene.rig;
  w.put_string(rig.name);
  w.put_size(rig.bind_mesh.positions.size());
  for (const Vec3& p : rig.bind_mesh.positions) w.put_vec3(p);
  w.put_array(rig.bind_mesh.triangles);
  w.put_size(rig.skeleton.bone_count());
  for (const Bone& bone : rig.skeleton.bones()) {
    w.put_string(bone.name);
    w.put(static_cast<std::int32_t>(bone.parent));
    w.put_affine(bone.local_bind);
  }
  w.put_size(rig.weights.bone_count());
  w.put_size(imported.influences.size());
  for (const std::vector<Influence>& list : imported.influences) w.put_array(list);
  w.put_array(rig.layout.kind);
  w.put_size(rig.layout.chains.size());
  for (const SplineChain& chain : rig.layout.chains) {
    w.put_array(chain.vertices);
    w.put(chain.derived_end_knots);
  }
  w.put_array(rig.layout.procedural_weight);
  w.put(static_cast<std::int32_t>(rig.layout.procedural_joint));
  w.put_size(rig.joints.size());
  for (const Joint& joint : rig.joints) {
    w.put_string(joint.name);
    w.put(static_cast<std::int32_t>(joint.parent_bone));
    w.put(static_cast<std::int32_t>(joint.child_bone));
    w.put_vec3(joint.centre);
    w.put_vec3(joint.limb_axis);
    w.put(joint.bind_radius);
    w.put(joint.region_half_width);
  }
  w.put(rig.limb_radius);
  w.put_size(scene.animations.size());
  for (const Animation& animation : scene.animations) {
    w.put_string(animation.name);
    w.put_size(animation.frames.size());
    for (const Frame& frame : animation.frames) {
      w.put(frame.angle_deg);
      w.put(frame.time_s);
      w.put_size(frame.pose.local.size());
      for (const Affine& a : frame.pose.local) w.put_affine(a);
    }
  }
}

// Rebuilt through the public constructors: the skeleton recomputes its world binds and the
// weights are normalised from the same lists (the same arithmetic on the same bits); both
// passed their checks in the child, and the warnings they counted come with the rest.
Scene get_scene(Reader& r, const std::string& source) {
  Scene scene;
  scene.name = r.get_string();
  Rig& rig = scene.rig;
  rig.name = r.get_string();
  rig.bind_mesh.positions.resize(r.get_size(sizeof(double) * 3));
  for (Vec3& p : rig.bind_mesh.positions) p = r.get_vec3();
  rig.bind_mesh.triangles = r.get_array<Triangle>();
  std::vector<Bone> bones(r.get_size(8 + 4 + 128));
  for (Bone& bone : bones) {
    bone.name = r.get_string();
    bone.parent = r.get<std::int32_t>();
    bone.local_bind = r.get_affine();
  }
  rig.skeleton = Skeleton(std::move(bones));
  const std::size_t weight_bones = r.get_size(0);
  std::vector<std::vector<Influence>> lists(r.get_size(8));
  for (std::vector<Influence>& list : lists) list = r.get_array<Influence>();
  if (!lists.empty())
    rig.weights =
        SkinWeights::from_lists(lists, weight_bones, WeightPolicy::kNormalise, source, nullptr);
  rig.layout.kind = r.get_array<ClusterKind>();
  rig.layout.chains.resize(r.get_size(8 + 4));
  for (SplineChain& chain : rig.layout.chains) {
    chain.vertices = r.get_array<std::uint32_t>();
    chain.derived_end_knots = r.get<std::uint32_t>();
  }
  rig.layout.procedural_weight = r.get_array<double>();
  rig.layout.procedural_joint = r.get<std::int32_t>();
  rig.joints.resize(r.get_size(8 + 8 + 64));
  for (Joint& joint : rig.joints) {
    joint.name = r.get_string();
    joint.parent_bone = r.get<std::int32_t>();
    joint.child_bone = r.get<std::int32_t>();
    joint.centre = r.get_vec3();
    joint.limb_axis = r.get_vec3();
    joint.bind_radius = r.get<double>();
    joint.region_half_width = r.get<double>();
  }
  rig.limb_radius = r.get<double>();
  scene.animations.resize(r.get_size(16));
  for (Animation& animation : scene.animations) {
    animation.name = r.get_string();
    animation.frames.resize(r.get_size(8 * 3));
    for (Frame& frame : animation.frames) {
      frame.angle_deg = r.get<double>();
      frame.time_s = r.get<double>();
      frame.pose.local.resize(r.get_size(128));
      for (Affine& a : frame.pose.local) a = r.get_affine();
    }
  }
  return scene;
}

std::string encode_error(Outcome outcome, const std::string& message) {
  Writer w;
  w.put(outcome);
  w.put_string(message);
  return w.take();
}

}  // namespace

std::string encode_import_outcome(const std::function<ImportedScene(WarningLog*)>& import,
                                  const std::string& source, const std::string& memory_note) {
  // The most derived kinds first: the parent throws the same type again.
  try {
    WarningLog log;
    const ImportedScene imported = import(&log);
    Writer w;
    w.put(Outcome::kScene);
    put_scene(w, imported);
    put_warnings(w, log);
    return w.take();
  } catch (const MeshError& e) {
    return encode_error(Outcome::kMeshError, e.what());
  } catch (const WeightError& e) {
    return encode_error(Outcome::kWeightError, e.what());
  } catch (const SkeletonError& e) {
    return encode_error(Outcome::kSkeletonError, e.what());
  } catch (const InputError& e) {
    return encode_error(Outcome::kInputError, e.what());
  } catch (const LogicError& e) {
    return encode_error(Outcome::kLogicError, e.what());
  } catch (const std::bad_alloc&) {
    return encode_error(
        Outcome::kInputError,
        fmt::format("{}: the importer ran out of memory on this file{}", source, memory_note));
  } catch (const std::exception& e) {
    return encode_error(Outcome::kInputError,
                        fmt::format("{}: the importer failed on this file: {}", source, e.what()));
  }
}

Scene decode_import_outcome(const std::string& bytes, const std::string& source,
                            WarningLog* warnings) {
  Reader r(bytes, source);
  const auto outcome = r.get<Outcome>();
  if (outcome != Outcome::kScene) {
    const std::string message = r.get_string();
    switch (outcome) {
      case Outcome::kInputError:
        throw InputError(message);
      case Outcome::kMeshError:
        throw MeshError(message);
      case Outcome::kWeightError:
        throw WeightError(message);
      case Outcome::kSkeletonError:
        throw SkeletonError(message);
      case Outcome::kLogicError:
        throw LogicError(message);
      default:
        r.malformed();
    }
  }
  Scene scene = get_scene(r, source);
  // The warnings follow the scene, so a message damaged inside the scene adds none.
  replay_warnings(r, warnings);
  if (!r.at_end()) r.malformed();
  return scene;
}

}  // namespace ccm::detail
