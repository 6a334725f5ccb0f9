"""Tests of the vsnet Python module: parity with the CLI, the API, Python stages.

Plain unittest (runs under pytest too). ctest runs it as `python_module` with
PYTHONPATH=build/python; by hand:
    PYTHONPATH=build/python /usr/bin/python3 -m unittest discover -s tests/python -v
"""
import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import vsnet

SOURCE = os.environ.get("VSNET_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("VSNET_BINARY_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(vsnet.__file__), "..", ".."))
VSNET = os.path.join(BINARY, "vsnet")
DEFAULT = os.path.join(SOURCE, "assets", "scenarios", "default.yaml")
THESIS = os.path.join(SOURCE, "assets", "scenarios", "thesis", "5_1_1_no_obstacles.yaml")
EXAMPLES = os.path.join(SOURCE, "scripts", "examples")


def cli(*args):
    return subprocess.run([VSNET, *args], capture_output=True, text=True, timeout=300)


def without_timing(result):
    return {k: v for k, v in result.items() if k != "timing"}


def load_example(name):
    spec = importlib.util.spec_from_file_location(name.replace(".py", ""), os.path.join(EXAMPLES, name))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read(path):
    with open(path) as f:
        return f.read()


def write(folder, name, text):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path


class Tmp(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()


class CliParity(Tmp):
    """A script that loads a scenario and runs it gives the CLI's result.json."""

    def cli_run(self, *args):
        out = os.path.join(self.tmp, "cli")
        p = cli("run", DEFAULT, "--out", out, *args)
        self.assertIn(p.returncode, (0, 1), p.stderr)
        with open(os.path.join(out, "result.json")) as f:
            return json.load(f), vsnet.read_trace(os.path.join(out, "trace.csv")), out

    def test_result_matches_cli(self):
        expected, _, _ = self.cli_run()
        result, _ = vsnet.run(vsnet.Scenario.load(DEFAULT))
        self.assertEqual(without_timing(result), without_timing(expected))
        self.assertEqual(result["status"], "reached")
        self.assertEqual(set(result["timing"]), set(expected["timing"]))

    def test_trace_matches_cli_except_controller_time(self):
        _, expected, _ = self.cli_run()
        _, trace = vsnet.run(vsnet.Scenario.load(DEFAULT))
        self.assertEqual(trace.columns, expected.columns)
        self.assertEqual(trace.data.shape, expected.data.shape)
        timed = trace.columns.index("controller_us")
        keep = [i for i in range(len(trace.columns)) if i != timed]
        # trace.csv holds shortest round-trip text: equality is exact
        np.testing.assert_array_equal(trace.data[:, keep], expected.data[:, keep])
        self.assertTrue((trace.controller_us > 0).all())  # measured per tick, as in trace.csv
        self.assertEqual(trace.q.shape, (trace.ticks, 7))
        self.assertEqual(trace.tool_quaternion.shape, (trace.ticks, 4))

    def test_out_dir_writes_what_the_cli_writes(self):
        expected, expected_trace, cli_out = self.cli_run()
        out = os.path.join(self.tmp, "py")
        result, _ = vsnet.run(vsnet.Scenario.load(DEFAULT), out=out)
        with open(os.path.join(out, "result.json")) as f:
            self.assertEqual(without_timing(json.load(f)), without_timing(expected))
        self.assertEqual(without_timing(result), without_timing(expected))
        for name in ("effective_scenario.yaml", "path.csv", "curve.csv"):
            if os.path.exists(os.path.join(cli_out, name)):
                with open(os.path.join(out, name)) as a, open(os.path.join(cli_out, name)) as b:
                    self.assertEqual(a.read(), b.read(), name)
        written = vsnet.read_trace(os.path.join(out, "trace.csv"))
        np.testing.assert_array_equal(written.q, expected_trace.q)

    def test_set_matches_cli_set(self):
        expected, _, _ = self.cli_run("--set", "pipeline.controller.params.lambda=0.1", "--set", "task.timeout=3")
        s = vsnet.Scenario.load(DEFAULT, set={"pipeline.controller.params.lambda": 0.1, "task.timeout": 3})
        result, _ = vsnet.run(s, trace=False)
        self.assertEqual(without_timing(result), without_timing(expected))
        s2 = vsnet.Scenario.load(DEFAULT, set=["pipeline.controller.params.lambda=0.1", "task.timeout=3"])
        self.assertEqual(s2.to_yaml(), s.to_yaml())

    def test_plugins_match_cli(self):
        p = cli("plugins", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(vsnet.plugins(), json.loads(p.stdout))
        names = {(x["kind"], x["name"]) for x in vsnet.plugins()["plugins"]}
        self.assertIn(("controller", "dls"), names)

    def test_bad_input_raises_the_cli_message(self):
        # the default scenario with its controller stage made dls, to break
        good = read(DEFAULT).replace("controller: {plugin: qp_soft}", "controller: {plugin: dls}", 1)
        cases = {
            "bad_param.yaml": good.replace("controller: {plugin: dls}", "controller: {plugin: dls, params: {lambda: fast}}"),
            "bad_key.yaml": good.replace("ground: true", "ground: true\n  gravel: 3"),
            "bad_plugin.yaml": good.replace("plugin: dls", "plugin: nope"),
            "bad_type.yaml": good.replace("timeout: 20", "timeout: soon"),
            "bad_q.yaml": good.replace("initial_q: [0, ", "initial_q: [9, "),
        }
        for name, text in cases.items():
            with self.subTest(name):
                self.assertNotEqual(text, good)
                path = write(self.tmp, name, text)
                p = cli("run", path, "--out", os.path.join(self.tmp, "o"))
                self.assertEqual(p.returncode, 2, p.stderr)
                message = p.stderr.strip().splitlines()[0]
                self.assertTrue(message.startswith("error: "), message)
                with self.assertRaises(vsnet.ScenarioError) as caught:
                    vsnet.run(vsnet.Scenario.load(path))
                self.assertEqual("error: " + str(caught.exception), message)
                self.assertIsInstance(caught.exception, ValueError)

    def test_inputs_that_crashed_or_misread_raise_the_cli_message(self):
        # issue 17: a cyclic YAML alias overflowed the stack and killed the
        # interpreter; a limits file that is a scalar raised RuntimeError
        # (yaml-cpp's "operator[] call on a scalar"), not ScenarioError
        bad = os.path.join(SOURCE, "tests", "scenarios_bad")
        for name in ("53_alias_cycle.yaml", "54_alias_bomb.yaml", "62_nesting_too_deep.yaml",
                     "setup/limits_scalar.yaml", "setup/urdf_mass_nan.yaml", "setup/bt_size_zero.yaml"):
            with self.subTest(name):
                path = os.path.join(bad, name)
                p = cli("validate", path)
                self.assertEqual(p.returncode, 2, p.stderr)
                with self.assertRaises(vsnet.ScenarioError) as caught:
                    vsnet.run(vsnet.Scenario.load(path), trace=False)
                self.assertEqual("error: " + str(caught.exception), p.stderr.strip().splitlines()[0])

    def test_bad_set_raises_the_cli_message(self):
        p = cli("run", DEFAULT, "--set", "sim.dt=fast", "--out", os.path.join(self.tmp, "o"))
        self.assertEqual(p.returncode, 2)
        with self.assertRaises(vsnet.ScenarioError) as caught:
            vsnet.Scenario.load(DEFAULT, set={"sim.dt": "fast"})
        self.assertEqual("error: " + str(caught.exception), p.stderr.strip().splitlines()[0])
        self.assertIn("--set sim.dt=fast", str(caught.exception))


class ScenarioApi(Tmp):
    def test_load_and_properties(self):
        s = vsnet.Scenario.load(DEFAULT)
        self.assertEqual(s.name, "default")
        self.assertEqual(s.variant, "base")
        self.assertEqual(len(s.initial_q), 7)
        self.assertEqual(s.obstacles[0]["name"], "side_box")
        self.assertEqual(s.plugins["controller"], "qp_soft")  # the default pipeline
        self.assertEqual(s.source_path, DEFAULT)

    def test_to_yaml_round_trips(self):
        s = vsnet.Scenario.load(DEFAULT, set={"sim.stop_on_contact": False, "task.goal.xyz": np.array([0.5, -0.3, 0.31])})
        again = vsnet.Scenario.parse(s.to_yaml(), source_path=os.path.join(self.tmp, "e.yaml"))
        self.assertEqual(again.to_yaml(), s.to_yaml())
        self.assertIn("stop_on_contact: false", s.to_yaml())

    def test_variants(self):
        text = read(DEFAULT) + "variants:\n  slow: {pipeline: {controller: {params: {lambda: 0.2}}}}\n"
        path = write(self.tmp, "v.yaml", text)
        self.assertEqual(vsnet.Scenario.load(path).variants, ["slow"])
        self.assertEqual(vsnet.Scenario.load(path, variant="slow").variant, "slow")
        with self.assertRaises(vsnet.ScenarioError):
            vsnet.Scenario.load(path, variant="fast")

    def test_bad_arguments(self):
        with self.assertRaises(vsnet.ScenarioError):
            vsnet.Scenario.load(os.path.join(self.tmp, "missing.yaml"))
        with self.assertRaises(TypeError):
            vsnet.Scenario.load(DEFAULT, set=[1, 2])
        with self.assertRaises(TypeError):
            vsnet.run(42)


class SimulationApi(unittest.TestCase):
    def test_plan_exposes_waypoints_and_curve(self):
        sim = vsnet.Simulation(DEFAULT)
        self.assertIsNone(sim.curve)
        self.assertEqual(sim.waypoints.shape, (0, 3))
        self.assertTrue(sim.plan())
        w = sim.waypoints
        self.assertEqual(w.shape[1], 3)
        np.testing.assert_allclose(w[-1], [0.5, -0.3, 0.3], atol=1e-9)
        self.assertGreater(sim.curve.length, 0.3)
        np.testing.assert_allclose(sim.curve.position(0.0), w[0], atol=1e-9)
        self.assertEqual(sim.curve.position(np.linspace(0, 0.1, 5)).shape, (5, 3))

    def test_stepping_gives_the_run_result(self):
        sim = vsnet.Simulation(DEFAULT)
        self.assertEqual(sim.status, "running")
        self.assertFalse(sim.step())
        self.assertAlmostEqual(sim.time, 0.001)
        self.assertFalse(sim.step(499))
        st = sim.state
        self.assertAlmostEqual(st.t, 0.5)
        self.assertEqual(st.q.shape, (7,))
        self.assertEqual(st.tool.shape, (4, 4))
        self.assertGreater(st.s_star, 0.0)
        self.assertAlmostEqual(st.cross_track_m, np.linalg.norm(st.cross_track))
        self.assertGreater(st.clearance.distance, 0.1)
        self.assertEqual(st.contacts, [])
        self.assertAlmostEqual(np.linalg.norm(st.tool_quaternion), 1.0)
        while not sim.step(1000):
            pass
        self.assertTrue(sim.done)
        self.assertEqual(sim.status, "reached")
        expected, trace = vsnet.run(DEFAULT)
        self.assertEqual(without_timing(sim.result()), without_timing(expected))
        np.testing.assert_array_equal(sim.trace().q, trace.q)
        self.assertTrue(sim.step(10))  # a finished run stays finished

    def test_bad_step(self):
        with self.assertRaises(ValueError):
            vsnet.Simulation(DEFAULT).step(-1)

    def test_simulations_run_in_threads(self):
        # step() releases the GIL: separate simulations may run concurrently
        import threading
        expected, _ = vsnet.run(DEFAULT, trace=False)
        results = [None, None]

        def work(i):
            results[i] = vsnet.run(DEFAULT, trace=False).result

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        for r in results:
            self.assertEqual(without_timing(r), without_timing(expected))

    def test_unknown_plugin_path_is_harmless_and_registry_reusable(self):
        registry = vsnet.Registry(["/nonexistent"])
        self.assertTrue(registry.diagnostics)
        a, _ = vsnet.run(DEFAULT, registry=registry, trace=False)
        self.assertEqual(a["status"], "reached")


class Views(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim = vsnet.Simulation(THESIS)  # edt_astar: has a distance field
        cls.sim.plan()
        cls.sim.step(300)

    def test_fk_is_the_tool_pose(self):
        m, st = self.sim.model, self.sim.state
        np.testing.assert_allclose(m.fk(st.q), st.tool, atol=1e-12)
        qs = np.stack([st.q, st.q + 0.01])
        self.assertEqual(m.fk(qs).shape, (2, 4, 4))
        self.assertEqual(m.link_poses(st.q).shape, (len(m.link_names), 4, 4))
        self.assertEqual(m.dof, 7)
        self.assertEqual(len(m.joint_names), 7)
        self.assertTrue((m.limits.upper > m.limits.lower).all())

    def test_jacobian_matches_finite_differences(self):
        m, q = self.sim.model, self.sim.state.q
        J = m.jacobian(q)
        self.assertEqual(J.shape, (6, 7))
        h = 1e-7
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            dp = (m.fk(q + dq)[:3, 3] - m.fk(q - dq)[:3, 3]) / (2 * h)
            np.testing.assert_allclose(J[:3, i], dp, atol=1e-6)
        self.assertEqual(m.jacobian(np.stack([q, q])).shape, (2, 6, 7))

    def test_bad_shapes_raise(self):
        with self.assertRaises(ValueError) as caught:
            self.sim.model.fk([0.0] * 5)
        self.assertIn("expected 7 joint angles", str(caught.exception))
        with self.assertRaises(ValueError):
            self.sim.field.distance(np.zeros((4, 2)))
        with self.assertRaises(ValueError):
            self.sim.curve.position(np.zeros((2, 2)))

    def test_field_vectorised(self):
        f = self.sim.field
        pts = np.random.default_rng(1).uniform([-0.8, -0.8, 0.05], [0.8, 0.8, 1.2], (50, 3))
        d = f.distance(pts)
        self.assertEqual(d.shape, (50,))
        self.assertAlmostEqual(d[3], f.distance(pts[3]))
        g = f.gradient(pts)
        self.assertEqual(g.shape, (50, 3))
        p, h = np.array([0.3, 0.2, 0.6]), 1e-4
        fd = [(f.distance(p + h * e) - f.distance(p - h * e)) / (2 * h) for e in np.eye(3)]
        np.testing.assert_allclose(f.gradient(p), fd, atol=1e-3)
        self.assertAlmostEqual(f.voxel_size, 0.02)

    def test_curve_closest_inverts_position(self):
        c = self.sim.curve
        for s in (0.05, 0.2, 0.4):
            self.assertAlmostEqual(c.closest(c.position(s)), s, places=6)
        self.assertEqual(c.closest(c.sample(10)).shape, (10,))
        self.assertEqual(c.tangent(0.1).shape, (3,))


class WorldEdits(unittest.TestCase):
    def test_edits_validate(self):
        sim = vsnet.Simulation(THESIS)
        sim.world.add_box("crate", [0.1, 0.1, 0.1], [0.5, 0.5, 0.05])
        sim.world.add_cylinder("pole", 0.02, 0.5, [0.6, 0.6, 0.25])
        self.assertTrue(sim.world.changed)
        self.assertEqual(sim.world.names, ["euro_pallet", "control_box", "crate", "pole"])
        sim.world.move("crate", [0.4, 0.5, 0.05])
        sim.world.move("crate", {"xyz": [0.4, 0.55, 0.05], "rpy": [0, 0, 0.3]})
        crate = sim.world.obstacles[2]
        self.assertEqual(crate["pose"], {"xyz": [0.4, 0.55, 0.05], "rpy": [0.0, 0.0, 0.3]})
        pose = np.eye(4)
        pose[:3, 3] = [0.1, 0.2, 0.3]
        sim.world.move("pole", pose)
        self.assertEqual(sim.world.obstacles[3]["pose"]["xyz"], [0.1, 0.2, 0.3])
        with self.assertRaises(ValueError):
            sim.world.add_box("crate", [0.1, 0.1, 0.1], [0, 0, 0])  # name taken
        with self.assertRaises(ValueError):
            sim.world.add_box("neg", [0.1, -0.1, 0.1], [0, 0, 0])
        with self.assertRaises(ValueError):
            sim.world.add_sphere("nan", float("nan"), [0, 0, 0])
        with self.assertRaises(KeyError):
            sim.world.move("ghost", [0, 0, 0])
        sim.world.remove("pole")
        self.assertNotIn("pole", sim.world.names)
        # the running engine keeps its world until replan()
        self.assertEqual(len(vsnet.Scenario.load(THESIS).obstacles), 2)

    def test_capsules_and_keyframes(self):
        sim = vsnet.Simulation(THESIS)
        sim.world.add_capsule("forearm", 0.045, 0.25, [0.9, -0.6, 0.4], [1.5708, 0, 0])
        sim.world.set_motion("forearm", [{"t": 1.0, "xyz": [0.9, -0.6, 0.4]},
                                         {"t": 2.0, "xyz": [0.45, 0.0, 0.4], "rpy": [1.5708, 0, 0.3]}])
        arm = sim.world.obstacles[2]
        self.assertEqual(arm["capsule"], {"radius": 0.045, "length": 0.25})
        keys = arm["motion"]["keyframes"]
        self.assertEqual(keys[0]["rpy"], [1.5708, 0.0, 0.0])  # the previous orientation
        self.assertEqual(keys[1]["rpy"], [1.5708, 0.0, 0.3])
        with self.assertRaises(ValueError):
            sim.world.set_motion("forearm", [{"t": 1.0, "xyz": [0, 0, 1]}, {"t": 1.0, "xyz": [0, 0, 1]}])
        with self.assertRaises(ValueError):
            sim.world.set_motion("forearm", [{"t": 0.0, "xyz": [0, 0, 1]}])
        sim.world.set_motion("forearm", [])
        self.assertNotIn("motion", sim.world.obstacles[2])

    def test_replan_continues_from_the_current_configuration(self):
        sim = vsnet.Simulation(THESIS)
        sim.step(500)
        q, s_star = sim.state.q.copy(), sim.state.s_star
        ball = sim.curve.position(s_star + 0.2)
        sim.world.add_sphere("ball", 0.03, ball)
        self.assertTrue(sim.replan())
        self.assertFalse(sim.world.changed)
        np.testing.assert_allclose(sim.state.q, q, atol=1e-12)
        self.assertAlmostEqual(sim.time, 0.5)
        self.assertGreaterEqual(sim.field.distance(sim.curve.sample(200)).min(), 0.09)
        result = sim.run_to_end()
        self.assertTrue(result["success"], result)
        self.assertEqual([s["status"] for s in sim.segments], ["replanned"])
        self.assertAlmostEqual(sim.segments[0]["replanned_at_s"], 0.5)
        t = sim.trace().t
        self.assertTrue((np.diff(t) > 0).all())
        # a row is the state at the start of its tick: the last is one dt before the end
        self.assertAlmostEqual(t[-1], sim.time - 0.001)
        with self.assertRaises(ValueError):
            sim.replan()  # every task reached


class MovingWorld(Tmp):
    """Issue 16 in the module: the moving obstacles' trace columns, replan folders."""

    HAND = os.path.join(SOURCE, "assets", "scenarios", "dynamic", "hand_enters_path.yaml")
    HAND_COLUMNS = [f"obstacle.hand.{c}" for c in ("x", "y", "z", "qw", "qx", "qy", "qz")]

    def test_in_memory_trace_has_the_obstacle_columns_of_trace_csv(self):
        out = os.path.join(self.tmp, "run")
        _, trace = vsnet.run(vsnet.Scenario.load(self.HAND, set={"task.timeout": 1.5}), out=out)
        written = vsnet.read_trace(os.path.join(out, "trace.csv"))
        self.assertEqual(trace.columns, written.columns)
        self.assertEqual(trace.columns[-7:], self.HAND_COLUMNS)
        timed = trace.columns.index("controller_us")
        keep = [i for i in range(len(trace.columns)) if i != timed]
        np.testing.assert_array_equal(trace.data[:, keep], written.data[:, keep])
        hand_x = trace["obstacle.hand.x"]
        self.assertEqual(hand_x[0], 0.95)  # where it starts, then on its way in
        self.assertLess(hand_x.min(), 0.9)

    def test_after_a_replan_each_obstacle_is_where_the_new_engine_has_it(self):
        sim = vsnet.Simulation(self.HAND)
        sim.step(200)
        sim.world.remove("hand")
        self.assertTrue(sim.replan())
        sim.step(5)
        trace = sim.trace()
        self.assertEqual(trace.columns[-7:], self.HAND_COLUMNS)
        self.assertEqual(trace.ticks, 205)
        self.assertFalse(np.isnan(trace.data[:200, -7:]).any())
        self.assertTrue(np.isnan(trace.data[200:, -7:]).all())  # removed: no pose

    def test_a_refused_replan_leaves_no_replan_folder(self):
        out = os.path.join(self.tmp, "o")
        sim = vsnet.Simulation(THESIS, out=out)
        sim.step(300)
        sim.world.add_sphere("on_the_tool", 0.05, sim.state.tool_position)
        with self.assertRaises(ValueError):
            sim.replan()  # the arm starts inside the sphere
        self.assertFalse(os.path.exists(os.path.join(out, "replan_1")))
        sim.world.remove("on_the_tool")
        self.assertTrue(sim.replan())
        self.assertTrue(os.path.exists(os.path.join(out, "replan_1", "effective_scenario.yaml")))


class PythonStages(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dls = load_example("python_controller.py").PythonDls

    def run_with(self, controller, **kw):
        s = vsnet.Scenario.load(DEFAULT, set={"task.timeout": kw.pop("timeout", 20)})
        return vsnet.run(s, controller=controller, **kw)

    def test_python_dls_matches_the_cpp_dls(self):
        # the same scenario with the C++ dls in the controller stage
        expected, expected_trace = vsnet.run(vsnet.Scenario.load(DEFAULT, set={"pipeline.controller.plugin": "dls"}))
        result, trace = self.run_with(self.dls())
        self.assertEqual(result["plugins"]["controller"], {"name": "python:dls", "version": "0"})
        self.assertEqual(result["status"], "reached")
        self.assertEqual(trace.ticks, expected_trace.ticks)
        np.testing.assert_allclose(trace.q, expected_trace.q, atol=1e-9)
        self.assertGreater(result["timing"]["controller_us"]["median"], 0.0)

    def test_limits_still_apply(self):
        result, _ = self.run_with(lambda state, ref: np.full(7, 2.0))  # a step of 2 rad/s
        self.assertEqual(result["status"], "limit_violation")
        self.assertIn("acceleration", result["message"])
        self.assertFalse(result["success"])

    def test_exception_ends_the_run_with_the_traceback(self):
        class Broken(vsnet.Controller):
            def update(self, state, reference):
                if state.t > 0.01:
                    raise RuntimeError("lost the plot")
                return np.zeros(7)

        result, trace = self.run_with(Broken())
        self.assertEqual(result["status"], "controller_failed")
        message = result["message"]
        self.assertTrue(message.startswith("fault: controller python:Broken: RuntimeError: lost the plot"), message)
        self.assertIn("Traceback (most recent call last)", message)
        self.assertIn("test_vsnet.py", message)
        self.assertEqual(trace.ticks, 11)

    def test_nan_wrong_size_and_none_end_the_run(self):
        for name, ctrl, text in [
            ("nan", lambda s, r: np.full(7, np.nan), "non-finite or wrong-sized"),
            ("size", lambda s, r: np.zeros(6), "non-finite or wrong-sized"),
            ("none", lambda s, r: None, "returned None"),
            ("text", lambda s, r: "fast", "expected a sequence"),
        ]:
            with self.subTest(name):
                result, _ = self.run_with(ctrl)
                self.assertEqual(result["status"], "controller_failed")
                self.assertTrue(result["message"].startswith("fault: controller python:<lambda>"), result["message"])
                self.assertIn(text, result["message"])

    def test_state_and_reset(self):
        seen = {}

        class Probe(vsnet.Controller):
            name = "probe"
            version = "2.1"
            resets = 0

            def reset(self):
                Probe.resets += 1

            def update(self, state, reference):
                seen.update(J=state.J.shape, dt=state.dt, q=state.q.shape, lim=state.limits.velocity.shape,
                            tool=state.tool.shape, v=reference.v_ref.shape)
                return np.zeros(7)

        result, _ = self.run_with(Probe(), timeout=0.05, trace=False)
        self.assertEqual(result["status"], "timeout")
        self.assertEqual(result["plugins"]["controller"], {"name": "python:probe", "version": "2.1"})
        self.assertEqual(Probe.resets, 1)
        self.assertEqual(seen, {"J": (6, 7), "dt": 0.001, "q": (7,), "lim": (7,), "tool": (4, 4), "v": (3,)})

    def test_a_stage_calling_back_into_its_simulation_fails_cleanly(self):
        holder = {}

        def nosy(state, reference):
            holder["sim"].state  # noqa: B018  (busy: the tick is half done)
            return np.zeros(7)

        sim = vsnet.Simulation(DEFAULT, controller=nosy)
        holder["sim"] = sim
        sim.run_to_end()
        self.assertEqual(sim.status, "controller_failed")
        self.assertIn("busy", sim.result()["message"])

    def test_not_a_stage(self):
        with self.assertRaises(TypeError):
            vsnet.Simulation(DEFAULT, controller=object())

    def test_python_guidance(self):
        class Pursuit(vsnet.Guidance):
            def reset(self):
                self.s = float("nan")

            def update(self, curve, state, goal, field):
                p = state.tool_position
                self.s = curve.closest(p, self.s)
                target = curve.position(min(self.s + 0.02, curve.length))
                d = target - p
                v = 0.05 * d / max(np.linalg.norm(d), 1e-9)
                return vsnet.Reference(v_ref=v, w_ref=np.zeros(3), s_star=self.s,
                                       progress=self.s / curve.length, cross_track=curve.position(self.s) - p)

        s = vsnet.Scenario.load(DEFAULT, set={"task.timeout": 1.0})
        result, trace = vsnet.run(s, guidance=Pursuit())
        self.assertEqual(result["plugins"]["guidance"]["name"], "python:Pursuit")
        self.assertEqual(result["status"], "timeout")
        self.assertGreater(trace.s_star[-1], 0.03)
        np.testing.assert_allclose(np.linalg.norm(trace.v_ref[10:], axis=1), 0.05, rtol=1e-9)

        def bad_guidance(curve, state, goal, field):
            return {"v_ref": [0, 0, 0]}

        result, _ = vsnet.run(s, guidance=bad_guidance)
        self.assertEqual(result["status"], "controller_failed")
        self.assertIn("fault: guidance python:bad_guidance", result["message"])
        self.assertIn("w_ref", result["message"])


class Examples(Tmp):
    """Each example script runs to completion."""

    def run_example(self, name, *args):
        env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(vsnet.__file__)), MPLBACKEND="Agg")
        p = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], capture_output=True, text=True,
                           env=env, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return p.stdout

    def test_examples_cover_every_script(self):
        scripts = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".py"))
        tested = {"run_scenario.py", "sweep_mu.py", "step_by_step.py", "python_controller.py"}
        self.assertEqual(set(scripts), tested)

    def test_run_scenario(self):
        self.assertIn("reached (success)", self.run_example("run_scenario.py"))

    def test_sweep_mu(self):
        out = self.run_example("sweep_mu.py", "--quick", "--out", self.tmp)
        self.assertEqual(out.count("reached"), 3)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "sweep_mu.png")) or "no matplotlib" in out)

    def test_step_by_step(self):
        self.assertIn("reached, success True", self.run_example("step_by_step.py"))

    def test_python_controller(self):
        self.assertIn("python:dls", self.run_example("python_controller.py"))


if __name__ == "__main__":
    unittest.main()
