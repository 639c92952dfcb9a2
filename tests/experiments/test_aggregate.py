#!/usr/bin/python3
"""deploy/experiments/aggregate.py against constructed run folders with known means.

Config A: two trials whose entropy reduction is 10 t and 20 t bits (mean 15 t, standard error
5 t); config B: one trial at 5 t. Traffic: robot 1 sends 100 t and robot 2 300 t map-delta
bytes (200 B/s per robot); raw depth 1000 t per robot (1000 B/s per robot).
"""
import csv
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "deploy", "experiments"))
import aggregate  # noqa: E402

TOL = 1e-9


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def make_run(root, config, trial, slope, rtf, collisions=0, end=10, events=()):
    d = os.path.join(root, config, "trial_%d" % trial)
    os.makedirs(d)
    write_csv(os.path.join(d, "entropy.csv"), ["sim_s", "entropy_bits", "entropy_reduction_bits", "fraction"],
              [[t, 1000 - slope * t, slope * t, 0] for t in range(0, end + 1)])
    write_csv(os.path.join(d, "traffic.csv"),
              ["wall_s", "sim_s", "robot", "topic", "samples", "payload_bytes", "samples_per_s", "payload_bytes_per_s"],
              [[t, t, r, "map_delta", t, per * t, 1, per] for t in range(0, end + 1) for r, per in ((1, 100), (2, 300))])
    write_csv(os.path.join(d, "robots.csv"), ["sim_s", "robot", "raw_depth_bytes", "novel_points_bytes"],
              [[t, r, 1000 * t, 50 * t] for t in range(0, end + 1) for r in (1, 2)])
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"collisions": collisions, "wall_s": 100.0 * slope, "robots": 2, "outcome": "duration",
                   "components": {"per_robot": {"1": {"global": 10 * slope, "own": 5, "views": 3},
                                                "2": {"global": 30 * slope, "own": 5, "views": 5}}},
                   "views": {"known": 8},
                   # robot CPU seconds: slope and 3 slope (mean 2 slope); other roles do not count
                   "processes": [{"name": "world_sim", "role": "world_sim", "cpu_s": 1000.0},
                                 {"name": "robot_1", "role": "robot", "cpu_s": 1.0 * slope},
                                 {"name": "robot_2", "role": "robot", "cpu_s": 3.0 * slope},
                                 {"name": "monitor", "role": "monitor", "cpu_s": None}]}, f)
    with open(os.path.join(d, "world_sim.json"), "w") as f:
        json.dump({"real_time_factor": rtf, "collisions": collisions, "simulated_s": float(end),
                   "events": [{"event": "collision", "robot": r, "time_s": t, "position": p} for r, t, p in events]}, f)


class AggregateTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        root = cls.tmp.name
        with open(os.path.join(root, "experiment.json"), "w") as f:
            json.dump({"configs": ["A", "B", "C"], "robots": 2, "duration_s": 10}, f)
        make_run(root, "A", 1, 10, 0.5)
        make_run(root, "A", 2, 20, 0.7, collisions=1)
        make_run(root, "B", 1, 5, 0.9)
        # C ends at 5 s (its robots were done), the grid runs to 10 s: rates count its 5 s only.
        make_run(root, "C", 1, 30, 0.8, collisions=3, end=5,
                 events=((2, 3.0, [1.0, 0.0, 1.0]), (2, 4.0, [1.2, 0.1, 1.0]), (1, 4.5, [5.0, 5.0, 1.0])))
        os.makedirs(os.path.join(root, "B", "trial_2"))  # unfinished: no summary.json, ignored
        make_run(root, "B", 3, 1000, 0.1, collisions=50, end=2)  # interrupted: ignored
        with open(os.path.join(root, "B", "trial_3", "summary.json")) as f:
            interrupted = json.load(f)
        interrupted["outcome"] = "interrupted"
        with open(os.path.join(root, "B", "trial_3", "summary.json"), "w") as f:
            json.dump(interrupted, f)
        for name in ("trial_1.command", "trial_1.launch.log"):  # the runner's files beside the runs
            open(os.path.join(root, "A", name), "w").close()
        cls.result = aggregate.aggregate(root)

    def test_mean_and_standard_error_of_the_entropy_curves(self):
        e = self.result["entropy"]
        self.assertEqual(e["A"]["trials"], 2)
        self.assertEqual(e["B"]["trials"], 1)
        for k, t in enumerate(self.result["grid_s"]):
            self.assertAlmostEqual(e["A"]["mean"][k], 15 * t, delta=TOL)
            self.assertAlmostEqual(e["A"]["se"][k], 5 * t, delta=TOL)
            self.assertAlmostEqual(e["B"]["mean"][k], 5 * t, delta=TOL)
            self.assertAlmostEqual(e["B"]["se"][k], 0.0, delta=TOL)

    def test_table_one_times_and_final_percentages(self):
        self.assertAlmostEqual(self.result["reference_reduction_bits"], 150.0, delta=TOL)
        a = self.result["table_one"]["A"]
        b = self.result["table_one"]["B"]
        for level, t in (("0.1", 1.0), ("0.3", 3.0), ("0.6", 6.0), ("0.9", 9.0)):
            self.assertAlmostEqual(a["levels"][level], t, delta=1e-6)
        self.assertAlmostEqual(b["levels"]["0.1"], 3.0, delta=1e-6)
        self.assertAlmostEqual(b["levels"]["0.3"], 9.0, delta=1e-6)
        self.assertIsNone(b["levels"]["0.6"])
        self.assertAlmostEqual(b["final_percent"], 100.0 / 3.0, delta=1e-6)
        self.assertAlmostEqual(a["final_percent"], 100.0, delta=1e-6)

    def test_traffic_per_robot(self):
        m = self.result["traffic"]["A"]["mean_bytes_per_s_per_robot"]
        self.assertAlmostEqual(m["map_delta"], 200.0, delta=1e-6)
        self.assertAlmostEqual(m["raw_depth_bytes"], 1000.0, delta=1e-6)
        self.assertAlmostEqual(m["novel_points_bytes"], 50.0, delta=1e-6)
        self.assertAlmostEqual(m["point_delta"], 0.0, delta=1e-6)
        rates = self.result["traffic"]["A"]["rate_per_robot"]["map_delta"]
        for v in rates[5:]:  # after the first 5 s window the windowed rate is exact
            self.assertAlmostEqual(v, 200.0, delta=1e-6)

    def test_a_run_that_ended_early_is_rated_over_its_own_length(self):
        t = self.result["traffic"]["C"]
        self.assertAlmostEqual(t["mean_bytes_per_s_per_robot"]["map_delta"], 200.0, delta=1e-6)
        self.assertAlmostEqual(t["mean_bytes_per_s_per_robot"]["raw_depth_bytes"], 1000.0, delta=1e-6)
        self.assertAlmostEqual(t["bytes_per_robot"]["map_delta"], 1000.0, delta=1e-6)  # 200 B/s x 5 s
        self.assertAlmostEqual(self.result["traffic"]["A"]["bytes_per_robot"]["map_delta"], 2000.0, delta=1e-6)
        self.assertAlmostEqual(self.result["runs"]["C"]["end_s"]["mean"], 5.0, delta=1e-9)
        # Its curve is held at the last value after its end: 150 bits from 5 s on.
        self.assertAlmostEqual(self.result["entropy"]["C"]["mean"][-1], 150.0, delta=TOL)

    def test_collisions_are_grouped_per_robot_and_spot(self):
        spots = self.result["runs"]["C"]["collision_spots"]["trial_1"]
        self.assertEqual(len(spots), 2)
        self.assertEqual((spots[0]["robot"], spots[0]["count"], spots[0]["first_s"], spots[0]["last_s"]), (2, 2, 3.0, 4.0))
        self.assertEqual((spots[1]["robot"], spots[1]["count"]), (1, 1))
        self.assertIn("| C | trial_1 | 2 | 2 | 3.0 | 4.0 | (1.00, 0.00, 1.00) |", aggregate.markdown(self.result))

    def test_a_spot_sums_its_contacts_ticks(self):
        spots = aggregate.collision_spots([(1, 1.0, [0.0, 0.0, 1.0], 5, 0.301), (1, 2.0, [0.1, 0.0, 1.0], 7, 0.304),
                                           (2, 2.5, [0.0, 0.0, 1.0], 3, 0.302)])
        self.assertEqual([(g["robot"], g["count"], g["ticks"]) for g in spots], [(1, 2, 12), (2, 1, 3)])
        self.assertIsNone(aggregate.collision_spots([(1, 1.0, [0.0, 0.0, 1.0], None, None)])[0]["ticks"])

    def test_run_table(self):
        a = self.result["runs"]["A"]
        self.assertEqual(a["trials"], 2)
        self.assertEqual(a["collisions_total"], 1)
        self.assertAlmostEqual(a["real_time_factor"]["mean"], 0.6, delta=1e-9)
        self.assertAlmostEqual(a["real_time_factor"]["se"], 0.1, delta=1e-9)
        self.assertAlmostEqual(a["wall_s"]["mean"], 1500.0, delta=1e-9)
        self.assertAlmostEqual(a["components_per_robot"]["mean"], 300.0, delta=1e-9)
        self.assertEqual(self.result["runs"]["B"]["trials"], 1)
        # Robot CPU per simulated second: 2 slope / 10 s = 2 and 4 (mean 3); C: 60 / its own 5 s.
        self.assertAlmostEqual(a["robot_cpu_s_per_sim_s"]["mean"], 3.0, delta=1e-9)
        self.assertAlmostEqual(self.result["runs"]["C"]["robot_cpu_s_per_sim_s"]["mean"], 12.0, delta=1e-9)
        self.assertIsNone(aggregate.robot_cpu_per_sim_s({"processes": [{"role": "robot", "cpu_s": None}]}, 10.0))

    def test_an_interrupted_run_counts_only_when_asked(self):
        self.assertEqual(self.result["entropy"]["B"]["trials"], 1)
        with_it = aggregate.aggregate(self.tmp.name, include_interrupted=True)
        self.assertEqual(with_it["entropy"]["B"]["trials"], 2)
        self.assertEqual(with_it["runs"]["B"]["collisions_total"], 50)

    def test_a_subset_of_trials(self):
        only_first = aggregate.aggregate(self.tmp.name, only={1})
        self.assertEqual(only_first["entropy"]["A"]["trials"], 1)
        self.assertAlmostEqual(only_first["entropy"]["A"]["mean"][-1], 100.0, delta=TOL)  # 10 t at t = 10

    def test_time_to_level_interpolates(self):
        grid = [0.0, 1.0, 2.0]
        self.assertAlmostEqual(aggregate.time_to_level(grid, [0.0, 10.0, 30.0], 20.0), 1.5)
        self.assertEqual(aggregate.time_to_level(grid, [5.0, 10.0, 30.0], 1.0), 0.0)
        self.assertIsNone(aggregate.time_to_level(grid, [0.0, 1.0, 2.0], 3.0))

    def test_hold_resample_keeps_the_last_value(self):
        self.assertEqual(aggregate.hold_resample([0.5, 2.0], [1.0, 3.0], [0.0, 1.0, 2.0, 3.0]), [0.0, 1.0, 3.0, 3.0])

    def test_markdown_and_files(self):
        md = aggregate.markdown(self.result)
        self.assertIn("| A | 2 | 1.0 s | 3.0 s | 6.0 s | 9.0 s | 100.0 % |", md)
        self.assertIn("(33.3 %)", md)
        self.assertEqual(aggregate.main([self.tmp.name]), 0)
        self.assertTrue(os.path.exists(os.path.join(self.tmp.name, "results.json")))
        self.assertTrue(os.path.exists(os.path.join(self.tmp.name, "results.md")))


if __name__ == "__main__":
    unittest.main()
