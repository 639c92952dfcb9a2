#!/usr/bin/python3
"""deploy/experiments/run_matrix.py: which runs count as finished when the matrix resumes.

The launcher is replaced by a script that writes summary.json at once (as the monitor does,
also when it is interrupted) and then either exits or waits to be interrupted.
"""
import os
import stat
import sys
import tempfile
import threading
import types
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "deploy", "experiments"))
import run_matrix  # noqa: E402

FAKE_LAUNCHER = """#!/bin/sh
# takes --run-dir DIR and --log-level LEVEL from run_matrix.run_one's command line
while [ $# -gt 0 ]; do [ "$1" = "--run-dir" ] && dir="$2"; [ "$1" = "--log-level" ] && level="$2"; shift; done
mkdir -p "$dir" && echo '{}' > "$dir/summary.json" && echo "$level" > "$dir/log_level"
if [ -n "$WAIT_FOR_SIGNAL" ]; then trap 'exit 130' INT; while :; do sleep 0.05; done; fi
exit 0
"""


def args_for(root, launcher):
    return types.SimpleNamespace(launcher=launcher, scenario=os.path.join(root, "s.yaml"), domain_base=None,
                                 duration=5.0, seed_base=100, set=[], timeout_factor=0.0, log_level="debug")


class RunMatrixResume(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.launcher = os.path.join(self.root, "fake_launch")
        with open(self.launcher, "w") as f:
            f.write(FAKE_LAUNCHER)
        os.chmod(self.launcher, os.stat(self.launcher).st_mode | stat.S_IEXEC)

    def tearDown(self):
        os.environ.pop("WAIT_FOR_SIGNAL", None)
        self.tmp.cleanup()

    def test_a_run_that_ends_by_itself_is_finished(self):
        run_dir = os.path.join(self.root, "E1", "trial_1")
        code, _ = run_matrix.run_one(args_for(self.root, self.launcher), "E1", 1, run_dir, {"requested": False})
        self.assertEqual(code, 0)
        self.assertTrue(run_matrix.finished(run_dir))
        with open(os.path.join(run_dir, "log_level")) as f:
            self.assertEqual(f.read().strip(), "debug")  # --log-level reaches every process

    def test_an_interrupted_run_with_a_summary_is_not_finished(self):
        os.environ["WAIT_FOR_SIGNAL"] = "1"
        run_dir = os.path.join(self.root, "E1", "trial_1")
        stop = {"requested": False}
        timer = threading.Timer(1.0, lambda: stop.__setitem__("requested", True))
        timer.start()
        run_matrix.run_one(args_for(self.root, self.launcher), "E1", 1, run_dir, stop)
        timer.join()
        self.assertTrue(os.path.exists(os.path.join(run_dir, "summary.json")))  # what fooled the old check
        self.assertFalse(run_matrix.finished(run_dir))

    def test_a_folder_with_only_a_summary_is_run_again(self):
        run_dir = os.path.join(self.root, "E1", "trial_1")
        os.makedirs(run_dir)
        with open(os.path.join(run_dir, "summary.json"), "w") as f:
            f.write("{}")
        self.assertFalse(run_matrix.finished(run_dir))


if __name__ == "__main__":
    unittest.main()
