// The elastic reference's contact constraints: at a bending joint, the material on either
// side of the plane bisecting the two bones stays on its side. Built once per rig (the sets
// and their weights in the global matrix); the planes and projections per load step.
#include <cmath>
#include <utility>

#include "elastic_state.hpp"

namespace ccm::validators {

using elastic::Plane;

void ElasticReference::State::build_contact_sets() {
  const Mesh& bind = rig.bind_mesh;
  const std::vector<Vec3>& X = tets.vertices;
  // Contact sets: per joint, free tet vertices and surface vertices near it, by bind side.
  for (const Joint& j : rig.joints) {
    ContactJoint c;
    c.parent_bone = j.parent_bone;
    c.child_bone = j.child_bone;
    c.centre = j.centre;
    c.axis = j.limb_axis.normalized();
    const double reach = options.contact_reach * (j.bind_radius + j.region_half_width);
    const double on_plane = 1e-9 * scale;
    for (const std::uint32_t v : free_vertices) {
      const Vec3 d = X[v] - j.centre;
      const double side = d.dot(c.axis);
      if (d.norm() > reach || std::abs(side) < on_plane) continue;
      c.tet_vertices.push_back(v);
      c.tet_side.push_back(side > 0.0 ? 1.0 : -1.0);
    }
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v) {
      const Vec3 d = bind.positions[v] - j.centre;
      const double side = d.dot(c.axis);
      if (d.norm() > reach || std::abs(side) < on_plane) continue;
      c.surface_vertices.push_back(v);
      c.surface_side.push_back(side > 0.0 ? 1.0 : -1.0);
    }
    contacts.push_back(std::move(c));
  }
}

void ElasticReference::State::add_contact_weights(SparseMatrix& aff) {
  const int nf = static_cast<int>(free_vertices.size());
  // Contact as a projective-dynamics constraint: each constrained free vertex is pulled
  // towards its projection onto the feasible side of every plane, with a weight of
  // `contact_weight` times its own diagonal. The constraint set is fixed (a feasible vertex's
  // target is where it is, which costs nothing at a fixed point), so the matrix stays
  // constant; the vertices next to the wall then balance against where the wall holds it,
  // not against where the unconstrained solve would have put it.
  contact_weight = Eigen::VectorXd::Zero(nf);
  if (options.contact_weight > 0.0) {
    for (const ContactJoint& c : contacts)
      for (const std::uint32_t v : c.tet_vertices) {
        const auto r = static_cast<Eigen::Index>(free_index[v]);
        contact_weight[r] = options.contact_weight * aff.coeff(r, r);
      }
    for (Eigen::Index r = 0; r < nf; ++r)
      if (contact_weight[r] > 0.0) aff.coeffRef(r, r) += contact_weight[r];
  }
}

std::vector<Plane> ElasticReference::State::planes(std::span<const Mat34> skinning) const {
  std::vector<Plane> out(contacts.size());
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    const ContactJoint& c = contacts[j];
    const Vec3 dp = (skinning[c.parent_bone].leftCols<3>() * c.axis).normalized();
    const Vec3 dc = (skinning[c.child_bone].leftCols<3>() * c.axis).normalized();
    const Vec3 sum = dp + dc;
    // Bent by less than a degree (a twist, or straight): no crease to protect. Folded back
    // onto itself: the bisector is undefined.
    if (dp.dot(dc) > std::cos(M_PI / 180.0) || sum.norm() < 1e-6) continue;
    out[j].normal = sum.normalized();
    out[j].point = 0.5 * (skinning[c.parent_bone] * c.centre.homogeneous() +
                          skinning[c.child_bone] * c.centre.homogeneous());
    out[j].active = true;
  }
  return out;
}

void ElasticReference::State::project_tet_vertices(const std::vector<Plane>& planes, double gap,
                                                   std::vector<Vec3>& x) const {
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (!planes[j].active) continue;
    const ContactJoint& c = contacts[j];
    for (std::size_t k = 0; k < c.tet_vertices.size(); ++k) {
      Vec3& p = x[c.tet_vertices[k]];
      const double d = c.tet_side[k] * (p - planes[j].point).dot(planes[j].normal);
      if (d < gap) p += (gap - d) * c.tet_side[k] * planes[j].normal;
    }
  }
}

void ElasticReference::State::project_surface_vertices(const std::vector<Plane>& planes, double gap,
                                                       std::vector<Vec3>& positions) const {
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (!planes[j].active) continue;
    const ContactJoint& c = contacts[j];
    for (std::size_t k = 0; k < c.surface_vertices.size(); ++k) {
      Vec3& p = positions[c.surface_vertices[k]];
      const double d = c.surface_side[k] * (p - planes[j].point).dot(planes[j].normal);
      if (d < gap) p += (gap - d) * c.surface_side[k] * planes[j].normal;
    }
  }
}

}  // namespace ccm::validators
