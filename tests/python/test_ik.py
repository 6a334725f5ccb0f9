"""model.ik and model.reach (issue 15): the Panda's analytic IK and the
reachability report from Python, checked against the model's own forward
kinematics, the joint limits, and `vsnet reach --json` for the same pose.

    PYTHONPATH=build/python /usr/bin/python3 -m unittest discover -s tests/python -p 'test_ik.py' -v
"""
import json
import os
import subprocess
import unittest

import numpy as np

import vsnet

SOURCE = os.environ.get("VSNET_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("VSNET_BINARY_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(vsnet.__file__), "..", ".."))
BOX = os.path.join(SOURCE, "assets", "scenarios", "whole_arm", "box_reach.yaml")
SHELF = os.path.join(SOURCE, "assets", "scenarios", "whole_arm", "shelf_middle.yaml")


class ModelIk(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim = vsnet.Simulation(BOX)
        cls.model = cls.sim.model
        cls.goal = [0.54, 0.0, 0.28, 3.14159265, 0.0, 0.0]  # the scenario's task goal, as written

    def test_every_solution_reaches_the_pose_within_the_limits(self):
        m = self.model
        qs = m.ik(self.goal)
        self.assertEqual(qs.ndim, 2)
        self.assertEqual(qs.shape[1], 7)
        self.assertGreater(len(qs), 4)
        target = m.fk(qs[0])  # a 4x4 pose gives the same solutions as its 6-vector
        np.testing.assert_allclose(m.ik(target), qs, atol=1e-9)
        for q in qs:
            pose = m.fk(q)
            np.testing.assert_allclose(pose[:3, 3], self.goal[:3], atol=1e-6)
            np.testing.assert_allclose(pose[:3, :3], target[:3, :3], atol=1e-6)
            self.assertTrue((q >= m.limits.lower + 0.02 - 1e-12).all() and (q <= m.limits.upper - 0.02 + 1e-12).all())
        # the redundancy: more q7 samples, more (distinct) solutions
        self.assertGreater(len(m.ik(self.goal, q7_samples=64)), len(qs))
        self.assertEqual(len(np.unique(np.round(qs, 9), axis=0)), len(qs), "no solution twice")

    def test_margin_keeps_the_free_ones_as_reach_says(self):
        m = self.model
        every, free = m.ik(self.goal), m.ik(self.goal, margin=0.03)
        self.assertLess(len(free), len(every))
        report = m.reach(self.goal, margin=0.03)
        self.assertEqual(report["free_count"], len(free))
        listed = np.array([s["q"] for s in report["solutions"] if s["free"]])
        np.testing.assert_allclose(np.sort(listed, axis=0), np.sort(free, axis=0), atol=0)
        for s in report["solutions"]:
            self.assertEqual(s["free"], s["clearance_m"] >= 0.03 - 1e-9, s)
        self.assertTrue(report["verdict"].startswith("reachable: "), report["verdict"])

    def test_reach_matches_the_command(self):
        report = self.model.reach(self.goal)
        out = subprocess.run([os.path.join(BINARY, "vsnet"), "reach", BOX, "--json"], capture_output=True,
                             text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        cli = json.loads(out.stdout)[0]
        self.assertEqual(cli["free_count"], report["free_count"])
        self.assertEqual(cli["verdict"], report["verdict"])
        np.testing.assert_allclose([s["q"] for s in cli["solutions"]], [s["q"] for s in report["solutions"]],
                                   atol=1e-12)

    def test_blocked_and_unreachable_poses_and_bad_input(self):
        shelf = vsnet.Simulation(SHELF).model
        blocked = shelf.reach([0.72, 0.05, 0.52, 0.0, np.pi / 2, 0.0])
        self.assertTrue(blocked["reachable"])
        self.assertFalse(blocked["collision_free"])
        self.assertIn("/ board_2", blocked["verdict"])
        self.assertEqual(len(shelf.ik([0.72, 0.05, 0.52, 0.0, np.pi / 2, 0.0], margin=0.0)), 0)
        self.assertEqual(self.model.ik([1.5, 0.0, 0.5, np.pi, 0.0, 0.0]).shape, (0, 7))
        self.assertFalse(self.model.reach([1.5, 0.0, 0.5, np.pi, 0.0, 0.0])["reachable"])
        for bad in ([0.5, 0.0, 0.4], np.eye(3), [0.5, 0.0, float("nan"), 0.0, 0.0, 0.0]):
            with self.assertRaises(ValueError):
                self.model.ik(bad)
        skew = np.eye(4)
        skew[0, 1] = 0.5
        with self.assertRaises(ValueError):
            self.model.ik(skew)
        with self.assertRaises(ValueError):
            self.model.ik(self.goal, margin=-1.0)
        with self.assertRaises(ValueError):
            self.model.ik(self.goal, q7_samples=0)


if __name__ == "__main__":
    unittest.main()
