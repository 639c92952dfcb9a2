#!/usr/bin/python3
"""murmur_launch --check: a good scenario prints the launcher's effective configuration and
starts nothing; a bad key exits 4 naming the key; neither leaves its temporary folder behind.
Usage: test_launch_check.py BIN_DIR"""
import os
import subprocess
import sys
import tempfile

import yaml


def run(bin_dir, tmp, *args):
    env = dict(os.environ, TMPDIR=tmp)
    return subprocess.run([os.path.join(bin_dir, "murmur_launch"), "--check"] + list(args), capture_output=True,
                          text=True, env=env, timeout=120)


def main(bin_dir):
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        good = run(bin_dir, tmp, "--set", "launch.grace_s=12.5", "--set", "team.robots=2")
        if good.returncode != 0:
            failures.append("good scenario: exit %d: %s" % (good.returncode, good.stderr[-500:]))
        else:
            doc = yaml.safe_load(good.stdout)
            if doc["launch"]["grace_s"] != 12.5 or doc["team"]["robots"] != 2:
                failures.append("the effective configuration does not carry the overrides: %s" % doc["launch"])
        bad = run(bin_dir, tmp, "--set", "launch.grace_s=-1")
        if bad.returncode != 4 or "launch.grace_s" not in bad.stderr:
            failures.append("bad key: exit %d, stderr %r" % (bad.returncode, bad.stderr[-500:]))
        robot_bad = run(bin_dir, tmp, "--set", "planning.stall_yaw_rad=-1")  # a key only the robots read
        if robot_bad.returncode != 4 or "stall_yaw_rad" not in robot_bad.stderr:
            failures.append("robot key: exit %d, stderr %r" % (robot_bad.returncode, robot_bad.stderr[-500:]))
        left = [f for f in os.listdir(tmp) if f.startswith("murmur-check-")]
        if left:
            failures.append("temporary folders left: %s" % left)
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else "%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
