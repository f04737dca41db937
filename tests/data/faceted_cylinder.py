#!/usr/bin/env python3
"""Writes faceted_cylinder.ply: the `cylinder` of bench/cad_parts.py (radius 1, height 1.5, 256
facets round the axis, its caps fans from the axis), 30,000 points drawn uniformly by area with
numpy seed 2, as binary float32. On this draw lot's front once turned over at a rim and grew an
island facing into the part (see src/islands.rs); tests/quality_round_parts.rs meshes it.

usage: faceted_cylinder.py [OUT.ply]   (needs numpy)"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench"))
from cad_parts import parts, sample  # noqa: E402


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "faceted_cylinder.ply"
    tris, _ = parts()["cylinder"]
    points = sample(tris, 30_000, np.random.default_rng(2)).astype("<f4")
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(points)}\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n")
    with open(out, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(points.tobytes())


if __name__ == "__main__":
    main()
