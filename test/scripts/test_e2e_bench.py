#!/usr/bin/env python3
"""scripts/lib/e2e_bench.py without running the pipeline: a seed's variations stay within the
issue's bounds and repeat with the seed; a run's outcome is read from what mc_tool go and
mc_report print, and every failure keeps its reason."""
import os
import sys
import tempfile
import unittest

import yaml

ROOT = os.path.abspath(os.environ.get("MC_ROOT", os.path.join(os.path.dirname(__file__), "..", "..")))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import e2e_bench  # noqa: E402

SCENE = yaml.safe_load(open(os.path.join(ROOT, "config/scenes/stairs_building_approach.yaml")))


class Seeds(unittest.TestCase):
    def configs(self, seed):
        work = tempfile.mkdtemp()
        sim, camera, start = e2e_bench.seeded_configs(ROOT, seed, work)
        return yaml.safe_load(open(sim)), yaml.safe_load(open(camera)), yaml.safe_load(open(os.path.join(work, "scene.yaml")))

    def test_variations_stay_within_the_bounds_and_repeat(self):
        sim, camera, scene = self.configs(3)
        self.assertEqual(scene["name"], SCENE["name"], "the task file of the goal is found by the scene's name")
        for k in (0, 1):
            self.assertLessEqual(abs(scene["robot"]["base_position"][k] - SCENE["robot"]["base_position"][k]), 0.05)
        for mine, true in zip(scene["shapes"], SCENE["shapes"]):
            self.assertGreaterEqual(mine["friction"], 0.9 * true["friction"] - 1e-4)
            self.assertLessEqual(mine["friction"], 1.1 * true["friction"] + 1e-4)
        self.assertEqual(camera["sensor"]["seed"], 3)
        self.assertTrue(os.path.isabs(sim["scene"]) and os.path.exists(sim["scene"]))
        self.assertTrue(os.path.exists(sim["urdf"]), sim["urdf"])
        again = self.configs(3)[2]
        self.assertEqual(again, scene)
        self.assertNotEqual(self.configs(4)[2]["robot"]["base_position"], scene["robot"]["base_position"])


class Outcome(unittest.TestCase):
    REACHED = ("go: reached after 4 segments, 9 steps, 412.5 s of state time; 0.040 m from the goal; first lift "
               "9.61 s after the goal; last footstep plan 0.100 s, last contact plan 3.20 s\n")
    SUMMARY = ("400.0 s recorded; contacts: l_sole: slid at most 1.2 mm, cone use at most 0.30; r_sole: slid at most "
               "{slide} mm, cone use at most 0.40; map: 7 surfaces, edge error p95 11.4 mm, median 1.4 mm over 238 "
               "boundary points on edges; on the surfaces stepped on: p95 {edge} mm over 120 points; {fell}controller: "
               "done\n")

    def test_a_reached_goal_without_slides_or_falls_succeeds(self):
        r = e2e_bench.outcome(self.REACHED, self.SUMMARY.format(slide="3.5", edge="8.2", fell=""))
        self.assertTrue(r["ok"], r["why"])
        self.assertEqual((r["total_time"], r["first_lift"], r["max_slide_mm"], r["edge_p95_mm"]), (412.5, 9.61, 3.5, 8.2))

    def test_every_failure_keeps_its_reason(self):
        r = e2e_bench.outcome(self.REACHED, self.SUMMARY.format(slide="12.0", edge="nan", fell="the robot fell; "))
        self.assertFalse(r["ok"])
        self.assertIn("slid 12.0 mm", r["why"])
        self.assertIn("fell", r["why"])
        self.assertIsNone(r["edge_p95_mm"])
        failed = ("mission: failed: contact_planner: transition 1 [L1] -> [L1,R2] failed; the robot holds its stance\n"
                  "go: failed after 2 segments, 2 steps, 150.0 s of state time; 1.848 m from the goal; first lift "
                  "-1.00 s after the goal; last footstep plan 0.125 s, last contact plan 18.99 s\n")
        r = e2e_bench.outcome(failed, self.SUMMARY.format(slide="0.5", edge="4.0", fell=""))
        self.assertFalse(r["ok"])
        self.assertIn("transition 1 [L1] -> [L1,R2] failed", r["why"])
        self.assertIsNone(r["first_lift"])
        self.assertEqual(e2e_bench.outcome("", "", "see demo.txt")["why"], "mission: no outcome (see demo.txt)")


if __name__ == "__main__":
    unittest.main()
