#!/usr/bin/env python3
"""Writes faceted_cylinder.ply: 30,000 points drawn uniformly by area (numpy seed 2) from the
tessellated export of a closed cylinder, radius 1, height 1.5, 256 facets round the axis, its
caps fans from the axis. On this draw lot's front once turned over at a rim and grew an island
facing into the part (see src/islands.rs); tests/quality_round_parts.rs meshes it.

usage: faceted_cylinder.py [OUT.ply]   (needs numpy)"""
import sys

import numpy as np


def tessellation(segments=256, radius=1.0, height=1.5):
    """Triangles of the cylinder's surface of revolution, profile bottom cap, wall, top cap."""
    profile = [(0.0, 0.0), (radius, 0.0), (radius, height), (0.0, height)]
    angles = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    tris = []
    for i in range(len(profile)):
        (r0, z0), (r1, z1) = profile[i], profile[(i + 1) % len(profile)]
        for a, b in zip(angles[:-1], angles[1:]):
            q = [np.array([r * np.cos(t), r * np.sin(t), z])
                 for r, z, t in ((r0, z0, a), (r0, z0, b), (r1, z1, b), (r1, z1, a))]
            tris += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    return np.array(tris)


def sample(tris, n, rng):
    area = np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1) / 2
    pick = rng.choice(len(tris), n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tris[pick]
    return t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "faceted_cylinder.ply"
    points = sample(tessellation(), 30_000, np.random.default_rng(2)).astype("<f4")
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(points)}\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n")
    with open(out, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(points.tobytes())


if __name__ == "__main__":
    main()
