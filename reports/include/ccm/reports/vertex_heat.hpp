#pragma once
// Per-vertex scalars painted on the surface in the heat-map sheets: where on the mesh a method
// differs from the reference, and where it stretches or squashes the surface. The report's
// metrics reduce the same quantities to one number per frame (RMS, max); these keep the place.
#include <ccm/core/mesh.hpp>
#include <span>
#include <vector>

namespace ccm::reports {

// Each vertex's distance to the reference's surface (the bind mesh's faces over `reference`)
// over `unit` (the rig's limb radius, the unit of the report's distance metrics): the per-vertex
// form of the frame's surface_distance_* in the frame-to-reference direction, so skin that only
// slides along the reference's surface is not painted. Throws InputError when a count differs
// from the mesh's or unit is not positive.
std::vector<double> vertex_surface_distances(const Mesh& bind, std::span<const Vec3> positions,
                                             std::span<const Vec3> reference, double unit);

// The largest |l / l_bind - 1| over the edges at each vertex (0 for a vertex on no edge), the
// per-vertex form of the report's edge_strain_max. Edges of zero bind length are skipped.
// Throws InputError when `positions` does not match the mesh.
std::vector<double> vertex_edge_strain(const Mesh& bind, std::span<const Vec3> positions);

// A round upper end for a colour scale: the smallest 1, 2, 3, 4, 5, 6 or 8 times a power of
// ten that is >= `largest` (1e-6 when every value is 0 or none is finite), so a scale reads well
// and small changes of the data do not change it.
double nice_scale_max(double largest);

}  // namespace ccm::reports
