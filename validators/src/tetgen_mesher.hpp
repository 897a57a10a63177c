#pragma once
// Private to validators: the elastic reference's volume mesh from TetGen (Debian's `tetgen`
// program), a constrained Delaunay tetrahedralisation that keeps the closed surface as it is:
// the surface's vertices are the first tet vertices, in order, and its triangles are tet
// faces (`-Y`: no Steiner point on the boundary). The skin is then the tissue's own
// boundary, not a surface embedded in tets across it, so it is as smooth as the solve.
//
// TetGen runs as a child process in a private temporary folder: a malformed surface can
// make it crash or run long, and a child can be stopped (the caller's hook throws; the child
// is killed), which a library call inside the process cannot.
#include <functional>
#include <string>

#include "tetrahedralise.hpp"

namespace ccm::validators::detail {

struct TetgenOptions {
  // -q: quality bound of every tet (TetGen's default). 1.4 grades more slowly from the skin
  // inwards: 45 % more tets on the default cylinder for the same skin.
  double radius_edge_ratio = 2.0;
  double max_volume = 0.0;  // -a: largest tet volume; 0 for none
};

// `surface` must be closed and manifold. `check_stop`, when given, is called every few
// milliseconds while TetGen runs; what it throws kills TetGen and propagates. Throws
// ReferenceError naming `name` when TetGen is not installed, fails (a self-intersecting
// surface, say: its last message is quoted) or moves a surface vertex.
TetMesh tetrahedralise_keeping_surface(const Mesh& surface, const TetgenOptions& options,
                                       const std::string& name,
                                       const std::function<void()>& check_stop = {});

}  // namespace ccm::validators::detail
