#!/usr/bin/python3
"""deploy/experiments/ab_table.py against constructed run folders with known coverage.

Run "a" covers 0.1 of the reachable volume per 100 s, run "b" twice as fast (0.9 at 450 s);
the table must read their fractions at the listed times, their times to 90 % and collisions,
and rewrite only its own section of a document.
"""
import csv
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "deploy", "experiments"))
import ab_table  # noqa: E402


def make_run(root, rel, rate_per_s, collisions):
    d = os.path.join(root, rel)
    os.makedirs(d)
    with open(os.path.join(d, "coverage.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "reachable_m3", "observed_m3", "reachable_fraction"])
        for t in range(0, 901, 5):
            v = min(1.0, rate_per_s * t)
            w.writerow([t, 1000.0, 1000.0 * v, v])
    t90 = 0.9 / rate_per_s
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"outcome": "duration", "collisions": collisions, "build": {"commit": "abc"},
                   "coverage": {"reachable_fraction": min(1.0, rate_per_s * 900),
                                "time_to_reachable_fraction_s": {"0.9": t90} if t90 <= 900 else {}}}, f)


class AbTable(unittest.TestCase):
    def test_table_reads_each_pair_and_rewrites_only_its_section(self):
        with tempfile.TemporaryDirectory() as tmp:
            runs, data = os.path.join(tmp, "runs"), os.path.join(tmp, "data")
            os.makedirs(data)
            make_run(runs, "a/E1/trial_1", 0.001, 0)
            make_run(runs, "b/E1/trial_1", 0.002, 1)
            spec = {"name": "t_ab", "a_label": "off", "b_label": "on", "times_s": [300, 900],
                    "pairs": [{"world": "office", "start_seed": 101, "common": "-",
                               "a": "a/E1/trial_1", "b": "b/E1/trial_1"}]}
            with open(os.path.join(data, "pairs.json"), "w") as f:
                json.dump(spec, f)
            doc = os.path.join(tmp, "doc.md")
            with open(doc, "w") as f:
                f.write("before\n<!-- BEGIN t_ab -->\nold\n<!-- END t_ab -->\nafter\n")
            self.assertEqual(ab_table.main(["--data", data, "--collect", runs, "--doc", doc]), 0)
            with open(doc) as f:
                text = f.read()
            self.assertTrue(text.startswith("before\n<!-- BEGIN t_ab -->"))
            self.assertTrue(text.endswith("<!-- END t_ab -->\nafter\n"))
            self.assertNotIn("old", text)
            row = [l for l in text.splitlines() if l.startswith("| office")][0]
            cells = [c.strip() for c in row.strip("|").split("|")]
            # a: 0.30 at 300 s, 0.90 at 900 s, 900 s to 90 %; b: 0.60, 1.00, 450 s; collisions 0 / 1
            self.assertEqual(cells, ["office", "101", "-", "0.30", "0.90", "900 s", "0.60", "1.00", "450 s", "0 / 1"])
            # From the committed data alone, the same table.
            self.assertEqual(ab_table.main(["--data", data, "--doc", doc]), 0)
            with open(doc) as f:
                self.assertEqual(f.read(), text)

    def test_a_missing_run_folder_is_an_error_naming_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "data")
            os.makedirs(data)
            with open(os.path.join(data, "pairs.json"), "w") as f:
                json.dump({"name": "x", "a_label": "a", "b_label": "b", "times_s": [10],
                           "pairs": [{"world": "w", "start_seed": 1, "a": "nope", "b": "nope"}]}, f)
            with self.assertRaises(SystemExit) as e:
                ab_table.main(["--data", data, "--collect", tmp])
            self.assertIn("nope", str(e.exception))


if __name__ == "__main__":
    unittest.main()
