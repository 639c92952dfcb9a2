#!/usr/bin/env python3
"""Duplicate modelling in a run's final maps (docs/network.md, "Duplicates").

    tests/integration/tools/map_overlap.py <run>/maps/robot_1.gmm [gate]

For every component, whether another component of the same kind (surface / free space)
is a near-duplicate of it: each mean inside the other's gate (squared Mahalanobis distance
< gate, default 1: within one sigma both ways; 9 is the ComponentUpdater's d_ll), split by
whether that other component belongs to the same robot or to a teammate. A near-duplicate of
a teammate's component models a surface the teammate had already modelled (or modelled
later). Pure Python, no numpy.
"""

import math
import struct
import sys
from collections import defaultdict

D_LL = 9.0
CELL_M = 1.0


def load(path):
    data = open(path, "rb").read()
    magic, version, size, count = struct.unpack_from("<4sHHQ", data, 0)
    assert magic == b"MGMM" and size == 61, "not a murmur GMM file"
    out = []
    for i in range(count):
        r = struct.unpack_from("<Qf3f3f6fB", data, 24 + 61 * i)
        cid, support = r[0], r[1]
        mean = r[5:8]
        xx, xy, xz, yy, yz, zz = r[8:14]
        # inverse of the symmetric 3x3 covariance (adjugate / determinant)
        a, b, c, d, e, f = yy * zz - yz * yz, xz * yz - xy * zz, xy * yz - xz * yy, xx * zz - xz * xz, xy * xz - xx * yz, xx * yy - xy * xy
        det = xx * a + xy * b + xz * c
        inv = (a / det, b / det, c / det, d / det, e / det, f / det)
        reach = 3.0 * math.sqrt(max(xx, yy, zz))
        out.append({"id": cid, "robot": cid >> 48, "inc": (cid >> 32) & 0xFFFF, "support": support, "mean": mean,
                    "inv": inv, "reach": reach, "in_range": r[14]})
    return out


def mahalanobis2(g, p):
    dx, dy, dz = (p[0] - g["mean"][0], p[1] - g["mean"][1], p[2] - g["mean"][2])
    a, b, c, d, e, f = g["inv"]
    return a * dx * dx + d * dy * dy + f * dz * dz + 2 * (b * dx * dy + c * dx * dz + e * dy * dz)


def main():
    comps = load(sys.argv[1])
    gate = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    grid = defaultdict(list)
    for k, g in enumerate(comps):
        lo = [math.floor((g["mean"][i] - g["reach"]) / CELL_M) for i in range(3)]
        hi = [math.floor((g["mean"][i] + g["reach"]) / CELL_M) for i in range(3)]
        for x in range(lo[0], hi[0] + 1):
            for y in range(lo[1], hi[1] + 1):
                for z in range(lo[2], hi[2] + 1):
                    grid[(x, y, z)].append(k)
    # Each robot's ids count up: the later half of its counters is what it created late.
    counters = defaultdict(list)
    for g in comps:
        counters[g["robot"]].append(g["id"] & 0xFFFFFFFF)
    median = {r: sorted(v)[len(v) // 2] for r, v in counters.items()}
    rows = defaultdict(lambda: {"n": 0, "self": 0, "team": 0, "team_only": 0})
    for k, g in enumerate(comps):
        cell = tuple(math.floor(g["mean"][i] / CELL_M) for i in range(3))
        same = team = False
        for j in grid[cell]:
            if j == k or comps[j]["in_range"] != g["in_range"]:
                continue
            if mahalanobis2(comps[j], g["mean"]) < gate and mahalanobis2(g, comps[j]["mean"]) < gate:
                if comps[j]["robot"] == g["robot"]:
                    same = True
                else:
                    team = True
        half = "late" if (g["id"] & 0xFFFFFFFF) >= median[g["robot"]] else "early"
        for key in ((g["robot"], "all", "all"), (g["robot"], half, "surface" if g["in_range"] else "free")):
            s = rows[key]
            s["n"] += 1
            s["self"] += same
            s["team"] += team
            s["team_only"] += team and not same
    kinds = defaultdict(int)
    for g in comps:
        kinds["surface" if g["in_range"] else "free"] += 1
    print(f"{len(comps)} components ({kinds['surface']} surface, {kinds['free']} free space); near-duplicate gate {gate}")
    print("robot  half   kind      components  dup of own  dup of teammate  only of teammate")
    for key in sorted(rows):
        s = rows[key]
        print(f"{key[0]:5d}  {key[1]:5s}  {key[2]:8s}  {s['n']:10d}  {s['self'] / s['n']:10.1%}  {s['team'] / s['n']:15.1%}"
              f"  {s['team_only'] / s['n']:16.1%}")


if __name__ == "__main__":
    main()
