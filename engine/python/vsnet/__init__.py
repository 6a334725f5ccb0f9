"""vsnet from Python: the same engine and runner as ``vsnet run``, scripted.

    import vsnet
    s = vsnet.Scenario.load("assets/scenarios/default.yaml",
                            set={"pipeline.controller.params.lambda": 0.05})
    result, trace = vsnet.run(s)          # result.json as a dict, trace as NumPy
    print(result["status"], trace.cross_track_m.max())

    sim = vsnet.Simulation(s)             # step by step
    sim.plan(); print(sim.waypoints, sim.curve.length)
    while not sim.step(100):
        print(sim.state.t, sim.state.clearance.distance)

Units are SI (m, rad, s), poses are in the world frame, quaternions (w, x, y, z).
Errors raise exceptions with the CLI's messages: ScenarioError (a ValueError)
reads "FILE:LINE:COL: key.path: expected ..., got ...".
"""

import collections as _collections
import json as _json
import math as _math
import os as _os

import numpy as _np

from . import _vsnet
from ._vsnet import (  # noqa: F401  (the public API)
    PLUGIN_API_VERSION,
    Clearance,
    Contact,
    Curve,
    DistanceField,
    Limits,
    ModelError,
    ParamError,
    PluginError,
    Reference,
    Registry,
    RobotModel,
    RobotState,
    Scenario,
    ScenarioError,
    State,
    TraceError,
    __version__,
    joint_boxes,
    shape_command,
)

__all__ = [
    "Scenario", "Simulation", "World", "Controller", "Guidance", "Reference", "RobotState", "State",
    "Trace", "RunOutput", "Registry", "run", "plugins", "read_trace", "shape_command", "joint_boxes",
    "ScenarioError", "PluginError", "ParamError", "ModelError", "TraceError",
]


class Controller:
    """Base class of controllers written in Python (subclassing is optional:
    any object with ``update(state, reference)``, or such a function, works).

    Each tick the engine calls ``update(state, reference)`` with a
    :class:`RobotState` (q, dq, tool pose, the 6 x n tool Jacobian ``J``,
    ``dt``, ``limits``, the previous commands) and a :class:`Reference`
    (v_ref, w_ref, s_star, cross_track); it returns the joint velocity
    command [rad/s], one per joint. The engine then applies the same limit
    monitor and reflex as to a C++ plugin: a command over a limit ends the run
    with limit_violation, and an exception or a NaN with controller_failed.
    ``vsnet.shape_command(dq, state)`` shapes a command to the robot's
    velocity, acceleration, jerk and position limits with the engine's own
    limit shaping (the box the C++ ``dls`` plugin uses), so return that.
    ``reset()`` is called whenever a task is planned. In result.json the
    controller is ``python:<name>`` (``name``, else the class name).
    """

    name = None
    version = "0"

    def reset(self):
        pass

    def update(self, state, reference):
        raise NotImplementedError(f"{type(self).__name__}.update(state, reference) -> dq_cmd")


class Guidance:
    """Base class of guidance laws written in Python.

    Each tick: ``update(curve, state, goal, field) -> Reference`` (or a dict
    with v_ref, w_ref and optionally s_star, progress, cross_track); ``curve``
    is the current :class:`Curve`, ``goal`` the goal orientation (w, x, y, z),
    ``field`` the :class:`DistanceField` or None. s_star and cross_track feed
    the trace and the result's cross-track error, so fill them in.
    """

    name = None
    version = "0"

    def reset(self):
        pass

    def update(self, curve, state, goal, field):
        raise NotImplementedError(f"{type(self).__name__}.update(curve, state, goal, field) -> Reference")


class Trace(dict):
    """A run's trace: trace.csv's columns as NumPy arrays.

    ``trace.data`` is the (ticks x columns) table in trace.csv's layout and
    ``trace.columns`` its header; the entries group it: ``t`` (N,), ``q``,
    ``dq``, ``cmd_dq`` (N, n), ``tool_position`` (N, 3), ``tool_quaternion``
    (N, 4; w, x, y, z), ``s_star``, ``cross_track_m`` (N,), ``v_ref``, ``w_ref``
    (N, 3), ``min_clearance_m``, ``controller_us`` (N,), and per moving
    obstacle ``obstacle.NAME.x`` .. ``obstacle.NAME.qz`` (N,). Also attributes:
    ``trace.q`` is ``trace["q"]``. Rows are the engine's own trace rows: the
    same values as trace.csv, controller_us included.
    """

    _GROUPS = {
        "tool_position": ("tool_x", "tool_y", "tool_z"),
        "tool_quaternion": ("tool_qw", "tool_qx", "tool_qy", "tool_qz"),
        "v_ref": ("v_ref_x", "v_ref_y", "v_ref_z"),
        "w_ref": ("w_ref_x", "w_ref_y", "w_ref_z"),
    }

    def __init__(self, columns, data):
        super().__init__()
        self.columns = list(columns)
        self.data = _np.asarray(data, dtype=float).reshape(-1, len(self.columns))
        index = {c: i for i, c in enumerate(self.columns)}
        grouped = set()
        for prefix in ("q", "dq", "cmd_dq"):
            cols = []
            while f"{prefix}{len(cols) + 1}" in index:
                cols.append(f"{prefix}{len(cols) + 1}")
            self[prefix] = self.data[:, [index[c] for c in cols]]
            grouped.update(cols)
        for name, cols in self._GROUPS.items():
            if all(c in index for c in cols):
                self[name] = self.data[:, [index[c] for c in cols]]
                grouped.update(cols)
        for c, i in index.items():  # t, s_star, ... and any appended column
            if c not in grouped:
                self[c] = self.data[:, i]

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def ticks(self):
        return self.data.shape[0]

    def __repr__(self):
        return f"<vsnet.Trace {self.ticks} ticks x {len(self.columns)} columns>"


def read_trace(path):
    """A trace.csv (as `vsnet run` writes it) as a :class:`Trace`."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = _np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return Trace(header, data.reshape(-1, len(header)))


RunOutput = _collections.namedtuple("RunOutput", ["result", "trace"])
RunOutput.__doc__ = "What vsnet.run() returns: result (result.json as a dict) and trace (a Trace, or None)."


def _registry(plugin_path, registry):
    if registry is not None:
        return registry
    return Registry([_os.fspath(p) for p in (plugin_path or [])])


def _scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, _os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError(f"expected a vsnet.Scenario or a scenario file path, got {type(scenario).__name__}")


def plugins(plugin_path=None, registry=None):
    """The discovered plugins and their parameter schemas: `vsnet plugins --json` as a dict
    (keys schema, api_version, search_path, plugins, diagnostics)."""
    return _json.loads(_registry(plugin_path, registry).json())


def _rpy_of(rotation):
    # URDF roll-pitch-yaw of R = Rz(yaw) Ry(pitch) Rx(roll)
    r = _np.asarray(rotation, dtype=float)
    pitch = _math.asin(max(-1.0, min(1.0, -r[2, 0])))
    if abs(r[2, 0]) < 1.0 - 1e-12:
        return [_math.atan2(r[2, 1], r[2, 2]), pitch, _math.atan2(r[1, 0], r[0, 0])]
    return [_math.atan2(-r[1, 2], r[1, 1]), pitch, 0.0]  # gimbal lock: yaw folded into roll


def _vec3(value, what):
    v = _np.asarray(value, dtype=float).reshape(-1)
    if v.shape != (3,) or not _np.all(_np.isfinite(v)):
        raise ValueError(f"{what}: expected 3 finite numbers, got {value!r}")
    return [float(x) for x in v]


class World:
    """The obstacles of a simulation, editable. Edits take effect at
    ``sim.replan()``; until then the running engine keeps its world.
    Obstacles are dicts in the scenario file's syntax:
    ``{"name": "box1", "box": [0.2, 0.2, 0.3], "pose": {"xyz": [...], "rpy": [...]}}``.
    """

    def __init__(self, sim):
        self._sim = sim

    @property
    def obstacles(self):
        return self._sim.obstacles()

    @property
    def names(self):
        return [o["name"] for o in self._sim.obstacles()]

    @property
    def changed(self):
        """True when edited since the engine was built (replan() applies the edits)."""
        return self._sim.world_changed

    def add(self, obstacle):
        self._sim.set_obstacles(self._sim.obstacles() + [dict(obstacle)])

    def add_box(self, name, size, xyz, rpy=(0.0, 0.0, 0.0)):
        """A box of full extents `size` [m] centred at `xyz` [m]."""
        self.add({"name": name, "box": _vec3(size, "size"), "pose": {"xyz": _vec3(xyz, "xyz"), "rpy": _vec3(rpy, "rpy")}})

    def add_sphere(self, name, radius, xyz):
        self.add({"name": name, "sphere": float(radius), "pose": {"xyz": _vec3(xyz, "xyz")}})

    def add_cylinder(self, name, radius, length, xyz, rpy=(0.0, 0.0, 0.0)):
        """A cylinder along its local z, `length` [m] in full."""
        self.add({"name": name, "cylinder": {"radius": float(radius), "length": float(length)},
                  "pose": {"xyz": _vec3(xyz, "xyz"), "rpy": _vec3(rpy, "rpy")}})

    def add_capsule(self, name, radius, length, xyz, rpy=(0.0, 0.0, 0.0)):
        """A capsule along its local z, `length` [m] between its sphere centres."""
        self.add({"name": name, "capsule": {"radius": float(radius), "length": float(length)},
                  "pose": {"xyz": _vec3(xyz, "xyz"), "rpy": _vec3(rpy, "rpy")}})

    def set_motion(self, name, keyframes):
        """Gives obstacle `name` (a primitive) keyframes: a list of dicts
        {"t": s, "xyz": [...], "rpy": [...]} (rpy optional: the previous
        orientation), t > 0 strictly increasing, counted from the start of
        the engine that runs them (replan() starts a new one); [] stops it."""
        obstacles = self._sim.obstacles()
        for o in obstacles:
            if o["name"] == name:
                o.pop("motion", None)
                if keyframes:
                    o["motion"] = {"keyframes": [dict(k) for k in keyframes]}
                self._sim.set_obstacles(obstacles)
                return
        raise KeyError(f"no obstacle named {name!r} (obstacles: {', '.join(o['name'] for o in obstacles) or 'none'})")

    def move(self, name, pose=None, *, xyz=None, rpy=None):
        """Moves obstacle `name`: pose is a dict {xyz, rpy}, a 4x4 matrix, or
        a position xyz [m] (keeping the orientation); or give xyz= / rpy=."""
        if pose is not None:
            if isinstance(pose, dict):
                xyz, rpy = pose.get("xyz", xyz), pose.get("rpy", rpy)
            else:
                p = _np.asarray(pose, dtype=float)
                if p.shape == (4, 4):
                    xyz, rpy = p[:3, 3], _rpy_of(p[:3, :3])
                else:
                    xyz = p
        obstacles = self._sim.obstacles()
        for o in obstacles:
            if o["name"] == name:
                if xyz is not None:
                    o["pose"]["xyz"] = _vec3(xyz, "xyz")
                if rpy is not None:
                    o["pose"]["rpy"] = _vec3(rpy, "rpy")
                self._sim.set_obstacles(obstacles)
                return
        raise KeyError(f"no obstacle named {name!r} (obstacles: {', '.join(o['name'] for o in obstacles) or 'none'})")

    def remove(self, name):
        obstacles = self._sim.obstacles()
        kept = [o for o in obstacles if o["name"] != name]
        if len(kept) == len(obstacles):
            raise KeyError(f"no obstacle named {name!r}")
        self._sim.set_obstacles(kept)

    def __repr__(self):
        return f"<vsnet.World {', '.join(self.names) or 'no obstacles'}{' (edited)' if self.changed else ''}>"


def _engine_property(name, doc=None):
    """A read-only property that reads the engine simulation's attribute `name`."""
    return property(lambda self: getattr(self._sim, name), doc=doc)


class Simulation:
    """One run, stepped from Python: the engine's Simulation, the class `vsnet run`
    drives, so stepping it to the end gives the CLI's result.

    scenario      a vsnet.Scenario or a scenario file path
    controller    a Python controller (see Controller) instead of the scenario's plugin
    guidance      a Python guidance (see Guidance) instead of the scenario's plugin
    out           a folder: write result.json, trace.csv, effective_scenario.yaml there, like `vsnet run --out`
    write_trace   write trace.csv into `out`
    record        keep the trace in memory for trace()
    plugin_path   extra plugin folders (like --plugin-path); or pass a Registry as registry
    """

    def __init__(self, scenario, controller=None, guidance=None, out=None, write_trace=True, record=True,
                 plugin_path=None, registry=None):
        self._sim = _vsnet._Simulation(_scenario(scenario), _registry(plugin_path, registry), controller, guidance,
                                       "" if out is None else _os.fspath(out), write_trace, record)
        self.world = World(self._sim)

    def plan(self):
        """Plans the current task now (the first step() does it otherwise); False when planning failed."""
        return self._sim.plan()

    def step(self, n=1):
        """Advances up to n ticks (1 ms each by default); returns done."""
        return self._sim.step(n)

    def run_to_end(self):
        """Steps to the end; returns result()."""
        self._sim.run_to_end()
        return self.result()

    def replan(self):
        """Applies the world edits: a new engine on the edited world, starting from
        the robot's current configuration at rest (a stop-and-replan: the velocity
        is not carried over), with the remaining tasks and their full timeouts,
        and plans. The result so far goes to `segments`; result() and the
        result.json times restart. Returns whether planning succeeded."""
        return self._sim.replan()

    # read-only views of the engine simulation
    done = _engine_property("done")
    status = _engine_property("status", '"running", then the result\'s status ("reached", "collision", ...).')
    time = _engine_property("time", "[s] simulated time since the start (across replans).")
    state = _engine_property("state", "A State snapshot: t, q, dq, command, tool (4x4), tool_position, "
                             "tool_quaternion, s_star, cross_track, cross_track_m, reference, clearance, contacts.")
    reference = _engine_property("reference")
    waypoints = _engine_property("waypoints",
                                 "The planner's waypoints of the current task, (N, 3) [m]; empty before planning.")
    curve = _engine_property("curve", "The current trajectory Curve (a live view), or None before planning.")
    field = _engine_property("field", "The planner's DistanceField, or None.")
    model = _engine_property("model", "The RobotModel: fk(q), jacobian(q), limits, joint_names.")
    scenario = _engine_property("scenario", "The scenario with the world as edited (a copy).")

    def result(self):
        """The result so far (final once done): result.json's fields as a dict."""
        return _json.loads(self._sim.result_json())

    @property
    def segments(self):
        """The results of the engines replaced by replan(), oldest first; one that was
        still running has status "replanned" and `replanned_at_s` says when."""
        out = []
        for text, done, at in self._sim.segments():
            r = _json.loads(text)
            if not done:
                r["status"], r["success"] = "replanned", False
            r["replanned_at_s"] = at
            out.append(r)
        return out

    def trace(self):
        """The ticks so far as a Trace (needs record=True)."""
        return Trace(self._sim.trace_columns, self._sim.trace())

    def __repr__(self):
        return f"<vsnet.Simulation {self._sim.scenario.name} t={self.time:.3f} s {self.status}>"


def run(scenario, *, out=None, trace=True, controller=None, guidance=None, plugin_path=None, registry=None):
    """Runs a scenario to its end, as `vsnet run` does: returns RunOutput(result, trace),
    result.json as a dict and the trace as a Trace of NumPy arrays (None with
    trace=False). With `out`, also writes result.json, trace.csv and
    effective_scenario.yaml there. Raises ScenarioError for bad input; a
    failing run (timeout, contact, a faulty plugin) is a result, not an error."""
    sim = Simulation(scenario, controller=controller, guidance=guidance, out=out, write_trace=trace, record=trace,
                     plugin_path=plugin_path, registry=registry)
    result = sim.run_to_end()
    return RunOutput(result, sim.trace() if trace else None)
