#!/usr/bin/python3
"""deploy/experiments/worlds_table.py against constructed run folders with known coverage.

Office trial 1 covers 0.1 of the reachable volume per 100 s (0.9 at 900 s: meets the bar),
trial 2 half as fast and with one collision (fails it).
"""
import csv
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "deploy", "experiments"))
import worlds_table  # noqa: E402


def make_trial(root, trial, rate_per_s, collisions):
    d = os.path.join(root, "office", "E1", "trial_%d" % trial)
    os.makedirs(d)
    with open(os.path.join(d, "coverage.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "reachable_m3", "observed_m3", "reachable_fraction"])
        for t in range(0, 901, 5):
            w.writerow([t, 1000.0, 1000.0 * rate_per_s * t, rate_per_s * t])
    final = rate_per_s * 900
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"outcome": "duration", "collisions": collisions,
                   "collision_events": [{"robot": 2, "time_s": 60.0, "position": [1, 2, 3], "nearest_triangle_m": 0.3}] * collisions,
                   "coverage": {"reachable_m3": 1000.0, "observed_m3": 1000.0 * final, "reachable_fraction": final,
                                "time_to_reachable_fraction_s": {"0.5": 0.5 / rate_per_s, "0.9": 0.9 / rate_per_s if final >= 0.9 else None}},
                   "entropy": {"time_to_fraction_s": {"0.9": 100.0}}, "monitor": {"exploration": {"duration_s": 900.0}}}, f)


class WorldsTable(unittest.TestCase):
    def test_collected_trials_make_the_table_and_the_bar_is_judged_with_collisions(self):
        with tempfile.TemporaryDirectory() as tmp:
            exp, data = os.path.join(tmp, "exp"), os.path.join(tmp, "data")
            make_trial(exp, 1, 0.001, 0)
            make_trial(exp, 2, 0.0005, 1)
            doc = os.path.join(tmp, "results.md")
            with open(doc, "w") as f:
                f.write("# Results\n\nbefore\n\n%s\nold\n%s\n\nafter\n" % (worlds_table.BEGIN, worlds_table.END))
            worlds_table.main(["--data", data, "--collect", exp, "--doc", doc])
            stored = json.load(open(os.path.join(data, "office.json")))
            self.assertEqual([t["start_seed"] for t in stored["trials"]], [101, 102])
            self.assertAlmostEqual(worlds_table.fraction_at(stored["trials"][0]["curve"], 900.0), 0.9, places=6)
            self.assertAlmostEqual(worlds_table.fraction_at(stored["trials"][1]["curve"], 455.0), 0.225, places=6)  # held at 450 s
            text = open(doc).read()
            self.assertIn("before", text)
            self.assertIn("after", text)
            self.assertNotIn("old", text)
            self.assertIn("| office | 101 | 0.90 | 500 s | 900 s | 0.90 | 0 | duration |", text)
            self.assertIn("| office | 102 | 0.45 | 1000 s | - | 0.45 | 1 | duration |", text)
            self.assertIn("| office | median | 0.68 | 750 s | 900 s | 0.68 | 1 | 1 of 2 meet the bar |", text)
            # The tables regenerate from the data alone.
            again = worlds_table.markdown(data)
            self.assertIn(again.strip(), text)

    def test_medians_and_missing_values(self):
        self.assertEqual(worlds_table.median([3, None, 1, 2]), 2)
        self.assertEqual(worlds_table.median([1, 2]), 1.5)
        self.assertIsNone(worlds_table.median([None]))
        self.assertEqual(worlds_table.fmt(None), "-")


if __name__ == "__main__":
    unittest.main()
