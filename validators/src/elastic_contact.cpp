// The elastic reference's contact: at a bending joint, the material on either side of the
// plane bisecting the two bones stays on its side, by a stiff one-sided cubic penalty in the
// energy Newton minimises. Cubic, not quadratic: its Hessian grows from zero as a vertex
// enters the gap, so it is continuous where the contact set changes, and Newton converges
// there instead of cycling between a vertex pressed and released (a quadratic penalty's
// Hessian jumps: Newton stalled past 100 degrees).
// Built once per rig (the sets); the planes and the penalty per load step.
#include <cmath>
#include <utility>

#include "elastic_state.hpp"

namespace ccm::validators {

using elastic::Plane;

void ElasticReference::State::build_contact_sets() {
  const Mesh& bind = rig.bind_mesh;
  const std::vector<Vec3>& X = tets.vertices;
  const double gap = options.contact_gap * scale;
  for (const Joint& j : rig.joints) {
    ContactJoint c;
    c.parent_bone = j.parent_bone;
    c.child_bone = j.child_bone;
    c.centre = j.centre;
    c.axis = j.limb_axis.normalized();
    const double reach = options.contact_reach * (j.bind_radius + j.region_half_width);
    const double on_plane = 1e-9 * scale;
    for (std::uint32_t v = 0; v < X.size(); ++v) {
      if (core_bone[v] != elastic::kFree) continue;
      const Vec3 d = X[v] - j.centre;
      const double side = d.dot(c.axis);
      if (d.norm() > reach || std::abs(side) < on_plane) continue;
      c.tet_vertices.push_back(v);
      c.tet_side.push_back(side > 0.0 ? 1.0 : -1.0);
      // Never more than half its bind distance: the bind pose is inside the feasible set.
      c.tet_gap.push_back(std::min(gap, 0.5 * std::abs(side)));
    }
    if (!surface_is_tet_boundary)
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

double ElasticReference::State::contact_energy(const std::vector<Plane>& planes,
                                               const std::vector<Vec3>& x) const {
  double energy = 0.0;
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (!planes[j].active) continue;
    const ContactJoint& c = contacts[j];
    for (std::size_t k = 0; k < c.tet_vertices.size(); ++k) {
      const std::uint32_t v = c.tet_vertices[k];
      const double d = c.tet_side[k] * (x[v] - planes[j].point).dot(planes[j].normal);
      const double depth = c.tet_gap[k] - d;
      if (depth > 0.0)
        energy += options.contact_stiffness * vertex_stiffness[v] * depth * depth * depth /
                  (3.0 * penalty_length());
    }
  }
  return energy;
}

void ElasticReference::State::add_contact_derivatives(const std::vector<Plane>& planes,
                                                      const std::vector<Vec3>& x,
                                                      std::vector<Vec3>& gradient,
                                                      std::vector<Eigen::Matrix3d>& hessian) const {
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    if (!planes[j].active) continue;
    const ContactJoint& c = contacts[j];
    const Vec3& n = planes[j].normal;
    for (std::size_t k = 0; k < c.tet_vertices.size(); ++k) {
      const std::uint32_t v = c.tet_vertices[k];
      const double d = c.tet_side[k] * (x[v] - planes[j].point).dot(n);
      const double depth = c.tet_gap[k] - d;
      if (!(depth > 0.0)) continue;
      const double stiffness = options.contact_stiffness * vertex_stiffness[v] / penalty_length();
      gradient[v] -= stiffness * depth * depth * c.tet_side[k] * n;
      hessian[v] += 2.0 * stiffness * depth * n * n.transpose();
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
