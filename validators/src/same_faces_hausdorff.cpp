// The shared-faces Hausdorff distance (same_faces_hausdorff.hpp). One direction, from a
// surface `from` to a surface `to` with the same faces:
//  - The distance from a point of a triangle T to `to` is at most its distance to any one
//    face t of `to`, and that distance is convex over T, so max over T <= the largest of
//    T's corner distances to t. The bound of T is the least of these over a few candidate
//    faces: T's own counterpart and the faces nearest its corners.
//  - The lower bound is the largest exact distance of any point examined (corners first).
//  - Triangles whose bound is within the error bound of the lower bound are settled. The
//    rest are refined, the one with the largest bound first: their corners get exact
//    distances (FaceGrid), then they are split in four at their edge midpoints. A piece's
//    bound tends to its corners' largest distance as it shrinks, so refinement ends.
// The other direction starts from the first one's lower bound. Everything is sequential and
// ordered (ties by creation order), so the result does not depend on the thread count.
#include "same_faces_hausdorff.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>

#include "face_grid.hpp"

namespace ccm::validators::detail {

SharedFaces::SharedFaces(std::vector<Triangle> faces, std::size_t vertex_count)
    : faces_(std::move(faces)), start_(vertex_count + 1, 0) {
  for (const Triangle& t : faces_)
    for (const std::uint32_t v : t) ++start_[v + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) start_[v + 1] += start_[v];
  around_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (const std::uint32_t v : faces_[f]) around_[fill[v]++] = static_cast<std::uint32_t>(f);
}

std::span<const std::uint32_t> SharedFaces::faces_around(std::uint32_t vertex) const {
  return std::span(around_).subspan(start_[vertex], start_[vertex + 1] - start_[vertex]);
}

namespace {
constexpr double kUnknown = -1.0;
// Corners seeded with exact distances before the sweep: the ones farthest from their
// counterparts, where the largest distance usually is. It only orders work.
constexpr std::size_t kSeedCorners = 16;
// A piece this many halvings below its face is not split again. At 2^-40 of a face it is
// far below any error bound in use: a guard against a non-finite input.
constexpr int kMaxLevel = 40;
// Steps of the walk to a vertex's nearest face (each only ever nearer); it only bounds.
constexpr int kMaxWalk = 64;

struct Piece {
  double upper;
  std::array<Vec3, 3> corner;
  std::array<std::uint32_t, 3> near;  // nearest face of each corner (exact once `exact`)
  std::uint32_t face;                 // the shared face the piece lies on
  int level;                          // 0: the face itself
  bool exact;
  std::uint64_t order;
};

struct LowerPriority {
  bool operator()(const Piece& x, const Piece& y) const {
    return x.upper != y.upper ? x.upper < y.upper : x.order > y.order;
  }
};

class OneSided {
 public:
  OneSided(const SharedFaces& shared, std::span<const Vec3> from, std::span<const Vec3> to,
           double error_bound, double& lower)
      : shared_(shared),
        from_(from),
        to_(to),
        grid_(shared.faces(), to),
        error_bound_(error_bound),
        lower_(lower),
        local_(from.size(), {kUnknown, 0}),
        exact_(from.size(), {kUnknown, 0}) {}

  void run() {
    seed();
    sweep();
    refine();
  }

 private:
  // A bound within the error bound of the lower bound leaves nothing to refine.
  bool settled(double upper) const { return upper <= lower_ + error_bound_; }

  void raise_lower(double d) { lower_ = std::max(lower_, d); }

  // Upper bound of a vertex's distance and a face attaining it: the nearest face around its
  // counterpart or around a neighbour's face found so far, then a walk over `to` to ever
  // nearer faces (through the faces around the current face's corners) until none is nearer.
  // Sliding surfaces (a limb whose vertices move along it) put the nearest face rings away
  // from the counterpart; the walk finds it where a fixed neighbourhood would not.
  const NearestFace& local_nearest(std::uint32_t v) {
    NearestFace& n = local_[v];
    if (n.distance != kUnknown) return n;
    const Vec3& p = from_[v];
    NearestFace best{std::numeric_limits<double>::infinity(), 0};
    const auto consider = [&](std::uint32_t f) { grid_.consider(p, f, best); };
    for (const std::uint32_t f : shared_.faces_around(v)) {
      consider(f);
      for (const std::uint32_t u : shared_.faces()[f])
        if (u != v && local_[u].distance != kUnknown) consider(local_[u].face);
    }
    for (int step = 0; step < kMaxWalk; ++step) {
      const std::uint32_t at = best.face;
      for (const std::uint32_t corner : shared_.faces()[at])
        for (const std::uint32_t f : shared_.faces_around(corner)) consider(f);
      if (best.face == at) break;
    }
    n = best;
    return n;
  }

  const NearestFace& exact_nearest(std::uint32_t v) {
    NearestFace& n = exact_[v];
    if (n.distance == kUnknown) {
      n = grid_.nearest(from_[v], local_nearest(v));
      raise_lower(n.distance);
    }
    return n;
  }

  // min over candidate faces of the largest corner distance to it (see the file comment).
  double bound(const std::array<Vec3, 3>& corner, std::span<const std::uint32_t> candidates) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (std::find(candidates.begin(), candidates.begin() + i, candidates[i]) !=
          candidates.begin() + i)
        continue;
      double worst = 0.0;
      for (const Vec3& p : corner) {
        worst = std::max(worst, grid_.distance_to_face(p, candidates[i]));
        if (worst >= best) break;
      }
      best = std::min(best, worst);
    }
    return best;
  }

  void push(Piece piece) {
    piece.order = next_order_++;
    if (!settled(piece.upper)) queue_.push(piece);
  }

  void seed() {
    std::vector<std::pair<double, std::uint32_t>> apart;
    for (std::uint32_t v = 0; v < from_.size(); ++v)
      if (!shared_.faces_around(v).empty()) apart.emplace_back((from_[v] - to_[v]).norm(), v);
    const std::size_t k = std::min(kSeedCorners, apart.size());
    std::partial_sort(apart.begin(), apart.begin() + static_cast<std::ptrdiff_t>(k), apart.end(),
                      [](const auto& x, const auto& y) {
                        return x.first != y.first ? x.first > y.first : x.second < y.second;
                      });
    for (std::size_t i = 0; i < k; ++i) exact_nearest(apart[i].second);
  }

  // Every face's bound, cheapest test first; the unsettled ones are queued.
  void sweep() {
    const std::span<const Triangle> faces = shared_.faces();
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
      const Triangle& t = faces[f];
      const std::array<Vec3, 3> corner{from_[t[0]], from_[t[1]], from_[t[2]]};
      // Barycentric counterparts: no point is farther than its counterpart on the face.
      double apart = 0.0, longest_edge = 0.0;
      for (int i = 0; i < 3; ++i) {
        apart = std::max(apart, (corner[i] - to_[t[i]]).norm());
        longest_edge = std::max(longest_edge, (corner[i] - corner[(i + 1) % 3]).norm());
      }
      if (settled(apart)) continue;
      // Every point is within the longest edge of a corner.
      const NearestFace n0 = local_nearest(t[0]), n1 = local_nearest(t[1]),
                        n2 = local_nearest(t[2]);
      if (settled(std::max({n0.distance, n1.distance, n2.distance}) + longest_edge)) continue;
      const std::array<std::uint32_t, 4> candidates{f, n0.face, n1.face, n2.face};
      const double upper = std::min(apart, bound(corner, candidates));
      push({upper, corner, {n0.face, n1.face, n2.face}, f, 0, false, 0});
    }
  }

  void refine() {
    while (!queue_.empty()) {
      const Piece piece = queue_.top();
      queue_.pop();
      if (settled(piece.upper)) break;  // the largest bound left: everything is settled
      if (!piece.exact) {
        const Triangle& t = shared_.faces()[piece.face];
        Piece exact = piece;
        for (int i = 0; i < 3; ++i) exact.near[i] = exact_nearest(t[i]).face;
        const std::array<std::uint32_t, 4> candidates{piece.face, exact.near[0], exact.near[1],
                                                      exact.near[2]};
        exact.upper = std::min(piece.upper, bound(exact.corner, candidates));
        exact.exact = true;
        push(exact);
        continue;
      }
      if (piece.level < kMaxLevel) split(piece);
    }
  }

  void split(const Piece& piece) {
    const std::array<std::uint32_t, 4> parent{piece.face, piece.near[0], piece.near[1],
                                              piece.near[2]};
    std::array<Vec3, 3> mid;
    std::array<std::uint32_t, 3> mid_near{};
    for (int i = 0; i < 3; ++i) {
      mid[i] = 0.5 * (piece.corner[i] + piece.corner[(i + 1) % 3]);
      NearestFace start{std::numeric_limits<double>::infinity(), 0};
      for (const std::uint32_t f : parent) grid_.consider(mid[i], f, start);
      const NearestFace n = grid_.nearest(mid[i], start);
      raise_lower(n.distance);
      mid_near[i] = n.face;
    }
    // Corners 0, 1, 2 and midpoints 01, 12, 20: three corner pieces and the middle one.
    const std::array<std::array<int, 3>, 4> children{{{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}}};
    const auto point = [&](int k) { return k < 3 ? piece.corner[k] : mid[k - 3]; };
    const auto near = [&](int k) { return k < 3 ? piece.near[k] : mid_near[k - 3]; };
    for (const auto& c : children) {
      Piece child{0.0,
                  {point(c[0]), point(c[1]), point(c[2])},
                  {near(c[0]), near(c[1]), near(c[2])},
                  piece.face,
                  piece.level + 1,
                  true,
                  0};
      const std::array<std::uint32_t, 7> candidates{
          parent[0], parent[1], parent[2], parent[3], child.near[0], child.near[1], child.near[2]};
      child.upper = std::min(piece.upper, bound(child.corner, candidates));
      push(child);
    }
  }

  const SharedFaces& shared_;
  std::span<const Vec3> from_, to_;
  FaceGrid grid_;
  double error_bound_;
  double& lower_;
  std::vector<NearestFace> local_, exact_;
  std::priority_queue<Piece, std::vector<Piece>, LowerPriority> queue_;
  std::uint64_t next_order_ = 0;
};

}  // namespace

double same_faces_symmetric_hausdorff(const SharedFaces& shared, std::span<const Vec3> a,
                                      std::span<const Vec3> b, double error_bound) {
  double lower = 0.0;
  OneSided(shared, a, b, error_bound, lower).run();
  OneSided(shared, b, a, error_bound, lower).run();
  return lower;
}

}  // namespace ccm::validators::detail
