#!/usr/bin/python3
"""How thick the team maps of an experiment folder are (thin structures smeared into thick ones).

    /usr/bin/python3 deploy/experiments/map_thickness.py EXP [--configs E1] [--thick 0.1,0.2,0.4]

For every finished run (EXP/<config>/trial_<k>/ with summary.json), every robot's final map
(maps/robot_<n>.ply, the 1-sigma semi-axes of each component): of the in-range components
(surfaces; no-return ends model free space), how many there are, and the share of their
support (points) held by components whose thinnest semi-axis exceeds each --thick value. A
surface seen by a depth camera is a few centimetres thick; a component much thicker than that
holds points of two depths (a bar and the wall behind it) as one blob, and the grid refilled
from it holds the bar only as thin probability. Prints a markdown table, mean over robots
and trials per configuration; writes nothing.
"""
import argparse
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import aggregate  # noqa: E402

TYPES = {"float": ("f", 4), "uchar": ("B", 1)}


def load_ply(path):
    """The components of a murmur GMM .ply: a list of dicts keyed by the vertex properties."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if end < 0:
        raise ValueError("%s: no PLY header end" % path)
    header = data[:end].decode("ascii", "replace").splitlines()
    if not header or header[0] != "ply" or "format binary_little_endian 1.0" not in header:
        raise ValueError("%s: not a binary little-endian PLY" % path)
    count, props = 0, []
    for line in header:
        words = line.split()
        if words[:2] == ["element", "vertex"]:
            count = int(words[2])
        elif words[:1] == ["property"]:
            if words[1] not in TYPES:
                raise ValueError("%s: property type %s not supported" % (path, words[1]))
            props.append((words[2], words[1]))
    fmt = "<" + "".join(TYPES[t][0] for _, t in props)
    size = struct.calcsize(fmt)
    body = data[end + len(b"end_header\n"):]
    if len(body) < count * size:
        raise ValueError("%s: %d vertices announced, %d bytes of %d present" % (path, count, len(body), count * size))
    names = [n for n, _ in props]
    return [dict(zip(names, struct.unpack_from(fmt, body, k * size))) for k in range(count)]


def thinnest_m(c):
    """The length of the smallest 1-sigma semi-axis (a2, the file orders a0 >= a1 >= a2)."""
    return math.sqrt(c["a2x"] ** 2 + c["a2y"] ** 2 + c["a2z"] ** 2)


def map_thickness(components, thick_m):
    """(in-range components, their support, {t: share of that support in components thicker than t})."""
    surfaces = [c for c in components if c.get("in_range", 1)]
    support = sum(c["support"] for c in surfaces)
    shares = {}
    for t in thick_m:
        held = sum(c["support"] for c in surfaces if thinnest_m(c) > t)
        shares[t] = held / support if support > 0 else 0.0
    return len(surfaces), support, shares


def run_maps(run_dir):
    d = os.path.join(run_dir, "maps")
    if not os.path.isdir(d):
        return []
    return sorted(os.path.join(d, n) for n in os.listdir(d) if n.startswith("robot_") and n.endswith(".ply"))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("exp_dir")
    p.add_argument("--configs", default=None, help="comma-separated configurations (default: all in the folder)")
    p.add_argument("--thick", default="0.1,0.2,0.4", help="comma-separated thinnest semi-axis bounds, m")
    args = p.parse_args(argv)
    if not os.path.isdir(args.exp_dir):
        print("map_thickness: no such folder: %s" % args.exp_dir, file=sys.stderr)
        return 2
    try:
        thick = [float(v) for v in args.thick.split(",")]
    except ValueError:
        print("map_thickness: --thick must be comma-separated numbers", file=sys.stderr)
        return 2
    configs = args.configs.split(",") if args.configs else aggregate.configs_in(args.exp_dir)
    print("| config | maps | in-range components per map | " + " | ".join("support in components > %g m" % t for t in thick) + " |")
    print("|---|---|---|" + "---|" * len(thick))
    for c in configs:
        rows = []
        for d in aggregate.trial_dirs(args.exp_dir, c):
            for path in run_maps(d):
                try:
                    row = map_thickness(load_ply(path), thick)
                except (OSError, ValueError, struct.error) as e:
                    print("map_thickness: skipped %s: %s" % (path, e), file=sys.stderr)
                    continue
                if row[0] > 0:  # E2 and E4 keep no mixture
                    rows.append(row)
        if not rows:
            continue
        n = len(rows)
        cells = ["%.1f %%" % (100.0 * sum(r[2][t] for r in rows) / n) for t in thick]
        print("| %s | %d | %.0f | %s |" % (c, n, sum(r[0] for r in rows) / n, " | ".join(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
