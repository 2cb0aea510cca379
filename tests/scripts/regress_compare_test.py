#!/usr/bin/python3
"""Tests of scripts/regress_compare.py: verdicts per metric and direction, the trajectory
distance, and the table."""
import os
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import regress_compare as rc  # noqa: E402


def entry(**kw):
    e = {"success": True, "outcome": "turned", "grasp_position_error_m": 0.0013,
         "grasp_orientation_error_deg": 0.3, "valve_turned_deg": 86.3, "time_to_grasp_s": 50.85,
         "rms_to_demo_mean_m": 0.012, "sim_time_s": 57.05, "vehicle_excursion_m": 0.38,
         "detection_rate": 0.99,
         "trajectory": {"t_s": [0.0, 1.0, 2.0], "p_VE_V_m": [[0.1, 0.0, -0.3],
                                                          [0.05, 0.0, -0.2], [0.0, 0.0, 0.0]]}}
    e.update(kw)
    return e


def verdicts(base, now):
    return {r.metric: r.verdict for r in rc.compare("s", base, now)}


class CompareTest(unittest.TestCase):
    def test_identical_runs_are_the_same_everywhere(self):
        self.assertEqual(set(verdicts(entry(), entry()).values()), {"same"})

    def test_a_worse_metric_beyond_its_tolerance_is_a_regression_a_better_one_is_not(self):
        v = verdicts(entry(), entry(grasp_position_error_m=0.0013 + 0.0011,
                                    time_to_grasp_s=50.85 - 3.0))
        self.assertEqual(v["grasp_position_error_m"], "REGRESSION")
        self.assertEqual(v["time_to_grasp_s"], "better")
        v = verdicts(entry(), entry(grasp_position_error_m=0.0013 + 0.0009))
        self.assertEqual(v["grasp_position_error_m"], "ok")
        # valve_turned_deg fails either way.
        self.assertEqual(verdicts(entry(), entry(valve_turned_deg=84.0))["valve_turned_deg"],
                         "REGRESSION")
        self.assertEqual(verdicts(entry(), entry(valve_turned_deg=88.0))["valve_turned_deg"],
                         "REGRESSION")

    def test_outcome_success_and_missing_values_must_match(self):
        v = verdicts(entry(), entry(success=False, outcome="timeout", time_to_grasp_s=None))
        self.assertEqual((v["outcome"], v["success"], v["time_to_grasp_s"]),
                         ("CHANGED", "CHANGED", "CHANGED"))
        rows = rc.compare("s", None, entry())
        self.assertTrue(rows[0].failed)
        self.assertEqual(rows[0].verdict, "NO BASELINE")

    def test_reported_metrics_never_fail(self):
        rows = rc.compare("s", entry(), entry(sim_time_s=70.0, vehicle_excursion_m=2.0,
                                              detection_rate=0.5))
        info = [r for r in rows if r.metric in rc.REPORTED]
        self.assertEqual([r.verdict for r in info], ["info", "info", "info"])
        self.assertFalse(any(r.failed for r in info))

    def test_trajectory_distance_is_the_rms_at_common_times(self):
        base = entry()["trajectory"]
        moved = {"t_s": [0.0, 1.0, 2.0, 3.0],
                 "p_VE_V_m": [[0.1, 0.0, -0.3], [0.05, 0.004, -0.2], [0.0, 0.0, 0.003],
                              [9.0, 9.0, 9.0]]}  # t = 3 s is not in the baseline: ignored
        self.assertAlmostEqual(rc.trajectory_rms(base, moved), ((0.004**2 + 0.003**2) / 3) ** 0.5)
        v = verdicts(entry(), entry(trajectory=moved))
        self.assertEqual(v["trajectory_rms_m"], "ok")
        far = {"t_s": base["t_s"], "p_VE_V_m": [[p[0] + 0.01, p[1], p[2]] for p in
                                                base["p_VE_V_m"]]}
        self.assertEqual(verdicts(entry(), entry(trajectory=far))["trajectory_rms_m"],
                         "REGRESSION")

    def test_the_table_lists_what_differs_with_its_tolerance(self):
        rows = rc.compare("nominal", entry(), entry(grasp_position_error_m=0.004))
        text = rc.table(rows)
        self.assertIn("scenario", text.splitlines()[0])
        line = [l for l in text.splitlines() if "grasp_position_error_m" in l][0]
        self.assertEqual(line.split(), ["nominal", "grasp_position_error_m", "0.0013", "0.004",
                                        "0.001", "REGRESSION"])
        self.assertNotIn("valve_turned_deg", text)  # same: left out
        self.assertIn("valve_turned_deg", rc.table(rows, show_all=True))

    def test_entries_are_made_from_metrics_and_the_trajectory(self):
        rows = [{"t_s": i * 0.1, "x_VE_V_m": 0.123456, "y_VE_V_m": float("nan"),
                 "z_VE_V_m": -0.5} for i in range(25)]
        e = rc.entry_from_run({"success": True, "outcome": "turned", "valve_turned_deg": 90,
                               "time_to_grasp_s": None, "extra": 1}, rows)
        self.assertEqual(e["trajectory"]["t_s"], [0.0, 1.0, 2.0])
        self.assertEqual(e["trajectory"]["p_VE_V_m"][0], [0.1235, None, -0.5])
        self.assertEqual(e["valve_turned_deg"], 90)
        self.assertIsNone(e["time_to_grasp_s"])
        self.assertNotIn("extra", e)


if __name__ == "__main__":
    unittest.main()
