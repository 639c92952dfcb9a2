#!/usr/bin/python3
"""Runs a matrix of experiment configurations x trials with murmur_launch, then aggregates.

    /usr/bin/python3 deploy/experiments/run_matrix.py --scenario deploy/scenarios/experiment_aws.yaml \\
        --configs E1,E2,E3,E4 --trials 5 --duration 300 --out experiments/aws

Layout: OUT/experiment.json (the matrix), OUT/<config>/trial_<k>/ (one run folder each, the
launcher's --run-dir), OUT/results.* and figures (aggregate.py). Trial k uses
sim.start_seed = seed_base + k in every configuration, so the start poses (sampled near the
floor by world_sim's start sampler) are the same across configurations; the scenario must not
list sim.start_poses. Runs go one after another (lockstep: simulated time waits for every
robot, so the load changes the wall time; thread timing inside a robot still varies, so a
repeated run is close but not bit-identical). Resumable: a run whose folder holds
run_matrix.json (written here once the launcher has ended by itself, or at the timeout, with
summary.json in place) is not repeated; any other folder is cleared and run again. An
interrupted run's folder holds summary.json too (the monitor writes it on shutdown), so
summary.json alone does not count. Exit status: 0 all runs finished and aggregated, 1 some run
failed (the others still ran), 2 bad arguments, 130 interrupted.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import aggregate  # noqa: E402

CONFIGS = ("E1", "E2", "E3", "E4")


def parse(argv):
    p = argparse.ArgumentParser(description="murmur experiment matrix")
    p.add_argument("--scenario", required=True, help="scenario YAML (world, team, sensor; no sim.start_poses)")
    p.add_argument("--configs", default="E1,E2,E3,E4", help="comma-separated subset of E1,E2,E3,E4")
    p.add_argument("--trials", type=int, default=5)
    p.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the scenario's duration_s)")
    p.add_argument("--out", required=True, help="experiment folder")
    p.add_argument("--seed-base", type=int, default=100, help="trial k uses sim.start_seed = seed_base + k")
    p.add_argument("--launcher", default=None, help="murmur_launch (default: build/bin/murmur_launch of this checkout)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="extra override for every run")
    p.add_argument("--domain-base", type=int, default=None, help="DDS domain base for the runs (SIM N, TEAM N+1)")
    p.add_argument("--timeout-factor", type=float, default=0.0,
                   help="kill a run after this many wall seconds per simulated second (0 = never)")
    p.add_argument("--log-level", default="info", choices=["trace", "debug", "info", "warn", "error"],
                   help="log level of every process of every run (debug: each plan, with its kind)")
    p.add_argument("--aggregate-only", action="store_true", help="only aggregate what is finished")
    args = p.parse_args(argv)
    configs = [c.strip() for c in args.configs.split(",") if c.strip()]
    bad = [c for c in configs if c not in CONFIGS]
    if bad or not configs:
        p.error("unknown configuration(s) %s; choose from %s" % (", ".join(bad) or "(none)", ", ".join(CONFIGS)))
    if args.trials < 1:
        p.error("--trials must be >= 1")
    if not os.path.isfile(args.scenario):
        p.error("no such scenario file: %s" % args.scenario)
    for s in args.set:
        if "=" not in s:
            p.error("--set expects KEY=VALUE, got %r" % s)
    args.configs = configs
    if args.domain_base is not None and 100 <= args.domain_base <= 229:
        # tests/support/test_domain.cpp reserves 100..229 (flock per test process), not this runner:
        # a test on the same domains feeds its robots' data into the runs (seen once: E2 runs
        # merged 6,600 foreign components).
        print("run_matrix: warning: --domain-base %d lies in the tests' range 100-229; a test running at the "
              "same time can share these domains (use >= 230 or the scenario's own, unless this process reserved them, as the tests do)" % args.domain_base,
              file=sys.stderr, flush=True)
    if args.launcher is None:
        args.launcher = os.path.join(os.path.dirname(os.path.dirname(HERE)), "build", "bin", "murmur_launch")
    return args


MARKER = "run_matrix.json"


def finished(run_dir):
    return os.path.exists(os.path.join(run_dir, MARKER))


def mark_finished(run_dir, code, wall_s, outcome):
    """Records that the run ended without an interruption (its summary.json is then complete)."""
    if not os.path.exists(os.path.join(run_dir, "summary.json")):
        return
    with open(os.path.join(run_dir, MARKER), "w") as f:
        json.dump({"exit": code, "wall_s": wall_s, "outcome": outcome}, f)


def overrides(args, config, trial):
    sets = ["experiment.config=%s" % config, "monitor.config_name=%s" % config,
            "sim.start_seed=%d" % (args.seed_base + trial), "monitor.dashboard.port=0",
            "monitor.dashboard.screenshot=false"]
    if args.duration is not None:
        sets.append("duration_s=%g" % args.duration)
    return sets + list(args.set)


def fmt_s(s):
    s = int(round(s))
    return "%dh%02dm" % (s // 3600, (s % 3600) // 60) if s >= 3600 else "%dm%02ds" % (s // 60, s % 60)


def run_one(args, config, trial, run_dir, stop):
    if os.path.isdir(run_dir):
        shutil.rmtree(run_dir)  # an unfinished run: start it again
    os.makedirs(os.path.dirname(run_dir), exist_ok=True)
    cmd = [args.launcher, "--scenario", os.path.abspath(args.scenario), "--run-dir", run_dir, "--log-level", args.log_level]
    if args.domain_base is not None:
        cmd += ["--domain-base", str(args.domain_base)]
    for s in overrides(args, config, trial):
        cmd += ["--set", s]
    with open(os.path.join(os.path.dirname(run_dir), "trial_%d.command" % trial), "w") as f:
        f.write(" ".join(cmd) + "\n")
    log = open(os.path.join(os.path.dirname(run_dir), "trial_%d.launch.log" % trial), "w")
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    limit = args.timeout_factor * (args.duration or 0) if args.timeout_factor > 0 else None
    outcome = "ended"
    while proc.poll() is None:
        if stop["requested"]:
            proc.send_signal(signal.SIGINT)
            proc.wait()
            outcome = "interrupted"
            break
        if limit and time.monotonic() - start > limit:
            outcome = "timeout"
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            break
        time.sleep(0.5)
    log.close()
    wall = time.monotonic() - start
    if outcome != "interrupted":
        mark_finished(run_dir, proc.returncode, wall, outcome)
    return proc.returncode, wall


def main(argv):
    args = parse(argv)
    os.makedirs(args.out, exist_ok=True)
    manifest_path = os.path.join(args.out, "experiment.json")
    manifest = aggregate.read_json(manifest_path)
    robots = None
    try:
        import yaml  # python3-yaml, optional: only to record the team size
        with open(args.scenario) as f:
            robots = ((yaml.safe_load(f) or {}).get("team") or {}).get("robots")
    except Exception:  # noqa: BLE001 - the team size is then read from each summary
        robots = None
    for s in args.set:
        if s.startswith("team.robots="):
            robots = int(s.split("=", 1)[1])
    known = list(manifest.get("configs", []))
    manifest.update({"scenario": os.path.abspath(args.scenario), "duration_s": args.duration,
                     "trials": max(args.trials, int(manifest.get("trials", 0))), "seed_base": args.seed_base,
                     "configs": known + [c for c in args.configs if c not in known], "sets": args.set,
                     "robots": robots or manifest.get("robots"), "machine": os.uname().nodename,
                     "cpus": os.cpu_count()})
    with open(manifest_path, "w") as f:
        json.dump(manifest, f, indent=1)
    status = 0
    if not args.aggregate_only:
        if not os.access(args.launcher, os.X_OK):
            print("run_matrix: launcher not found or not executable: %s (build murmur_launch or pass --launcher)"
                  % args.launcher, file=sys.stderr)
            return 2
        stop = {"requested": False}
        signal.signal(signal.SIGINT, lambda *_: stop.__setitem__("requested", True))
        signal.signal(signal.SIGTERM, lambda *_: stop.__setitem__("requested", True))
        # Trial-major order: an interrupted matrix has every configuration at the same depth.
        plan = [(c, k) for k in range(1, args.trials + 1) for c in args.configs]
        todo = [(c, k) for c, k in plan if not finished(os.path.join(args.out, c, "trial_%d" % k))]
        print("run_matrix: %d runs in the matrix, %d finished, %d to run" % (len(plan), len(plan) - len(todo), len(todo)),
              flush=True)
        walls = []
        for i, (config, trial) in enumerate(todo):
            run_dir = os.path.abspath(os.path.join(args.out, config, "trial_%d" % trial))
            print("[%d/%d] %s trial %d (start_seed %d) ..." % (i + 1, len(todo), config, trial, args.seed_base + trial),
                  flush=True)
            code, wall = run_one(args, config, trial, run_dir, stop)
            if stop["requested"]:
                print("run_matrix: interrupted; finished runs are kept, run again to resume", flush=True)
                return 130
            walls.append(wall)
            left = (sum(walls) / len(walls)) * (len(todo) - i - 1)
            facts = aggregate.run_facts(run_dir) if finished(run_dir) else {}
            ent = aggregate.read_json(os.path.join(run_dir, "summary.json")).get("entropy") or {}
            print("[%d/%d] %s trial %d: exit %s in %s wall, RTF %s, collisions %s, explored %s; about %s left" % (
                i + 1, len(todo), config, trial, code, fmt_s(wall), aggregate.fmt(facts.get("real_time_factor"), 2),
                facts.get("collisions"), aggregate.fmt(100.0 * ent["fraction_of_box"], 1) + " % of the box"
                if isinstance(ent.get("fraction_of_box"), (int, float)) else "?", fmt_s(left)), flush=True)
            if code != 0 or not finished(run_dir):
                status = 1
    result_code = aggregate.main([args.out])
    return status if result_code == 0 else max(status, 1)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
