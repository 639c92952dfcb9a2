#!/usr/bin/python3
"""deploy/experiments/map_thickness.py against constructed murmur GMM .ply files.

Three components: an in-range one 0.02 m thin holding 100 points, an in-range one 0.5 m thick
holding 50, and a no-return one 2 m thick holding 1000 (free space: not counted). So 2 surface
components, and 50 / 150 of their support in components thicker than 0.1 or 0.4 m, none
thicker than 0.6 m.
"""
import io
import os
import struct
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "deploy", "experiments"))
import map_thickness  # noqa: E402

NAMES = ["x", "y", "z", "support", "in_range", "ox", "oy", "oz",
         "a0x", "a0y", "a0z", "a1x", "a1y", "a1z", "a2x", "a2y", "a2z"]
COMPONENTS = [  # (support, in_range, thinnest semi-axis along z)
    (100.0, 1, 0.02), (50.0, 1, 0.5), (1000.0, 0, 2.0)]


def ply_bytes(components, truncate=0):
    header = ["ply", "format binary_little_endian 1.0", "comment murmur GMM", "element vertex %d" % len(components)]
    header += ["property %s %s" % ("uchar" if n == "in_range" else "float", n) for n in NAMES]
    header.append("end_header")
    body = b""
    for support, in_range, thin in components:
        body += struct.pack("<4fB3f9f", 1.0, 2.0, 3.0, support, in_range, 0.0, 0.0, 0.0,
                            3.0, 0.0, 0.0, 0.0, 2.5, 0.0, 0.0, 0.0, thin)
    data = ("\n".join(header) + "\n").encode() + body
    return data[:len(data) - truncate] if truncate else data


class MapThicknessTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, data):
        path = os.path.join(self.tmp.name, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def test_shares_count_only_surfaces(self):
        comps = map_thickness.load_ply(self.write("robot_1.ply", ply_bytes(COMPONENTS)))
        self.assertEqual(len(comps), 3)
        self.assertAlmostEqual(map_thickness.thinnest_m(comps[1]), 0.5, places=6)
        count, support, shares = map_thickness.map_thickness(comps, [0.1, 0.4, 0.6])
        self.assertEqual(count, 2)
        self.assertAlmostEqual(support, 150.0)
        self.assertAlmostEqual(shares[0.1], 50.0 / 150.0)
        self.assertAlmostEqual(shares[0.4], 50.0 / 150.0)
        self.assertEqual(shares[0.6], 0.0)

    def test_a_truncated_file_is_an_error_naming_it(self):
        path = self.write("robot_2.ply", ply_bytes(COMPONENTS, truncate=5))
        with self.assertRaises(ValueError) as e:
            map_thickness.load_ply(path)
        self.assertIn("robot_2.ply", str(e.exception))
        with self.assertRaises(ValueError):
            map_thickness.load_ply(self.write("not.ply", b"hello"))

    def test_the_table_over_an_experiment_folder(self):
        run = os.path.join(self.tmp.name, "exp", "E1", "trial_1")
        os.makedirs(os.path.join(run, "maps"))
        with open(os.path.join(run, "summary.json"), "w") as f:
            f.write('{"outcome": "completed"}')
        with open(os.path.join(run, "maps", "robot_1.ply"), "wb") as f:
            f.write(ply_bytes(COMPONENTS))
        with open(os.path.join(run, "maps", "robot_2.ply"), "wb") as f:
            f.write(ply_bytes(COMPONENTS, truncate=5))  # skipped, named on stderr
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(map_thickness.main([os.path.join(self.tmp.name, "exp"), "--configs", "E1", "--thick", "0.1"]), 0)
        self.assertIn("| E1 | 1 | 2 | 33.3 % |", out.getvalue())


if __name__ == "__main__":
    unittest.main()
