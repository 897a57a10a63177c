#pragma once
// Private to validators: the elastic reference's model, built by its set-up
// (elastic_model.cpp), constrained by its contact planes (elastic_contact.cpp) and solved in
// elastic_reference.cpp.
#include <Eigen/SparseCholesky>
#include <array>
#include <ccm/validators/elastic_reference.hpp>
#include <cstdint>
#include <span>
#include <vector>

#include "tetrahedralise.hpp"

namespace ccm::validators {
namespace elastic {

using Tet = std::array<std::uint32_t, 4>;
using SparseMatrix = Eigen::SparseMatrix<double>;
constexpr std::uint32_t kFree = 0xffffffffu;

struct ContactJoint {
  int parent_bone = -1, child_bone = -1;
  Vec3 centre = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();
  std::vector<std::uint32_t> tet_vertices;  // free tet vertices it constrains
  std::vector<double> tet_side;             // +1 child side, -1 parent side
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
  using SparseMatrix = elastic::SparseMatrix;
  using ContactJoint = elastic::ContactJoint;
  using Plane = elastic::Plane;

  const Rig& rig;
  ElasticOptions options;
  WarningLog warnings;
  detail::TetMesh tets;
  std::vector<Eigen::Matrix3d> rest_inverse;  // D_m^-1 per tet
  std::vector<double> rest_volume;
  std::vector<std::uint32_t> core_bone;   // per tet vertex: its bone, or kFree
  std::vector<std::uint32_t> free_index;  // per tet vertex: its unknown, or kFree
  std::vector<std::uint32_t> free_vertices, core_vertices;
  std::vector<std::uint32_t> nearest_surface;  // per tet vertex, for its skin weights
  std::vector<Tet> embedding_tet;              // per surface vertex
  std::vector<Eigen::Vector4d> embedding;      // barycentric coordinates
  SparseMatrix gradient;                       // 3 rows per tet (F^T = G X), columns: tet vertices
  SparseMatrix gradient_t_free;                // (G^T W) restricted to free rows
  SparseMatrix coupling;                       // A_fc: free rows, core columns
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  std::vector<double> tet_weight;  // V_t (1 + volume_weight)
  std::vector<ContactJoint> contacts;
  // Contact in the global step: per free unknown, the weight of its pull towards its
  // contact-feasible position (0 for a vertex no contact plane constrains).
  Eigen::VectorXd contact_weight;
  double scale = 1.0;  // limb radius

  State(const Rig& r, ElasticOptions o) : rig(r), options(o) {}

  // The rigid placement of every core: one per bone, then one per joint (half way).
  std::vector<Mat34> core_placements(std::span<const Mat34> skinning) const;

  // Contact (elastic_contact.cpp). Per joint, the free tet vertices and surface vertices it
  // constrains; then their weights in the free block of the global matrix.
  void build_contact_sets();
  void add_contact_weights(SparseMatrix& free_block);
  std::vector<Plane> planes(std::span<const Mat34> skinning) const;
  // Puts every constrained tet vertex in `x` (or surface vertex in `positions`) back on its
  // side of each active plane, `gap` away from it.
  void project_tet_vertices(const std::vector<Plane>& planes, double gap,
                            std::vector<Vec3>& x) const;
  void project_surface_vertices(const std::vector<Plane>& planes, double gap,
                                std::vector<Vec3>& positions) const;
};

}  // namespace ccm::validators
