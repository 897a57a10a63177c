// ccm-reference-export: the suite's side of the FEniCSx anchor (tests/anchor, issue 26).
// Builds the default cylinder scene and the default ElasticReference, solves the bend
// animation's poses from 0 degrees up to the largest requested angle in sequence (each
// warm-started from the one before, as ElasticReference::solve requires), and writes JSON:
// the bind surface, the limb radius, the joint centre, the model parameters the reference
// used, and per requested angle the bones' skinning matrices and the reference surface.
//   usage: ccm-reference-export OUT.json [ANGLE_DEG ...]   (default angles: 30 60)
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace ccm;

// The model parameters the anchor rebuilds. ElasticOptions names them `core_radius` (x the
// local limb radius), `core_stop` (x the joint's bind radius short of the joint) and
// `poisson_ratio`; an ElasticOptions without them (the projective-dynamics model before
// issue 26) has none of the three, and the design's values are written instead, flagged.
struct ModelParameter {
  double value;
  bool from_options;
};

template <class Options>
ModelParameter core_radius(const Options& o) {
  if constexpr (requires { o.core_radius; })
    return {o.core_radius, true};
  else
    return {0.4, false};
}
template <class Options>
ModelParameter core_stop(const Options& o) {
  if constexpr (requires { o.core_stop; })
    return {o.core_stop, true};
  else
    return {0.6, false};
}
template <class Options>
ModelParameter poisson_ratio(const Options& o) {
  if constexpr (requires { o.poisson_ratio; })
    return {o.poisson_ratio, true};
  else
    return {0.45, false};
}

std::string num(double v) {
  return fmt::format("{:.17g}", v);
}

std::string vec3(const Vec3& v) {
  return fmt::format("[{},{},{}]", num(v.x()), num(v.y()), num(v.z()));
}

std::string points(const std::vector<Vec3>& ps) {
  std::string s = "[";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i) s += ',';
    s += vec3(ps[i]);
  }
  return s + "]";
}

std::string parameter(const char* name, const ModelParameter& p) {
  return fmt::format("\"{}\":{},\"{}_from_options\":{}", name, num(p.value), name,
                     p.from_options ? "true" : "false");
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ccm-reference-export OUT.json [ANGLE_DEG ...]\n");
    return 2;
  }
  std::vector<double> angles;
  for (int i = 2; i < argc; ++i) angles.push_back(std::stod(argv[i]));
  if (angles.empty()) angles = {30.0, 60.0};
  std::sort(angles.begin(), angles.end());

  const Scene scene = make_cylinder_scene();
  const Rig& rig = scene.rig;
  const Animation* bend = scene.find_animation("bend");
  if (bend == nullptr || rig.joints.size() != 1) throw InputError("cylinder: no bend animation");
  // The animation's poses from the bind pose up to the largest requested angle, in order.
  std::vector<Pose> poses;
  std::vector<double> pose_angles;
  for (const Frame& f : bend->frames) {
    if (f.angle_deg > angles.back() + 1e-9) break;
    poses.push_back(f.pose);
    pose_angles.push_back(f.angle_deg);
  }
  for (double a : angles)
    if (std::none_of(pose_angles.begin(), pose_angles.end(),
                     [a](double p) { return std::abs(p - a) < 1e-9; }))
      throw InputError(fmt::format("the bend animation has no frame at {} degrees", a));

  const validators::ElasticOptions options;
  const auto t0 = std::chrono::steady_clock::now();
  const validators::ElasticReference reference(rig, options);
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<validators::ElasticFrame> frames = reference.solve(poses);
  const auto t2 = std::chrono::steady_clock::now();
  const double build_s = std::chrono::duration<double>(t1 - t0).count();
  const double solve_s = std::chrono::duration<double>(t2 - t1).count();

  const Joint& joint = rig.joints.front();
  std::string out = "{";
  out += fmt::format("\"scene\":\"{}\",\"limb_radius\":{},\"joint_centre\":{},", scene.name,
                     num(rig.limb_radius), vec3(joint.centre));
  out += fmt::format("\"joint_bind_radius\":{},\"parent_bone\":{},\"child_bone\":{},",
                     num(joint.bind_radius), joint.parent_bone, joint.child_bone);
  out += "\"bind_surface\":{\"vertices\":" + points(rig.bind_mesh.positions) + ",\"triangles\":[";
  for (std::size_t t = 0; t < rig.bind_mesh.triangles.size(); ++t) {
    const auto& tri = rig.bind_mesh.triangles[t];
    out += fmt::format("{}[{},{},{}]", t ? "," : "", tri[0], tri[1], tri[2]);
  }
  out += "]},";
  const ModelParameter cr = core_radius(options), cs = core_stop(options),
                       nu = poisson_ratio(options);
  out += "\"model\":{" + parameter("core_radius", cr) + "," + parameter("core_stop", cs) + "," +
         parameter("poisson_ratio", nu) +
         fmt::format(",\"solver_version\":{},\"tet_count\":{},\"tet_vertex_count\":{}}},",
                     validators::ElasticReference::kSolverVersion, reference.tet_count(),
                     reference.tet_vertex_count());
  out +=
      fmt::format("\"build_s\":{},\"solve_s\":{},\"solved_angles\":[", num(build_s), num(solve_s));
  for (std::size_t i = 0; i < pose_angles.size(); ++i) {
    if (i) out += ',';
    out += num(pose_angles[i]);
  }
  out += "],\"frames\":[";
  bool first = true;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (std::none_of(angles.begin(), angles.end(),
                     [&](double a) { return std::abs(a - pose_angles[i]) < 1e-9; }))
      continue;
    const validators::ElasticFrame& f = frames[i];
    out += first ? "{" : ",{";
    first = false;
    out += fmt::format(
        "\"angle_deg\":{},\"converged\":{},\"iterations\":{},\"residual\":{},"
        "\"inverted_tets\":{},\"skinning_matrices\":[",
        num(pose_angles[i]), f.converged ? "true" : "false", f.iterations, num(f.residual),
        f.inverted_tets);
    const std::vector<Mat34> S = rig.skeleton.skinning_matrices(poses[i]);
    for (std::size_t b = 0; b < S.size(); ++b) {
      out += b ? ",[" : "[";
      for (int r = 0; r < 3; ++r)
        out += fmt::format("{}[{},{},{},{}]", r ? "," : "", num(S[b](r, 0)), num(S[b](r, 1)),
                           num(S[b](r, 2)), num(S[b](r, 3)));
      out += "]";
    }
    out += "],\"positions\":" + points(f.positions) + "}";
  }
  out += "]}\n";
  std::ofstream file(argv[1], std::ios::binary);
  file << out;
  file.close();
  if (!file) throw std::runtime_error(fmt::format("cannot write {}", argv[1]));
  fmt::print(
      "ccm-reference-export: {} tets, {} poses 0..{} degrees solved in {:.1f} s "
      "(+{:.1f} s building); core radius {} ({}), core stop {} ({}), Poisson {} ({})\n",
      reference.tet_count(), poses.size(), pose_angles.back(), solve_s, build_s, cr.value,
      cr.from_options ? "options" : "design default", cs.value,
      cs.from_options ? "options" : "design default", nu.value,
      nu.from_options ? "options" : "design default");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ccm-reference-export: %s\n", e.what());
    return 1;
  }
}
