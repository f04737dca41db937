#!/usr/bin/env python3
"""CAD-like parts sampled uniformly at random by area from their tessellation, for the README's
figures on round parts and sharp edges:

    cad_parts.py OUT_DIR [--points N] [--seeds 1,2,3] [--noise S]

Writes OUT_DIR/PART_SEED.ply (ASCII PLY, x y z) for each part and seed (default 30,000 points,
seeds 1-3) and prints each part's genus. `--noise S` moves every point by Gaussian noise in
3D of S times the part's mean spacing (that of a uniform random sampling of its area,
0.5·√(area/N)), as a scanner's would; the points before the noise are those without it. Polycubes (unions of unit cubes, every edge 90°):
`cube` 4×4×4, `lbracket` an L of 6×2×6, `frame` a 6×6×2 slab with a 2×2 hole through it,
`steps` a staircase 6×3×4. Parts of revolution (256 facets round the axis, caps as fans):
`pipe` (radii 0.6 and 1, height 1.5), `cylinder` (radius 1, height 1.5), `flange` (a tube of
radii 0.3 and 0.7 on a disc of radius 1.5). No point lies on an edge. Needs numpy (the meshq
venv has it)."""
import argparse
import os

import numpy as np


def write_ply(path, points):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\n"
                f"element vertex {len(points)}\n"
                "property float x\nproperty float y\nproperty float z\nend_header\n")
        np.savetxt(f, points, fmt="%.7f")


def sample(tris, n, rng):
    area = np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1) / 2
    pick = rng.choice(len(tris), n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tris[pick]
    return t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])


def mean_spacing(tris, n):
    """The mean distance to the nearest neighbour of n uniform random points on the triangles."""
    area = np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1).sum() / 2
    return 0.5 * np.sqrt(area / n)


def polycube(filled):
    """The boundary faces of a union of unit voxels, two triangles each."""
    filled = np.pad(filled, 1)
    tris = []
    for axis in range(3):
        steps = np.diff(filled.astype(int), axis=axis)
        for index in np.argwhere(steps != 0):
            corner = index.astype(float)
            corner[axis] += 1
            e = [np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]]
            c = [corner, corner + e[0], corner + e[0] + e[1], corner + e[1]]
            tris += [[c[0], c[1], c[2]], [c[0], c[2], c[3]]]
    return np.array(tris)


def revolve(profile, segments=256):
    """The surface swept by a closed (r, z) profile round the z axis."""
    tris = []
    angles = np.linspace(0, 2 * np.pi, segments + 1)
    for i in range(len(profile)):
        (r0, z0), (r1, z1) = profile[i], profile[(i + 1) % len(profile)]
        for a, b in zip(angles[:-1], angles[1:]):
            q = [np.array([r * np.cos(t), r * np.sin(t), z])
                 for r, z, t in ((r0, z0, a), (r0, z0, b), (r1, z1, b), (r1, z1, a))]
            tris += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    return np.array(tris)


def parts():
    cube = np.ones((4, 4, 4), bool)
    lbracket = np.zeros((6, 2, 6), bool)
    lbracket[:, :, :2] = True
    lbracket[:2, :, :] = True
    frame = np.ones((6, 6, 2), bool)
    frame[2:4, 2:4, :] = False
    steps = np.zeros((6, 3, 4), bool)
    for i in range(6):
        steps[i, :, :1 + (i * 4) // 6] = True
    return {
        "cube": (polycube(cube), 0),
        "lbracket": (polycube(lbracket), 0),
        "frame": (polycube(frame), 1),
        "steps": (polycube(steps), 0),
        "pipe": (revolve([(0.6, 0), (1, 0), (1, 1.5), (0.6, 1.5)]), 1),
        "cylinder": (revolve([(0, 0), (1, 0), (1, 1.5), (0, 1.5)]), 0),
        "flange": (revolve([(0.3, 0), (1.5, 0), (1.5, 0.3), (0.7, 0.3), (0.7, 1.5), (0.3, 1.5)]), 1),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--points", type=int, default=30_000)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--noise", type=float, default=0.0,
                    help="Gaussian noise in 3D, in mean spacings (default 0: none)")
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    for seed in (int(s) for s in args.seeds.split(",")):
        for name, (tris, genus) in parts().items():
            rng = np.random.default_rng(seed)
            points = sample(tris, args.points, rng)
            if args.noise > 0:
                sigma = args.noise * mean_spacing(tris, args.points)
                points = points + rng.normal(0.0, sigma, points.shape)
            points = points.astype(np.float32)
            write_ply(os.path.join(args.out_dir, f"{name}_{seed}.ply"), points)
            if seed == int(args.seeds.split(",")[0]):
                print(name, "genus", genus)


if __name__ == "__main__":
    main()
