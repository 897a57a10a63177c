#!/usr/bin/python3
"""The independent anchor of the elastic reference (issue 26): the default cylinder's bend
solved by FEniCSx (DOLFINx 0.5, Debian 12's python3-dolfinx), written as deformed surfaces.

Model (the one of validators/src/elastic_*.cpp, built here from nothing of the suite but the
numbers the exporter writes):
  - a solid cylinder of radius r (the limb radius) along +x from the bind surface's x range,
    the joint at x = jx; the child bone turns about +z around the joint;
  - rigid bone cores: radius core_radius x r about the axis, ending core_stop x the joint's
    bind radius (r here) short of the joint (the parent's core is x in [x0, jx - core_stop r]);
  - compressible Neo-Hookean tissue, Psi = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2,
    lambda / mu = 2 nu / (1 - 2 nu); quasi-static, no gravity, the cores' motion as Dirichlet
    data;
  - the symmetric hinge: in a frame turned by -theta/2 the parent core turns by -theta/2 and
    the child's by +theta/2, so the bisector plane is x = jx; only the parent half is solved,
    with the symmetry condition u_x = 0 on that plane (where the two sides meet).
Discretisation: gmsh tetrahedra with quadratic (curved) geometry, P2 displacements; Newton
with an energy backtracking line search, load steps, each step warm-started by turning the
previous solution by the step's increment (fully at the core, not at all at the plane);
CG + GAMG (rigid-body near-nullspace) or MUMPS for the Newton systems.

Output (JSON): per angle, the deformed outer surface of the solved half in the suite's frame
(parent bone fixed, child turned by theta): each boundary P2 triangle split along its
quadratic map sampled at --subdiv steps per edge; the bisector plane; volume change; Newton and timing figures.

usage: fenics_cylinder_bend.py --params export.json --out fenics.json [--h 0.2] [--angles 30 60]
"""
import argparse
import json
import logging
import math
import sys
import time

import numpy as np


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--params", required=True,
                    help="the exporter's JSON (limb radius, joint, bind surface, model parameters)")
    ap.add_argument("--out", required=True, help="the JSON to write")
    ap.add_argument("--h", type=float, default=0.2,
                    help="tet size near the joint, limb radii (the default: the ctest's)")
    ap.add_argument("--h-far", type=float, default=None,
                    help="tet size far from the joint, limb radii (default 2 x h)")
    ap.add_argument("--angles", type=float, nargs="+", default=[30.0, 60.0],
                    help="bend angles to write, degrees (solved in sequence from 0)")
    ap.add_argument("--step", type=float, default=10.0,
                    help="largest load step of the bend, degrees")
    ap.add_argument("--solver", choices=["cg", "mumps"], default="cg",
                    help="Newton's linear solver: CG + GAMG or MUMPS LU")
    ap.add_argument("--tol", type=float, default=1e-12,
                    help="converged when Newton's decrement is below this x mu x volume")
    ap.add_argument("--subdiv", type=int, default=4,
                    help="the written surface: each P2 triangle sampled this many steps per edge")
    ap.add_argument("--verbose", action="store_true", help="print every Newton iteration")
    return ap.parse_args()


class StepFailed(RuntimeError):
    """A load step Newton could not finish: the caller halves the step."""


def rotation_z(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def build_mesh(x0, x1, jx, r, core_r, core_end, h_near, h_far):
    """The parent half x in [x0, jx] (tissue and core volumes, conforming), quadratic tets."""
    import gmsh
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("half_cylinder")
    occ = gmsh.model.occ
    limb = occ.addCylinder(x0, 0, 0, jx - x0, 0, 0, r)
    core = occ.addCylinder(x0, 0, 0, core_end - x0, 0, 0, core_r)
    occ.fragment([(3, limb)], [(3, core)])
    occ.synchronize()
    core_vols, tissue_vols = [], []
    for dim, tag in gmsh.model.getEntities(3):
        com = occ.getCenterOfMass(dim, tag)
        (core_vols if abs(com[1]) + abs(com[2]) < 1e-9 and occ.getMass(dim, tag) <
         math.pi * core_r ** 2 * (core_end - x0) * 1.0001 else tissue_vols).append(tag)
    if len(core_vols) != 1 or not tissue_vols:
        raise RuntimeError(f"unexpected fragments: core {core_vols}, tissue {tissue_vols}")
    gmsh.model.addPhysicalGroup(3, tissue_vols, 1)
    gmsh.model.addPhysicalGroup(3, core_vols, 2)
    # Size: h_near within 2 limb radii of the joint, growing to h_far over 1.5 radii.
    box = gmsh.model.mesh.field.add("Box")
    gmsh.model.mesh.field.setNumber(box, "VIn", h_near)
    gmsh.model.mesh.field.setNumber(box, "VOut", h_far)
    gmsh.model.mesh.field.setNumber(box, "XMin", jx - 2.0 * r)
    gmsh.model.mesh.field.setNumber(box, "XMax", jx + r)
    for a in "YZ":
        gmsh.model.mesh.field.setNumber(box, a + "Min", -2 * r)
        gmsh.model.mesh.field.setNumber(box, a + "Max", 2 * r)
    gmsh.model.mesh.field.setNumber(box, "Thickness", 1.5 * r)
    gmsh.model.mesh.field.setAsBackgroundMesh(box)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm3D", 1)  # Delaunay
    gmsh.option.setNumber("Mesh.Optimize", 1)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.model.mesh.generate(3)
    gmsh.model.mesh.setOrder(2)  # quadratic geometry: nodes on the true cylinder
    gmsh.model.mesh.optimize("HighOrder")
    from dolfinx.io import gmshio
    from mpi4py import MPI
    mesh, cell_tags, _ = gmshio.model_to_mesh(gmsh.model, MPI.COMM_SELF, 0, gdim=3)
    gmsh.finalize()
    return mesh, cell_tags


def main():
    args = parse_args()
    # FFCx's JIT compiles through setuptools, which logs every step at INFO on the root logger
    # (and sets its level itself).
    logging.disable(logging.INFO)
    t_start = time.perf_counter()
    with open(args.params) as f:
        params = json.load(f)
    model = params["model"]
    r = float(params["limb_radius"])
    joint = np.array(params["joint_centre"], dtype=float)
    bind = np.array(params["bind_surface"]["vertices"], dtype=float)
    x0, x1 = float(bind[:, 0].min()), float(bind[:, 0].max())
    jx = float(joint[0])
    if abs(joint[1]) > 1e-12 or abs(joint[2]) > 1e-12:
        raise SystemExit("the joint must be on the limb's axis (the default cylinder)")
    radial = np.hypot(bind[:, 1], bind[:, 2])
    side = radial[(bind[:, 0] > x0 + 1e-9) & (bind[:, 0] < x1 - 1e-9)]
    if side.size == 0 or np.abs(side - r).max() > 1e-9 * max(1.0, r):
        raise SystemExit("the bind surface is not a cylinder of the limb radius")
    nu = float(model["poisson_ratio"])
    core_r = float(model["core_radius"]) * r
    # core_stop is in units of the joint's bind radius (the limb radius on this cylinder).
    core_end = jx - float(model["core_stop"]) * float(params.get("joint_bind_radius", r))
    mu = 1.0  # the shape does not depend on the stiffness's scale (Dirichlet data only)
    lam = 2.0 * mu * nu / (1.0 - 2.0 * nu)

    from mpi4py import MPI
    from petsc4py import PETSc
    import ufl
    import basix
    from dolfinx import fem, mesh as dmesh
    import dolfinx.fem.petsc as fpetsc

    h_near = args.h * r
    h_far = (args.h_far if args.h_far is not None else 2.0 * args.h) * r
    t0 = time.perf_counter()
    mesh, cell_tags = build_mesh(x0, x1, jx, r, core_r, core_end, h_near, h_far)
    t_mesh = time.perf_counter() - t0
    tdim = mesh.topology.dim
    mesh.topology.create_connectivity(tdim - 1, tdim)
    mesh.topology.create_connectivity(tdim, tdim - 1)
    n_cells = mesh.topology.index_map(tdim).size_local

    V = fem.VectorFunctionSpace(mesh, ("Lagrange", 2))
    n_dofs = V.dofmap.index_map.size_global * V.dofmap.index_map_bs
    X = V.tabulate_dof_coordinates()  # one row per node

    core_cells = cell_tags.find(2)
    core_dofs = fem.locate_dofs_topological(V, tdim, core_cells)
    plane_facets = dmesh.locate_entities_boundary(
        mesh, tdim - 1, lambda p: np.isclose(p[0], jx, atol=1e-8 * r))
    plane_dofs = fem.locate_dofs_topological(V.sub(0), tdim - 1, plane_facets)

    u = fem.Function(V)
    u_core = fem.Function(V)
    bcs = [fem.dirichletbc(u_core, core_dofs), fem.dirichletbc(PETSc.ScalarType(0.0), plane_dofs,
                                                               V.sub(0))]

    dx = ufl.Measure("dx", domain=mesh, metadata={"quadrature_degree": 4})
    dx_tissue = ufl.Measure("dx", domain=mesh, subdomain_data=cell_tags,
                            metadata={"quadrature_degree": 4})(1)
    I = ufl.Identity(3)
    F = I + ufl.grad(u)
    Jdet = ufl.det(F)
    psi = mu / 2 * (ufl.tr(F.T * F) - 3) - mu * ufl.ln(Jdet) + lam / 2 * ufl.ln(Jdet) ** 2
    # Over the cores too: they move rigidly, where Psi and its gradient are zero, and every
    # node then has a row in the Jacobian's pattern.
    energy = fem.form(psi * dx)
    v, du_t = ufl.TestFunction(V), ufl.TrialFunction(V)
    residual_ufl = ufl.derivative(psi * dx, u, v)
    residual = fem.form(residual_ufl)
    jacobian = fem.form(ufl.derivative(residual_ufl, u, du_t))
    volume_form = fem.form(Jdet * dx)
    tissue_volume_form = fem.form(Jdet * dx_tissue)
    volume0 = fem.assemble_scalar(fem.form(1.0 * dx))
    tissue_volume0 = fem.assemble_scalar(fem.form(1.0 * dx_tissue))
    # Outer boundary facets below x = jx, and each one's P2 nodes (vertices, edge midpoints).
    outer_facets = np.setdiff1d(dmesh.exterior_facet_indices(mesh.topology), plane_facets)
    f2c = mesh.topology.connectivity(tdim - 1, tdim)
    c2f = mesh.topology.connectivity(tdim, tdim - 1)
    topo = basix.topology(basix.CellType.tetrahedron)
    edge_of = {frozenset(e): i for i, e in enumerate(topo[1])}
    layout = V.dofmap.dof_layout
    tri_nodes = []  # per facet: 3 vertex nodes then the edge nodes (v1 v2), (v2 v0), (v0 v1)
    for facet in outer_facets:
        cell = f2c.links(facet)[0]
        local = int(np.where(c2f.links(cell) == facet)[0][0])
        cdofs = V.dofmap.cell_dofs(cell)
        fv = topo[2][local]
        verts = [cdofs[layout.entity_dofs(0, a)[0]] for a in fv]
        edges = [cdofs[layout.entity_dofs(1, edge_of[frozenset((fv[(k + 1) % 3], fv[(k + 2) % 3]))])[0]]
                 for k in range(3)]
        tri_nodes.append(verts + edges)
    tri_nodes = np.array(tri_nodes, dtype=np.int64)
    used = np.unique(tri_nodes)
    # Each P2 boundary triangle is exactly quadratic (quadratic geometry, P2 displacement):
    # sampled on a lattice of `subdiv` steps per edge, split into subdiv^2 flat triangles.
    n_sub = args.subdiv
    lattice = [(i, j) for i in range(n_sub + 1) for j in range(n_sub + 1 - i)]
    index = {ij: k for k, ij in enumerate(lattice)}
    l1 = np.array([i for i, _ in lattice], dtype=float) / n_sub
    l2 = np.array([j for _, j in lattice], dtype=float) / n_sub
    l0 = 1.0 - l1 - l2
    shape = np.stack([l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), 4 * l1 * l2,
                      4 * l2 * l0, 4 * l0 * l1], 1)  # nodes a, b, c, bc, ca, ab
    local = []
    for i in range(n_sub):
        for j in range(n_sub - i):
            local.append((index[(i, j)], index[(i + 1, j)], index[(i, j + 1)]))
            if i + j + 1 < n_sub:
                local.append((index[(i + 1, j)], index[(i + 1, j + 1)], index[(i, j + 1)]))
    local = np.array(local, dtype=np.int64)
    sub_triangles = (np.arange(len(tri_nodes))[:, None, None] * len(lattice) + local[None]).reshape(-1, 3)

    def outer_surface(pos):
        return np.einsum("pk,fkd->fpd", shape, pos[tri_nodes]).reshape(-1, 3)

    # Near-nullspace (rigid-body modes) for GAMG.
    A = fpetsc.create_matrix(jacobian)
    b = fpetsc.create_vector(residual)
    ksp = PETSc.KSP().create(MPI.COMM_SELF)
    ksp.setOperators(A)
    opts = PETSc.Options()
    if args.solver == "cg":
        modes = []
        centred = X - X.mean(axis=0)
        for k in range(3):
            m = np.zeros((X.shape[0], 3))
            m[:, k] = 1.0
            modes.append(m)
        for (i, j) in ((0, 1), (1, 2), (2, 0)):
            m = np.zeros((X.shape[0], 3))
            m[:, i], m[:, j] = -centred[:, j], centred[:, i]
            modes.append(m)
        basis = np.linalg.qr(np.stack([m.ravel() for m in modes], 1))[0]
        vecs = []
        for k in range(6):
            vec = A.createVecLeft()
            vec.array[:] = basis[:, k]
            vecs.append(vec)
        A.setNearNullSpace(PETSc.NullSpace().create(vectors=vecs))
        ksp.setType("cg")
        ksp.getPC().setType("gamg")
        opts["pc_gamg_threshold"] = 0.02
        opts["mg_levels_ksp_type"] = "chebyshev"
        opts["mg_levels_pc_type"] = "jacobi"
        ksp.setTolerances(rtol=1e-10, atol=1e-14, max_it=2000)
    else:
        ksp.setType("preonly")
        ksp.getPC().setType("lu")
        ksp.getPC().setFactorSolverType("mumps")
    ksp.setFromOptions()
    dU = A.createVecRight()
    print(f"mesh: h {args.h} / {h_far / r:.3g} radii, {n_cells} tets, {n_dofs} dofs "
          f"({t_mesh:.1f} s)", flush=True)

    def set_core(phi):
        R = rotation_z(phi)
        values = (X - joint) @ R.T + joint - X
        u_core.x.array[:] = values.ravel()

    def total_energy():
        return fem.assemble_scalar(energy)

    tol = args.tol * mu * tissue_volume0
    stats = {"newton_iterations": 0, "linear_iterations": 0, "line_search_halvings": 0,
             "linear_s": 0.0}

    verbose = args.verbose

    def newton(label):
        e = total_energy()
        for it in range(25):
            A.zeroEntries()
            fpetsc.assemble_matrix(A, jacobian, bcs=bcs)
            A.assemble()
            with b.localForm() as bl:
                bl.set(0.0)
            fpetsc.assemble_vector(b, residual)
            b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
            fpetsc.set_bc(b, bcs, x0=u.vector, scale=-1.0)
            b.scale(-1.0)
            t_lin = time.perf_counter()
            ksp.solve(b, dU)
            stats["linear_s"] += time.perf_counter() - t_lin
            if ksp.getConvergedReason() < 0:
                raise StepFailed(f"{label}: linear solve failed ({ksp.getConvergedReason()})")
            stats["linear_iterations"] += ksp.getIterationNumber()
            stats["newton_iterations"] += 1
            decrement = dU.dot(b)  # -R . dU: twice the energy a full step would release
            u0 = u.x.array.copy()
            if abs(decrement) < tol:  # converged: the rest is below the energy's round-off
                u.x.array[:] = u0 + dU.array
                return it + 1, abs(decrement)
            step = 1.0
            while True:
                u.x.array[:] = u0 + step * dU.array
                e_new = total_energy()
                if np.isfinite(e_new) and e_new <= e - 1e-4 * step * decrement:
                    break
                step *= 0.5
                stats["line_search_halvings"] += 1
                if step < 1e-6:
                    raise StepFailed(f"{label}: line search failed (decrement {decrement:.2e})")
            e = e_new
            if verbose:
                print(f"    Newton {it + 1}: decrement {decrement:.3e}, step {step:g}, "
                      f"{ksp.getIterationNumber()} linear iterations", flush=True)
        raise StepFailed(f"{label}: Newton did not converge in 25 iterations")

    results = []
    target_angles = sorted(set(args.angles))
    theta = 0.0  # bend angle solved so far, degrees
    u_done = u.x.array.copy()
    previous = None  # (angle, solution) of the load step before, for the secant predictor
    step_now = args.step
    t_solve = 0.0
    load_steps = 0
    stats["step_halvings"] = 0
    w_blend = np.clip((jx - X[:, 0]) / (jx - core_end), 0.0, 1.0)[:, None]
    for target in target_angles:
        t0 = time.perf_counter()
        while theta < target - 1e-12:
            new_theta = min(target, theta + step_now)
            if target - new_theta < 1e-3 * args.step:
                new_theta = target
            if previous is None:
                # First step: turn the bind positions by the increment, fully at the core,
                # not at all at the plane, linearly in x between.
                dphi = -math.radians(new_theta - theta) / 2.0
                pos = X + u_done.reshape(-1, 3)
                turned = (pos - joint) @ rotation_z(dphi).T + joint
                u.x.array[:] = (pos + w_blend * (turned - pos) - X).ravel()
            else:
                # Secant predictor from the last two solved steps.
                a = (new_theta - theta) / (theta - previous[0])
                u.x.array[:] = u_done + a * (u_done - previous[1])
            set_core(-math.radians(new_theta) / 2.0)
            fem.set_bc(u.vector, bcs)
            try:
                its, dec = newton(f"bend {new_theta:.3f}")
            except StepFailed as e:
                # Halve the load step and try again from the last solution.
                stats["step_halvings"] += 1
                step_now /= 2.0
                print(f"  load step to {new_theta:7.3f} deg failed ({e}); step {step_now:g} deg",
                      flush=True)
                if step_now < 0.05:
                    raise RuntimeError(f"load steps below 0.05 degrees at {theta} degrees")
                u.x.array[:] = u_done
                continue
            previous = (theta, u_done)
            theta = new_theta
            u_done = u.x.array.copy()
            load_steps += 1
            step_now = min(args.step, 1.5 * step_now)
            print(f"  load step to {new_theta:7.3f} deg: {its} Newton iterations, "
                  f"decrement {dec:.2e}", flush=True)
        theta = target
        u.x.array[:] = u_done
        dt = time.perf_counter() - t0
        t_solve += dt
        # Positions in the suite's frame: turn the whole half by +theta/2 about the joint.
        pos = X + u.x.array.reshape(-1, 3)
        to_suite = rotation_z(math.radians(theta) / 2.0)
        pos_suite = (outer_surface(pos) - joint) @ to_suite.T + joint
        normal = to_suite @ np.array([1.0, 0.0, 0.0])
        vol = fem.assemble_scalar(volume_form)
        tvol = fem.assemble_scalar(tissue_volume_form)
        outer_x = pos[used, 0]
        results.append({
            "angle_deg": theta,
            "vertices": pos_suite.tolist(),
            "triangles": sub_triangles.tolist(),
            "bisector_point": joint.tolist(),
            "bisector_normal": normal.tolist(),
            "volume_change": vol / volume0 - 1.0,
            "tissue_volume_change": tvol / tissue_volume0 - 1.0,
            # > 0: the outer surface crosses the symmetry plane (the two sides would overlap).
            "surface_beyond_bisector": float((outer_x - jx).max() / r),
            "solve_s": dt,
        })
        print(f"bend {theta:5.1f} deg: volume change {100 * (vol / volume0 - 1):+.3f} % "
              f"(tissue {100 * (tvol / tissue_volume0 - 1):+.3f} %), surface beyond the "
              f"bisector {results[-1]['surface_beyond_bisector']:+.2e} radii, {dt:.1f} s",
              flush=True)

    out = {
        "solver": "FEniCSx (DOLFINx %s), P2 tetrahedra, quadratic geometry" % __import__(
            "dolfinx").__version__,
        "model": {"poisson_ratio": nu, "core_radius": model["core_radius"],
                  "core_stop": model["core_stop"], "limb_radius": r, "joint_x": jx,
                  "x_range": [x0, x1], "lambda_over_mu": lam / mu},
        "mesh": {"h_near": args.h, "h_far": h_far / r, "cells": int(n_cells), "dofs": int(n_dofs),
                 "outer_triangles": int(sub_triangles.shape[0])},
        "linear_solver": args.solver,
        "load_steps": load_steps,
        **stats,
        "mesh_s": t_mesh,
        "solve_s": t_solve,
        "total_s": time.perf_counter() - t_start,
        "frames": results,
    }
    with open(args.out, "w") as f:
        json.dump(out, f)
    print(f"mesh: h {args.h} / {h_far / r:.3g} radii, {n_cells} tets, {n_dofs} dofs "
          f"({t_mesh:.1f} s); {load_steps} load steps, {stats['newton_iterations']} Newton "
          f"iterations, {stats['linear_iterations']} {args.solver} iterations, solve "
          f"{t_solve:.1f} s (linear solves {stats['linear_s']:.1f} s), total {out['total_s']:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
