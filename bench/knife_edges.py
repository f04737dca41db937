#!/usr/bin/env python3
"""Randomly sampled sharp edges, for the README's knife-edge figures:

    knife_edges.py wedge DIHEDRAL_DEG OUT.ply [--points N] [--seed S]
    knife_edges.py prism APEX_DEG OUT.ply [--points N] [--seed S]

`wedge`: two unit squares sharing the edge x = 0 (along y) at DIHEDRAL_DEG to each other,
N/2 uniform random points on each (default N 8000); an open surface with one true boundary.
`prism`: a closed triangular prism 2 long whose cross-section is an isosceles triangle with
base 1 and apex angle APEX_DEG (90 gives two 45-degree edges at the base), its three sides and
two end caps sampled uniformly by area (default N 30,000). No point lies on an edge: each
crease falls between samples, as on a scanned CAD part. Writes ASCII PLY. Needs numpy (the
meshq venv has it)."""
import argparse

import numpy as np


def wedge(dihedral_deg, n, rng):
    a = np.radians(dihedral_deg)
    half = n // 2
    s = rng.uniform(0.0, 1.0, (half, 2))
    t = rng.uniform(0.0, 1.0, (n - half, 2))
    face_a = np.c_[s[:, 0], s[:, 1], np.zeros(half)]
    face_b = np.c_[t[:, 0] * np.cos(a), t[:, 1], t[:, 0] * np.sin(a)]
    return np.r_[face_a, face_b]


def prism(apex_deg, n, rng, length=2.0, base=1.0):
    half_apex = np.radians(apex_deg) / 2.0
    height = base / 2.0 / np.tan(half_apex)
    corners = [np.array([0.0, -base / 2]), np.array([0.0, base / 2]), np.array([height, 0.0])]
    sides = [(corners[i], corners[(i + 1) % 3]) for i in range(3)]
    side_areas = [np.linalg.norm(q - p) * length for p, q in sides]
    cap_area = base * height / 2.0
    total = sum(side_areas) + 2.0 * cap_area
    parts = []
    for (p, q), area in zip(sides, side_areas):
        m = int(round(n * area / total))
        t = rng.uniform(0.0, 1.0, (m, 1))
        xz = p + t * (q - p)
        parts.append(np.c_[xz[:, 0], rng.uniform(0.0, length, m), xz[:, 1]])
    m = int(round(n * cap_area / total))
    a, b, c = corners
    for y in (0.0, length):
        uv = rng.uniform(0.0, 1.0, (m, 2))
        flip = uv.sum(axis=1) > 1.0
        uv[flip] = 1.0 - uv[flip]
        xz = a + uv[:, :1] * (b - a) + uv[:, 1:] * (c - a)
        parts.append(np.c_[xz[:, 0], np.full(m, y), xz[:, 1]])
    return np.concatenate(parts)


def write_ply(path, points):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\n")
        f.write(f"element vertex {len(points)}\n")
        f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
        np.savetxt(f, points, fmt="%.7f")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("shape", choices=["wedge", "prism"])
    ap.add_argument("angle", type=float, help="wedge: dihedral; prism: apex angle (degrees)")
    ap.add_argument("out")
    ap.add_argument("--points", type=int)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    if not 0.0 < args.angle < 180.0:
        ap.error("the angle must lie strictly between 0 and 180 degrees")
    rng = np.random.default_rng(args.seed)
    if args.shape == "wedge":
        points = wedge(args.angle, args.points or 8000, rng)
    else:
        points = prism(args.angle, args.points or 30000, rng)
    write_ply(args.out, points)


if __name__ == "__main__":
    main()
