"""vsnet.shape_command and vsnet.joint_boxes: the engine's limit shaping for
controllers written in Python (engine/python/py_limit_shaping.cpp).

Oracles: the C++ dls plugin (the same law shaped in C++ must give the same
commands), the engine's limit monitor (a run with no limit_violation), and a
brute-force integration of random commands through the shaping, checked
against every limit at every tick.
"""
import os
import types
import unittest

import numpy as np

import vsnet

SOURCE = os.environ.get("VSNET_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT = os.path.join(SOURCE, "assets", "scenarios", "default.yaml")


def least_squares(state, reference, lam=0.05):
    J = state.J
    twist = np.concatenate((reference.v_ref, reference.w_ref))
    return J.T @ np.linalg.solve(J @ J.T + lam ** 2 * np.eye(6), twist)


class ReadmeDls(vsnet.Controller):
    """The README's Python controller, as written there."""

    def update(self, state, reference):
        return vsnet.shape_command(least_squares(state, reference), state)


def panda_limits():
    return vsnet.Simulation(vsnet.Scenario.load(DEFAULT)).model.limits


def hand_made_state(q, prev, prevprev, dt, limits):
    return types.SimpleNamespace(q=np.asarray(q, float), dq_cmd_prev=np.asarray(prev, float),
                                 dq_cmd_prevprev=np.asarray(prevprev, float), dt=dt, limits=limits)


class ShapedPythonController(unittest.TestCase):
    def test_unshaped_least_squares_breaks_the_acceleration_limit_at_the_start(self):
        # why the helper exists: the raw command jumps from rest
        result, _ = vsnet.run(vsnet.Scenario.load(DEFAULT), controller=lambda s, r: least_squares(s, r), trace=False)
        self.assertEqual(result["status"], "limit_violation")
        self.assertIn("acceleration", result["message"])

    def test_the_readme_controller_reaches_the_goal_within_every_limit(self):
        result, trace = vsnet.run(vsnet.Scenario.load(DEFAULT), controller=ReadmeDls())
        self.assertEqual(result["status"], "reached", result["message"])
        self.assertEqual(sum(result["limit_violations"].values()), 0)
        self.assertEqual(result["plugins"]["controller"]["name"], "python:ReadmeDls")
        self.assertGreater(trace.ticks, 1000)

    def test_shaped_least_squares_gives_the_cpp_dls_commands(self):
        cpp, cpp_trace = vsnet.run(vsnet.Scenario.load(DEFAULT, set={"pipeline.controller.plugin": "dls"}))
        py, py_trace = vsnet.run(vsnet.Scenario.load(DEFAULT), controller=ReadmeDls())
        self.assertEqual(py["status"], cpp["status"])
        self.assertEqual(py_trace.ticks, cpp_trace.ticks)
        # the solve differs (NumPy against Eigen's LDLT) by rounding only
        np.testing.assert_allclose(py_trace.cmd_dq, cpp_trace.cmd_dq, rtol=0, atol=1e-12)
        self.assertAlmostEqual(py["time_to_goal_s"], cpp["time_to_goal_s"], places=9)

    def test_shaping_works_on_the_engine_state_and_its_parameters_are_the_plugins(self):
        seen = {}

        def controller(state, reference):
            dq = least_squares(state, reference)
            boxes = vsnet.joint_boxes(state, margin=0.5, position_margin=0.01)
            shaped = vsnet.shape_command(dq, state, margin=0.5, position_margin=0.01, keep_direction=False)
            seen.setdefault("first", (boxes, shaped, dq))
            return shaped

        result, _ = vsnet.run(vsnet.Scenario.load(DEFAULT, set={"task.timeout": 0.05}), controller=controller,
                              trace=False)
        self.assertNotEqual(result["status"], "limit_violation")
        boxes, shaped, dq = seen["first"]
        lim = panda_limits()
        # from rest at dt = 1 ms: half the acceleration step (a dt) or of the
        # jerk step (j dt^2), whichever is smaller, either side of 0
        step = 0.5 * np.minimum(lim.acceleration * 1e-3, lim.jerk * 1e-6)
        np.testing.assert_allclose(boxes["hi"], step, rtol=1e-12)
        np.testing.assert_allclose(boxes["lo"], -step, rtol=1e-12)
        np.testing.assert_array_equal(shaped, np.clip(dq, boxes["lo"], boxes["hi"]))
        for key in ("braking_up", "braking_down", "reserve_used", "jerk_conflict"):
            self.assertEqual(boxes[key].dtype, np.bool_)
            self.assertEqual(boxes[key].shape, (7,))


class ShapingKeepsEveryLimit(unittest.TestCase):
    """Random raw commands, shaped and integrated tick by tick: every limit holds."""

    def test_random_commands_never_break_a_limit(self):
        lim = panda_limits()
        dt, ticks, position_margin = 1e-3, 3000, 0.005
        rng = np.random.default_rng(18)
        for trial in range(12):
            keep = bool(trial % 2)
            # start at rest somewhere inside the limits, near one of them for some trials
            span = lim.upper - lim.lower
            q = lim.lower + position_margin + (0.02 if trial % 3 == 0 else rng.uniform(0.1, 0.9)) * span
            prev = np.zeros(7)
            prevprev = np.zeros(7)
            # a raw command that pushes hard and changes direction now and then
            raw = rng.uniform(-5, 5, 7)
            for k in range(ticks):
                if k % 400 == 0:
                    raw = rng.uniform(-5, 5, 7) * (10 if trial % 4 == 1 else 1)
                state = hand_made_state(q, prev, prevprev, dt, lim)
                x = vsnet.shape_command(raw, state, keep_direction=keep)
                boxes = vsnet.joint_boxes(state)
                tol = 1e-9
                where = f"trial {trial} tick {k}"
                self.assertTrue(np.all(np.abs(x) <= lim.velocity + tol), where)
                self.assertTrue(np.all(np.abs(x - prev) / dt <= lim.acceleration + tol), where)
                conflict = boxes["jerk_conflict"]
                jerk = np.abs(x - 2 * prev + prevprev) / dt ** 2
                self.assertTrue(np.all(jerk[~conflict] <= lim.jerk[~conflict] * (1 + 1e-9) + tol), where)
                q = q + x * dt
                self.assertTrue(np.all(q <= lim.upper + tol) and np.all(q >= lim.lower - tol), where)
                prevprev, prev = prev, x

    def test_a_command_inside_the_box_is_left_alone(self):
        lim = panda_limits()
        q = 0.5 * (lim.lower + lim.upper)
        prev = 0.1 * lim.velocity
        state = hand_made_state(q, prev, prev, 1e-3, lim)
        np.testing.assert_array_equal(vsnet.shape_command(prev, state), prev)


class BadArguments(unittest.TestCase):
    def setUp(self):
        lim = panda_limits()
        self.state = hand_made_state(np.zeros(7), np.zeros(7), np.zeros(7), 1e-3, lim)

    def test_messages(self):
        with self.assertRaisesRegex(ValueError, r"dq: expected 7 entries \(one per joint\), got 6"):
            vsnet.shape_command(np.zeros(6), self.state)
        with self.assertRaisesRegex(ValueError, "dq: the command is not finite"):
            vsnet.shape_command(np.full(7, np.nan), self.state)
        with self.assertRaisesRegex(ValueError, r"margin: expected a fraction of the limits in \[0.01, 1\]"):
            vsnet.shape_command(np.zeros(7), self.state, margin=1.5)
        with self.assertRaisesRegex(ValueError, "position_margin: expected a distance >= 0 rad"):
            vsnet.joint_boxes(self.state, position_margin=-1)
        with self.assertRaisesRegex(TypeError, "state has no attribute 'dt'"):
            vsnet.joint_boxes(types.SimpleNamespace(q=np.zeros(7), dq_cmd_prev=np.zeros(7),
                                                    dq_cmd_prevprev=np.zeros(7)))
        self.state.dq_cmd_prev = np.zeros(3)
        with self.assertRaisesRegex(ValueError, r"state.dq_cmd_prev: expected 7 entries"):
            vsnet.joint_boxes(self.state)


if __name__ == "__main__":
    unittest.main()
