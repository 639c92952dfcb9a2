#!/usr/bin/python3
"""Where and when the robots of an experiment folder collided (the target is none).

    /usr/bin/python3 deploy/experiments/collisions.py EXP [--configs E1,E2] [--radius 0.5] [--before 3.0]

For every finished run (EXP/<config>/trial_<k>/ with summary.json): world_sim's collision
events (world_sim.json, one per contact however many ticks it lasts), grouped per robot and spot
(within --radius of the group's first event), with the ticks the spot's contacts lasted, the
robot's motion over the --before simulated seconds ahead of the spot's first event (robots.csv,
telemetry once per second) and its telemetry state then. Prints a markdown table; writes nothing.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import aggregate  # noqa: E402


def track(run_dir, robot):
    """[(sim_s, state, (x, y, z))] of one robot from robots.csv, ascending time."""
    out = []
    for r in aggregate.read_csv(os.path.join(run_dir, "robots.csv")):
        try:
            if int(r["robot"]) != robot:
                continue
            out.append((float(r["sim_s"]), r.get("state", ""), (float(r["x_m"]), float(r["y_m"]), float(r["z_m"]))))
        except (KeyError, ValueError):
            continue
    return sorted(out)


def at(samples, t):
    """The last sample at or before t (or the first one)."""
    best = samples[0] if samples else None
    for s in samples:
        if s[0] <= t + 1e-9:
            best = s
    return best


def spots_of(run_dir, radius_m, before_s):
    rows = []
    tracks = {}
    for g in aggregate.collision_spots(aggregate.collision_events(run_dir), radius_m):
        samples = tracks.setdefault(g["robot"], track(run_dir, g["robot"]))
        motion, state = None, "?"
        if samples:
            a, b = at(samples, g["first_s"] - before_s), at(samples, g["first_s"])
            motion = tuple(q - p for p, q in zip(a[2], b[2]))
            state = b[1]
        rows.append(dict(g, motion=motion, state=state))
    return rows


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("exp_dir")
    p.add_argument("--configs", default=None, help="comma-separated configurations (default: all in the folder)")
    p.add_argument("--radius", type=float, default=0.5, help="events of a robot within this of a spot's first are one spot, m")
    p.add_argument("--before", type=float, default=3.0, help="motion over this many simulated seconds before a spot's first event")
    args = p.parse_args(argv)
    if not os.path.isdir(args.exp_dir):
        print("collisions: no such folder: %s" % args.exp_dir, file=sys.stderr)
        return 2
    configs = args.configs.split(",") if args.configs else aggregate.configs_in(args.exp_dir)
    print("| config | trial | robot | contacts | ticks in contact | first s | last s | position (x, y, z) m "
          "| motion in the %.0f s before (dx, dy, dz) m | state |" % args.before)
    print("|---|---|---|---|---|---|---|---|---|---|")
    total = 0
    for c in configs:
        for d in aggregate.trial_dirs(args.exp_dir, c):
            for g in spots_of(d, args.radius, args.before):
                total += g["count"]
                m = "(%.2f, %.2f, %.2f)" % g["motion"] if g["motion"] else "-"
                ticks = "-" if g["ticks"] is None else str(g["ticks"])
                print("| %s | %s | %s | %d | %s | %.1f | %.1f | (%.2f, %.2f, %.2f) | %s | %s |" % (
                    c, os.path.basename(d), g["robot"], g["count"], ticks, g["first_s"], g["last_s"], *g["position"], m,
                    g["state"]))
    print("\n%d collision events (contacts)." % total)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
