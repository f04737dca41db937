#!/usr/bin/env python3
"""A simulated terrestrial laser scan, for the README's anisotropic-sampling figures:

    simulated_tls.py OUT.ply [--step DEG] [--noise M] [--seed N] [--radius M]

One scanner 1.8 m over a ground disc of radius `--radius` m (default 25), with a box building ([8, 14] x [-3, 3] x
[0, 5] m) and a pole (radius 0.15 m, 4 m tall, at (4, 5)); rays on an azimuth x elevation grid
of `--step` degrees (default 0.35) from -60 to +40 degrees, each hit moved by Gaussian noise of
`--noise` metres (default 0.002) per coordinate. The ground's rings lie r^2 * step / 1.8 apart
at range r, the points on a ring r * step: the farther ground is sampled ever more
anisotropically, as a real scan's is. Writes ASCII PLY; the default gives 173,789 points.
Needs numpy (the meshq venv has it)."""
import argparse

import numpy as np

SCANNER = np.array([0.0, 0.0, 1.8])
BOX = (np.array([8.0, -3.0, 0.0]), np.array([14.0, 3.0, 5.0]))
POLE = (np.array([4.0, 5.0]), 0.15, 4.0)


def ground_hits(d, radius):
    t = np.full(len(d), np.inf)
    down = d[:, 2] < 0
    t[down] = -SCANNER[2] / d[down, 2]
    hit = SCANNER + np.where(np.isfinite(t), t, 0.0)[:, None] * d
    t[np.hypot(hit[:, 0], hit[:, 1]) > radius] = np.inf
    return t


def box_hits(d):
    lo, hi = BOX
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - SCANNER) / d, (hi - SCANNER) / d
    near = np.nanmax(np.minimum(t1, t2), axis=1)
    far = np.nanmin(np.maximum(t1, t2), axis=1)
    return np.where((near <= far) & (near > 0), near, np.inf)


def pole_hits(d):
    (cx, cy), r, height = POLE
    ox, oy = SCANNER[0] - cx, SCANNER[1] - cy
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = 2 * (ox * d[:, 0] + oy * d[:, 1])
    c = ox * ox + oy * oy - r * r
    disc = b * b - 4 * a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (-b - np.sqrt(disc)) / (2 * a)
    z = SCANNER[2] + t * d[:, 2]
    return np.where((disc > 0) & (t > 0) & (z > 0) & (z < height), t, np.inf)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--step", type=float, default=0.35, help="angular step, degrees")
    ap.add_argument("--noise", type=float, default=0.002, help="noise per coordinate, metres")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--radius", type=float, default=25.0, help="ground disc radius, metres")
    args = ap.parse_args()
    step = np.radians(args.step)
    azimuth = np.arange(0, 2 * np.pi, step)
    elevation = np.arange(np.radians(-60), np.radians(40), step)
    a, e = np.meshgrid(azimuth, elevation)
    d = np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], -1).reshape(-1, 3)
    t = np.minimum(np.minimum(ground_hits(d, args.radius), box_hits(d)), pole_hits(d))
    hit = np.isfinite(t)
    p = SCANNER + t[hit, None] * d[hit]
    p += np.random.default_rng(args.seed).normal(0.0, args.noise, p.shape)
    with open(args.out, "w") as f:
        f.write(
            "ply\nformat ascii 1.0\n"
            f"element vertex {len(p)}\n"
            "property float x\nproperty float y\nproperty float z\nend_header\n"
        )
        np.savetxt(f, p, fmt="%.5f")
    print(f"{args.out}: {len(p)} points")


if __name__ == "__main__":
    main()
