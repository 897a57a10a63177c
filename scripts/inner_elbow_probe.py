#!/usr/bin/env python3
"""Where does a method's shape differ from the reference at the inner elbow, and how much of
that difference is shape (distance to the reference surface) rather than slide (vertex to
vertex)? docs/ccm.md, "What a 4-vertex sample can carry", quotes its output.

Usage (the default cylinder, one frame):
  for m in reference dqs ccm ccm_no_sample; do
    build/bin/ccm-suite --quiet deform --method $m --angle 90 -o /tmp/probe/$m.obj --force
  done
  build/bin/ccm-suite --quiet deform --method lbs --angle 0 -o /tmp/probe/bind.obj --force
  scripts/inner_elbow_probe.py /tmp/probe dqs ccm ccm_no_sample

The folder holds bind.obj, reference.obj and one OBJ per method, all of one frame and one
topology (what `ccm-suite deform` writes). The limb lies along +x with its joint at
--joint-x (2.0 on the default cylinder); the inner side is the side the child bone bends
towards, found from the reference's tip. Plain Python (no numpy): brute-force
point-to-triangle distances over the faces near the joint, a minute at most.
"""
import argparse
import math
import os
import sys


def load_obj(path):
    vertices, faces = [], []
    try:
        with open(path) as f:
            for line in f:
                if line.startswith("v "):
                    vertices.append(tuple(float(x) for x in line.split()[1:4]))
                elif line.startswith("f "):
                    faces.append(tuple(int(x.split("/")[0]) - 1 for x in line.split()[1:4]))
    except OSError as e:
        sys.exit(f"inner_elbow_probe: {path}: {e.strerror}")
    if not vertices:
        sys.exit(f"inner_elbow_probe: {path}: no vertices")
    return vertices, faces


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def closest_on_triangle(p, a, b, c):
    # Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi regions of the triangle.
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return a
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        t = d1 / (d1 - d3)
        return (a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2])
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        t = d2 / (d2 - d6)
        return (a[0] + t * ac[0], a[1] + t * ac[1], a[2] + t * ac[2])
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        bc = sub(c, b)
        return (b[0] + t * bc[0], b[1] + t * bc[1], b[2] + t * bc[2])
    s = 1.0 / (va + vb + vc)
    v, w = vb * s, vc * s
    return (a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w,
            a[2] + ab[2] * v + ac[2] * w)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder")
    parser.add_argument("methods", nargs="+")
    parser.add_argument("--joint-x", type=float, default=2.0)
    parser.add_argument("--half-width", type=float, default=0.7,
                        help="the region: bind |x - joint| below this (default 0.7)")
    parser.add_argument("--radius", type=float, default=0.5, help="the limb radius")
    args = parser.parse_args()

    bind, faces = load_obj(os.path.join(args.folder, "bind.obj"))
    ref, _ = load_obj(os.path.join(args.folder, "reference.obj"))
    if len(ref) != len(bind):
        sys.exit("inner_elbow_probe: reference.obj and bind.obj differ in vertex count")
    tip = max(range(len(bind)), key=lambda i: bind[i][0])
    move = sub(ref[tip], bind[tip])
    axis = 1 if abs(move[1]) > abs(move[2]) else 2
    side = 1.0 if move[axis] > 0 else -1.0
    near = [f for f in faces if any(abs(bind[i][0] - args.joint_x) < 2 * args.half_width
                                    for i in f)]
    inner_column = sorted((i for i, p in enumerate(bind)
                           if side * p[axis] > 0.99 * args.radius
                           and abs(p[0] - args.joint_x) < args.half_width),
                          key=lambda i: bind[i][0])
    regions = {
        "inner": [i for i, p in enumerate(bind)
                  if abs(p[0] - args.joint_x) < args.half_width and side * p[axis] > 0.6 * args.radius],
        "outer": [i for i, p in enumerate(bind)
                  if abs(p[0] - args.joint_x) < args.half_width and side * p[axis] < -0.6 * args.radius],
    }

    def surface_distance(p, mesh):
        return min(math.dist(p, closest_on_triangle(p, mesh[f[0]], mesh[f[1]], mesh[f[2]]))
                   for f in near)

    print("region rms distances to the reference, limb radii: vertex to vertex (slide and "
          "shape) / reference vertex to the method's surface (shape)")
    meshes = {}
    for method in args.methods:
        mesh, _ = load_obj(os.path.join(args.folder, method + ".obj"))
        if len(mesh) != len(bind):
            sys.exit(f"inner_elbow_probe: {method}.obj and bind.obj differ in vertex count")
        meshes[method] = mesh
        row = []
        for name, idx in regions.items():
            vertex = math.sqrt(sum(math.dist(mesh[i], ref[i]) ** 2 for i in idx) / len(idx))
            shape = math.sqrt(sum(surface_distance(ref[i], mesh) ** 2 for i in idx) / len(idx))
            row.append(f"{name} {vertex / args.radius:.4f} / {shape / args.radius:.4f}")
        print(f"  {method:16s} " + "   ".join(row))
    first = args.methods[0]
    print(f"inner column against {first}, limb radii: x, vertex to vertex, to the surface")
    for i in inner_column:
        vertex = math.dist(ref[i], meshes[first][i])
        shape = surface_distance(ref[i], meshes[first])
        print(f"  x {bind[i][0]:.3f}  {vertex / args.radius:.3f}  {shape / args.radius:.3f}")


if __name__ == "__main__":
    main()
