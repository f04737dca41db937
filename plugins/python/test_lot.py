"""Tests of the ctypes binding against the real library: python3 test_lot.py

Needs LOT_LIBRARY (or liblot beside lot.py, or on the system paths); LOT_TEST_CLOUD may name a
binary PLY cloud to mesh as well. NumPy is optional: without it unittest reports the NumPy tests
as skipped.
"""

import math
import os
import struct
import sys
import threading
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lot  # noqa: E402

try:
    import numpy
except ImportError:
    numpy = None


def grid(n=10):
    """An n x n grid in the plane z = 0, the README's example: 2 (n - 1)^2 triangles."""
    return [(float(i % n), float(i // n), 0.0) for i in range(n * n)]


def sphere(n=2000):
    """A Fibonacci sphere: a closed surface lot meshes with no boundary."""
    golden = math.pi * (3 - math.sqrt(5))
    points = []
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        points.append((r * math.cos(golden * i), r * math.sin(golden * i), z))
    return points


def edges_of(triangles):
    counts = {}
    for a, b, c in triangles:
        for u, v in ((a, b), (b, c), (c, a)):
            counts[(u, v)] = counts.get((u, v), 0) + 1
    return counts


class Binding(unittest.TestCase):
    def test_struct_sizes_match_the_library(self):
        # load_library refuses a lot_params the library does not know; this states the sizes
        # the x86-64/aarch64 header gives, so a drift shows up as a readable failure.
        lot.load_library()
        self.assertEqual(lot.ctypes.sizeof(lot._Params), 48)
        self.assertEqual(lot.ctypes.sizeof(lot._Summary), 88)

    def test_version_and_defaults(self):
        self.assertEqual(lot.version(), lot.HEADER_VERSION)
        d = lot.defaults()
        self.assertEqual(set(d), {p.name for p in lot.PARAMETERS})
        self.assertEqual(d["k"], 24)
        self.assertAlmostEqual(d["max_normal_angle_deg"], 60.0)
        self.assertAlmostEqual(d["min_edge_distance_ratio"], 1 / 3, places=6)
        self.assertIs(d["reseed"], True)

    def test_sequence_of_triples(self):
        triangles = lot.triangulate(grid())
        self.assertEqual(len(triangles), 162)
        self.assertTrue(all(isinstance(t, tuple) and len(t) == 3 for t in triangles))
        self.assertTrue(all(0 <= i < 100 for t in triangles for i in t))

    def test_summary_and_orientation(self):
        triangles, summary = lot.triangulate_with_summary(sphere())
        self.assertEqual(summary.triangles, len(triangles))
        self.assertEqual(summary.points, 2000)
        self.assertEqual(summary.boundary_loops, 0)
        # Closed and consistently oriented: every directed edge once, its twin once.
        edges = edges_of(triangles)
        self.assertTrue(all(n == 1 for n in edges.values()))
        self.assertTrue(all((v, u) in edges for u, v in edges))

    def test_parameters_reach_the_library(self):
        with self.assertRaises(lot.LotError) as caught:
            lot.triangulate(grid(), k=2)
        self.assertEqual(caught.exception.status, lot.STATUS_INVALID_PARAMETER)
        self.assertIn("k", caught.exception.detail)
        with self.assertRaises(lot.LotError):
            lot.triangulate(grid(), threads=-1)
        with self.assertRaises(TypeError):
            lot.triangulate(grid(), neighbours=8)
        self.assertEqual(len(lot.triangulate(grid(), k=8, reseed=False, threads=1)), 162)

    def test_errors_carry_the_detail(self):
        points = grid()
        points[17] = (float("nan"), 0.0, 0.0)
        with self.assertRaises(lot.LotError) as caught:
            lot.triangulate(points)
        self.assertIn("17", str(caught.exception))
        with self.assertRaises(lot.LotError):
            lot.triangulate([(0, 0, 0), (1, 1, 1), (2, 2, 2), (3, 3, 3)])  # collinear
        with self.assertRaises(ValueError):
            lot.triangulate([(0, 0), (1, 1), (2, 2)])

    def test_progress_and_cancel(self):
        stages = []
        lot.triangulate(sphere(), progress=lambda f, s: stages.append((f, s)))
        self.assertTrue(stages)
        self.assertTrue(all(0.0 <= f <= 1.0 for f, _ in stages))
        self.assertIn("growth", {s for _, s in stages})
        with self.assertRaises(lot.CancelledError):
            lot.triangulate(sphere(), progress=lambda f, s: s != "growth")

    def test_exception_in_callback_is_reraised(self):
        def boom(fraction, stage):
            raise KeyError("from the callback")

        with self.assertRaises(KeyError):
            lot.triangulate(sphere(), progress=boom)

    def test_concurrent_calls(self):
        results = []
        threads = [threading.Thread(target=lambda: results.append(len(lot.triangulate(sphere()))))
                   for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(set(results)), 1)

    def test_explicit_library_path(self):
        path = lot.library_path()
        self.assertEqual(len(lot.triangulate(grid(), library=path)), 162)
        with self.assertRaises(lot.LotError):
            lot.load_library("/nonexistent/liblot.so")


@unittest.skipIf(numpy is None, "NumPy is not installed: its path is not tested")
class NumpyInput(unittest.TestCase):
    def test_float32_float64_and_strided_agree(self):
        points = numpy.array(sphere(), dtype=numpy.float64)
        t64 = lot.triangulate(points)
        self.assertEqual(t64.dtype, numpy.uint32)
        self.assertEqual(t64.shape[1], 3)
        t32 = lot.triangulate(points.astype(numpy.float32))
        # A non-contiguous view (every column of a wider array) is packed by the binding.
        wide = numpy.zeros((len(points), 6))
        wide[:, ::2] = points
        tview = lot.triangulate(wide[:, ::2])
        self.assertTrue(numpy.array_equal(t64, tview))
        self.assertEqual(len(t32), len(t64))

    def test_bad_shape(self):
        with self.assertRaises(ValueError):
            lot.triangulate(numpy.zeros((10, 2)))


def read_ply_xyz(path):
    """x y z of a binary little-endian PLY whose vertex properties are all floats."""
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        count = next(int(h.split()[2]) for h in header if h.startswith("element vertex"))
        names = [h.split()[2] for h in header if h.startswith("property float")]
        assert "format binary_little_endian 1.0" in header, "only binary little-endian PLY"
        data = struct.unpack(f"<{count * len(names)}f", f.read(4 * count * len(names)))
    x = names.index("x")
    return [data[i + x:i + x + 3] for i in range(0, len(data), len(names))]


class Cloud(unittest.TestCase):
    @unittest.skipUnless(os.environ.get("LOT_TEST_CLOUD"), "no LOT_TEST_CLOUD given")
    def test_cloud_manifold(self):
        triangles = lot.triangulate(read_ply_xyz(os.environ["LOT_TEST_CLOUD"]))
        self.assertGreater(len(triangles), 0)
        self.assertTrue(all(n == 1 for n in edges_of(triangles).values()))


if __name__ == "__main__":
    unittest.main(verbosity=2)
