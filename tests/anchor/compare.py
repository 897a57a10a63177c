#!/usr/bin/python3
"""Shape distance between the suite's elastic reference and the FEniCSx anchor (issue 26).

Both directions, point to triangle, area-weighted, in limb radii, on the half both solved
(the parent's side of the bisector plane): from the suite's surface (its part on the parent's
side) to FEniCSx's (the solved half and its mirror image, so a point near the crease finds its
true nearest point), and from FEniCSx's solved half to the suite's whole surface. Each
surface is sampled at the centroids of its triangles split in four (weight: a quarter of the
area) and at its vertices (for the max only). "both" is the area-weighted RMS of the two
directions together and the larger max.

Exit status: 0 when every angle's "both" RMS <= --rms and max <= --max, 1 when one is not,
2 on unusable input.

usage: compare.py --suite export.json --fenics fenics.json [--rms 0.03] [--max 0.10]
       compare.py --fenics fine.json --fenics-b coarse.json      (mesh convergence)
       compare.py --self-test                                    (the distances' own check)
"""
import argparse
import json
import math
import sys

import numpy as np
from scipy.spatial import cKDTree


def triangle_samples(v, t):
    """Centroids of each triangle split in four, with weights (area / 4), plus the vertices."""
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
    cents = [(a + ab + ca) / 3, (ab + b + bc) / 3, (ca + bc + c) / 3, (ab + bc + ca) / 3]
    pts = np.concatenate(cents)
    w = np.tile(area / 4.0, 4)
    used = np.unique(t)
    return pts, w, v[used]


def point_triangle_distance(p, a, b, c):
    """Distance from points p[i] to triangles (a[i], b[i], c[i]), vectorised."""
    n = np.cross(b - a, c - a)
    nn = np.einsum("ij,ij->i", n, n)
    ok = nn > 1e-300
    nhat = np.where(ok[:, None], n / np.sqrt(np.where(ok, nn, 1.0))[:, None], 0.0)
    h = np.einsum("ij,ij->i", p - a, nhat)
    q = p - h[:, None] * nhat
    # Inside when q is on the inner side of all three edges.
    def side(x, y):
        return np.einsum("ij,ij->i", np.cross(y - x, q - x), n)
    inside = ok & (side(a, b) >= 0) & (side(b, c) >= 0) & (side(c, a) >= 0)

    def seg(x, y):
        d = y - x
        dd = np.einsum("ij,ij->i", d, d)
        s = np.clip(np.einsum("ij,ij->i", p - x, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
        return np.linalg.norm(p - (x + s[:, None] * d), axis=1)
    edge = np.minimum(np.minimum(seg(a, b), seg(b, c)), seg(c, a))
    return np.where(inside, np.abs(h), edge)


class Surface:
    """Exact nearest-triangle distances: candidates from the triangles' bounding spheres."""

    def __init__(self, v, t):
        # Triangles much larger than the typical one (the caps' fans) are split in four, the
        # same surface, so that the bound below (the largest centroid-to-corner reach) is tight.
        while True:
            a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
            cen = (a + b + c) / 3.0
            reach = np.max(np.stack([np.linalg.norm(x - cen, axis=1) for x in (a, b, c)]), axis=0)
            big = reach > 2.0 * np.median(reach)
            if not big.any():
                break
            tb = t[big]
            n = len(v)
            k = len(tb)
            mids = np.concatenate([(v[tb[:, 0]] + v[tb[:, 1]]) / 2, (v[tb[:, 1]] + v[tb[:, 2]]) / 2,
                                   (v[tb[:, 2]] + v[tb[:, 0]]) / 2])
            ab, bc, ca = n + np.arange(k), n + k + np.arange(k), n + 2 * k + np.arange(k)
            v = np.concatenate([v, mids])
            t = np.concatenate([t[~big], np.stack([tb[:, 0], ab, ca], 1),
                                np.stack([ab, tb[:, 1], bc], 1), np.stack([ca, bc, tb[:, 2]], 1),
                                np.stack([ab, bc, ca], 1)])
        self.v, self.t = v, t
        self.centroids = cen
        self.reach = reach.max()
        self.tree = cKDTree(self.centroids)
        self.vtree = cKDTree(v[np.unique(t)])

    def distance(self, p):
        upper, _ = self.vtree.query(p)  # a vertex: an upper bound of the distance
        best = np.full(len(p), np.inf)
        k = min(16, len(self.t))
        todo = np.arange(len(p))
        while todo.size:
            dist, idx = self.tree.query(p[todo], k=k)
            dist = dist.reshape(len(todo), -1)
            idx = idx.reshape(len(todo), -1)
            t = self.t[idx.ravel()]
            d = point_triangle_distance(np.repeat(p[todo], idx.shape[1], axis=0),
                                        self.v[t[:, 0]], self.v[t[:, 1]], self.v[t[:, 2]])
            best[todo] = np.minimum(upper[todo], d.reshape(idx.shape).min(axis=1))
            # Certain when no triangle beyond the k-th centroid can be closer.
            if k >= len(self.t):
                break
            todo = todo[dist[:, -1] - self.reach < best[todo]]
            k = min(4 * k, len(self.t))
        return best


def stats(d, w):
    return math.sqrt(np.sum(w * d * d) / np.sum(w)), float(d.max()) if d.size else 0.0


def mirrored(v, t, point, normal):
    s = (v - point) @ normal
    vm = v - 2.0 * s[:, None] * normal[None, :]
    return np.concatenate([v, vm]), np.concatenate([t, t[:, ::-1] + len(v)])


def rotation_z(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def closed_volume(v, t):
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def compare_half(a_v, a_t, a_half, b_v, b_t, b_half, point, normal, r):
    """Distances A -> B and B -> A on the parent's side of the plane. A half surface (one that
    was solved on the parent's side only) is mirrored to be a target; a whole surface's
    samples are restricted to the parent's side."""
    def sampled(v, t, half):
        pts, w, verts = triangle_samples(v, t)
        if not half:
            keep = (pts - point) @ normal <= 0.0
            pts, w = pts[keep], w[keep]
            verts = verts[(verts - point) @ normal <= 0.0]
        return pts, w, verts

    def target(v, t, half):
        return Surface(*mirrored(v, t, point, normal)) if half else Surface(v, t)

    out = []
    for (sv, st, sh), (tv, tt, th) in (((a_v, a_t, a_half), (b_v, b_t, b_half)),
                                       ((b_v, b_t, b_half), (a_v, a_t, a_half))):
        pts, w, verts = sampled(sv, st, sh)
        surf = target(tv, tt, th)
        d = surf.distance(pts) / r
        dv = surf.distance(verts) / r if len(verts) else np.zeros(0)
        rms, mx = stats(d, w)
        out.append((rms, max(mx, float(dv.max()) if dv.size else 0.0), d, w))
    both_rms = math.sqrt((np.sum(out[0][3] * out[0][2] ** 2) + np.sum(out[1][3] * out[1][2] ** 2))
                         / (np.sum(out[0][3]) + np.sum(out[1][3])))
    return out[0][:2], out[1][:2], (both_rms, max(out[0][1], out[1][1]))


def self_test():
    """The distance code against answers known without it: a brute force over every triangle,
    and a half tube against the same half tube grown radially by d (distance d both ways)."""
    rng = np.random.default_rng(7)
    v = rng.normal(size=(80, 3))
    t = rng.integers(0, 80, size=(200, 3))
    t = t[(t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])]
    t = np.concatenate([t, [[0, 1, 2]]])
    v[2] = v[0] + 30.0 * (v[1] - v[0])  # one long sliver: the split-in-four path
    p = rng.normal(size=(400, 3)) * 2.0
    tree = Surface(v, t).distance(p)
    P, T = np.repeat(p, len(t), 0), np.tile(t, (len(p), 1))
    brute = point_triangle_distance(P, v[T[:, 0]], v[T[:, 1]], v[T[:, 2]]).reshape(len(p), -1)
    err_tree = np.abs(tree - brute.min(axis=1)).max()
    # Dense sampling of one triangle never comes closer than the exact distance.
    a, b, c = v[t[0, 0]], v[t[0, 1]], v[t[0, 2]]
    uv = rng.random((100000, 2))
    flip = uv.sum(axis=1) > 1
    uv[flip] = 1 - uv[flip]
    dense_pts = a + uv[:, :1] * (b - a) + uv[:, 1:] * (c - a)
    q = p[:30]
    dense = np.array([np.linalg.norm(dense_pts - x, axis=1).min() for x in q])
    one = np.repeat(np.array([a, b, c])[None], len(q), 0)
    exact = point_triangle_distance(q, one[:, 0], one[:, 1], one[:, 2])
    # Half tubes (x <= 2, the bisector x = 2) of radius 0.5 and 0.5 + d, 96 x 64 quads.
    def tube(radius):
        xs, th = np.linspace(0.0, 2.0, 97), np.linspace(0.0, 2 * math.pi, 65)[:-1]
        X, TH = np.meshgrid(xs, th, indexing="ij")
        verts = np.stack([X.ravel(), radius * np.sin(TH).ravel(), radius * np.cos(TH).ravel()], 1)
        i, j = np.meshgrid(np.arange(96), np.arange(64), indexing="ij")
        a0, b0 = i * 64 + j, i * 64 + (j + 1) % 64
        a1, b1 = a0 + 64, b0 + 64
        tris = np.concatenate([np.stack([a0, a1, b0], -1).reshape(-1, 3),
                               np.stack([a1, b1, b0], -1).reshape(-1, 3)])
        return verts, tris
    d = 0.02
    (v0, t0), (v1, t1) = tube(0.5), tube(0.5 + d)
    point, normal = np.array([2.0, 0, 0]), np.array([1.0, 0, 0])
    ab, ba, both = compare_half(v0, t0, True, v1, t1, True, point, normal, 0.5)
    # Chords sit inside the circle by at most r (1 - cos(pi / 64)) = 0.0006: the distances
    # are d / r = 0.04 to within that.
    known = all(abs(x - d / 0.5) < 0.0015 for x in (ab[0], ab[1], ba[0], ba[1], both[0], both[1]))
    ok = err_tree < 1e-12 and bool((exact <= dense + 1e-12).all()) and known
    print(f"self-test: tree vs brute force {err_tree:.1e}, exact <= dense sampling "
          f"{bool((exact <= dense + 1e-12).all())}, grown tube {ab[0]:.4f} {ab[1]:.4f} "
          f"{ba[0]:.4f} {ba[1]:.4f} (known {d / 0.5:.4f}): {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--suite", help="ccm-reference-export's JSON")
    ap.add_argument("--fenics", required=True, help="fenics_cylinder_bend.py's JSON")
    ap.add_argument("--fenics-b", help="a second FEniCSx JSON (mesh convergence) instead of --suite")
    ap.add_argument("--rms", type=float, default=0.03, help="largest RMS, limb radii")
    ap.add_argument("--max", type=float, default=0.10, help="largest max, limb radii")
    args = ap.parse_args()
    if (args.suite is None) == (args.fenics_b is None):
        print("compare.py: give --suite or --fenics-b", file=sys.stderr)
        return 2
    with open(args.fenics) as f:
        fen = json.load(f)
    fen_frames = {round(fr["angle_deg"], 6): fr for fr in fen["frames"]}
    r = fen["model"]["limb_radius"]
    failed = False
    rows = []
    if args.fenics_b:
        with open(args.fenics_b) as f:
            fen_b = json.load(f)
        other = {round(fr["angle_deg"], 6): fr for fr in fen_b["frames"]}
        names = ("A->B", "B->A")
        print(f"A: {args.fenics} (h {fen['mesh']['h_near']}, {fen['mesh']['dofs']} dofs); "
              f"B: {args.fenics_b} (h {fen_b['mesh']['h_near']}, {fen_b['mesh']['dofs']} dofs)")
    else:
        with open(args.suite) as f:
            suite = json.load(f)
        names = ("suite->FEniCSx", "FEniCSx->suite")
        if abs(suite["limb_radius"] - r) > 1e-12:
            print("compare.py: the two limb radii differ", file=sys.stderr)
            return 2
        for key in ("core_radius", "core_stop", "poisson_ratio"):
            if abs(suite["model"][key] - fen["model"][key]) > 1e-12:
                print(f"compare.py: {key} differs ({suite['model'][key]} vs {fen['model'][key]})",
                      file=sys.stderr)
                return 2
            if not suite["model"].get(key + "_from_options", False):
                print(f"note: the suite's ElasticOptions has no {key}; the design's "
                      f"{suite['model'][key]} was used for FEniCSx (the suite's model differs)")
        tri = np.array(suite["bind_surface"]["triangles"], dtype=np.int64)
        bind = np.array(suite["bind_surface"]["vertices"])
        joint = np.array(suite["joint_centre"])
        other = {}
        for fr in suite["frames"]:
            theta = math.radians(fr["angle_deg"])
            S = [np.array(m) for m in fr["skinning_matrices"]]
            parent, child = S[suite["parent_bone"]], S[suite["child_bone"]]
            Rc = rotation_z(theta)
            if (np.abs(parent - np.hstack([np.eye(3), np.zeros((3, 1))])).max() > 1e-9 or
                    np.abs(child[:, :3] - Rc).max() > 1e-9 or
                    np.abs(child[:, 3] - (joint - Rc @ joint)).max() > 1e-9):
                print(f"compare.py: at {fr['angle_deg']} degrees the bones are not the "
                      "parent at rest and the child turned about +z at the joint", file=sys.stderr)
                return 2
            other[round(fr["angle_deg"], 6)] = fr
    header = (f"{'angle':>5} | {names[0]:>20} | {names[1]:>20} | {'both':>15} | "
              f"{'FEniCSx dV':>10}" + ("" if args.fenics_b else f" | {'suite dV':>9}"))
    print(header)
    print(f"{'deg':>5} | {'RMS':>9} {'max':>10} | {'RMS':>9} {'max':>10} | {'RMS':>7} {'max':>7} |")
    for angle in sorted(fen_frames):
        if angle not in other:
            continue
        fa = fen_frames[angle]
        point, normal = np.array(fa["bisector_point"]), np.array(fa["bisector_normal"])
        av, at = np.array(fa["vertices"]), np.array(fa["triangles"], dtype=np.int64)
        if args.fenics_b:
            fb = other[angle]
            bv, bt = np.array(fb["vertices"]), np.array(fb["triangles"], dtype=np.int64)
            d1, d2, both = compare_half(av, at, True, bv, bt, True, point, normal, r)
            extra = ""
        else:
            sv = np.array(other[angle]["positions"])
            d2, d1, both = compare_half(av, at, True, sv, tri, False, point, normal, r)
            suite_dv = closed_volume(sv, tri) / closed_volume(bind, tri) - 1.0
            extra = f" | {100 * suite_dv:+8.3f}%"
        ok = both[0] <= args.rms and both[1] <= args.max
        failed |= not ok
        print(f"{angle:5.1f} | {d1[0]:9.4f} {d1[1]:10.4f} | {d2[0]:9.4f} {d2[1]:10.4f} | "
              f"{both[0]:7.4f} {both[1]:7.4f} | {100 * fa['volume_change']:+9.3f}%{extra}"
              f"{'' if ok else '   FAIL'}")
        rows.append(dict(angle=angle, rms=both[0], max=both[1]))
    if not rows:
        print("compare.py: no angle in common", file=sys.stderr)
        return 2
    print(f"limits: RMS <= {args.rms}, max <= {args.max} limb radii: "
          f"{'FAILED' if failed else 'met'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
