#pragma once
// Private to validators: the elastic reference's model, built by its set-up
// (elastic_model.cpp), constrained by its contact planes (elastic_contact.cpp) and solved by
// Newton's method in elastic_reference.cpp.
#include <array>
#include <ccm/validators/elastic_reference.hpp>
#include <cstdint>
#include <span>
#include <vector>

#include "neo_hookean.hpp"
#include "tetrahedralise.hpp"

namespace ccm::validators {
namespace elastic {

using Tet = std::array<std::uint32_t, 4>;
constexpr std::uint32_t kFree = 0xffffffffu;

struct ContactJoint {
  int parent_bone = -1, child_bone = -1;
  Vec3 centre = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();
  std::vector<std::uint32_t> tet_vertices;  // tissue tet vertices it constrains
  std::vector<double> tet_side;             // +1 child side, -1 parent side
  std::vector<double> tet_gap;              // how far each keeps from the plane
  // The Mesh_3 fallback's embedded surface only (with TetGen's mesh the surface vertices are
  // tet vertices, constrained in the solve itself).
  std::vector<std::uint32_t> surface_vertices;
  std::vector<double> surface_side;
};

// A joint's bisector plane in a pose: unit normal pointing to the child side, and a point.
struct Plane {
  Vec3 normal;
  Vec3 point;
  bool active = false;
};

}  // namespace elastic

struct ElasticReference::State {
  using Tet = elastic::Tet;
  using ContactJoint = elastic::ContactJoint;
  using Plane = elastic::Plane;

  const Rig& rig;
  ElasticOptions options;
  elastic::NeoHookean material;
  WarningLog warnings;
  detail::TetMesh tets;
  bool surface_is_tet_boundary = false;       // TetGen: bind vertex v is tet vertex v
  std::vector<Eigen::Matrix3d> rest_inverse;  // D_m^-1 per tet
  std::vector<double> rest_volume;
  double total_volume = 0.0;
  std::vector<std::uint32_t> core_bone;        // per tet vertex: its bone, or kFree
  std::vector<std::uint32_t> nearest_surface;  // per tet vertex, for its skin weights
  // The Mesh_3 fallback's embedding: per surface vertex, a tet and barycentric coordinates.
  std::vector<Tet> embedding_tet;
  std::vector<Eigen::Vector4d> embedding;
  // Per tet vertex, its stiffness in the bind pose (the trace of its diagonal block of the
  // Hessian over 3): the contact penalty's scale.
  std::vector<double> vertex_stiffness;
  std::vector<ContactJoint> contacts;
  double scale = 1.0;  // limb radius

  State(const Rig& r, ElasticOptions o)
      : rig(r), options(o), material(elastic::NeoHookean::from_poisson(o.poisson_ratio)) {}

  // Contact (elastic_contact.cpp). Per joint, the tissue tet vertices (and, with an embedded
  // surface, the surface vertices) it constrains.
  void build_contact_sets();
  std::vector<Plane> planes(std::span<const Mat34> skinning) const;
  // The length over which the cubic penalty's stiffness grows to `contact_stiffness` times a
  // vertex's own: the contact gap (or a hundredth of the limb radius if the gap is 0).
  double penalty_length() const {
    return (options.contact_gap > 0.0 ? options.contact_gap : 0.01) * scale;
  }
  // The contact penalty at `x`: its energy, and (when given) its gradient and the diagonal
  // 3x3 Hessian blocks it adds, per tet vertex.
  double contact_energy(const std::vector<Plane>& planes, const std::vector<Vec3>& x) const;
  void add_contact_derivatives(const std::vector<Plane>& planes, const std::vector<Vec3>& x,
                               std::vector<Vec3>& gradient,
                               std::vector<Eigen::Matrix3d>& hessian) const;
  // Puts every embedded surface vertex back on its side of each active plane (the Mesh_3
  // fallback only).
  void project_surface_vertices(const std::vector<Plane>& planes, double gap,
                                std::vector<Vec3>& positions) const;
};

}  // namespace ccm::validators
