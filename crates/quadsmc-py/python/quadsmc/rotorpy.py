"""Fly any quadsmc controller on RotorPy's multirotor, a rigid-body
simulator nobody here wrote (PyPI ``rotorpy``, optional: ``pip install
rotorpy``; ``make python`` installs it into the test venv).

The loop is a flight stack's: each tick RotorPy's state (position,
velocity, quaternion scalar last, body rates) becomes the controllers'
Euler state by the core's own conversion (``quadsmc.euler_state``), the
position loop and the attitude loop run at the scenario's rates, and the
inputs go to RotorPy as collective thrust and body moments
(``cmd_ctbm``: T = u1, M = (l·u2, l·u3, u4)), which RotorPy allocates to
its rotors itself, clips to their limits and passes through its motor lag.
A controller of RotorPy's own (``SE3Control`` or any object with its
``update(t, state, flat_output)``) flies through the same loop, called
every tick, so the two can be compared on one schedule.

    >>> import quadsmc, quadsmc.rotorpy
    >>> pc = quadsmc.ProposedController(scenario="crazyflie-hover")
    >>> run = quadsmc.rotorpy.fly(pc, "crazyflie-hover", duration=2.0)
    >>> run.rms_error(after=1.0) < 0.2
    True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from . import _scenario_table, euler_state, preset_params, reference
from .errors import InputError, ScenarioError

__all__ = ["RotorPyRun", "fly", "crazyflie_params", "x500_params"]


def _multirotor():
    try:
        from rotorpy.vehicles.multirotor import Multirotor
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("quadsmc.rotorpy needs RotorPy: pip install rotorpy") from e
    return Multirotor


def crazyflie_params() -> dict[str, Any]:
    """RotorPy's own Crazyflie parameter set (the ``crazyflie`` preset's
    source), with its motor-speed noise off."""
    from rotorpy.vehicles.crazyflie_params import quad_params

    params = dict(quad_params)
    params["motor_noise_std"] = 0.0
    return params


def x500_params(tau_m: float = 0.0125, rotor_speed_max: float | None = None) -> dict[str, Any]:
    """The ``x500`` preset (``quadsmc.preset_params("x500")``: PX4's x500,
    2 kg, X frame) as a RotorPy vehicle, on RotorPy's Crazyflie layout and
    spin directions with the preset's rotor offsets, drag and rotor
    aerodynamics off. RotorPy's motors have one time constant ``tau_m``
    both ways (default the preset's spin-up, 12.5 ms; its spin-down is
    25 ms); ``rotor_speed_max`` is where RotorPy's mixer clips each rotor
    (default the preset's, 1 000 rad/s)."""
    preset = preset_params("x500")
    p = preset["params"]
    params = crazyflie_params()
    d = p["arm_length"]
    layout = {name: d * pos / np.linalg.norm(pos) for name, pos in params["rotor_pos"].items()}
    params.update({
        "mass": p["mass"], "Ixx": p["ix"], "Iyy": p["iy"], "Izz": p["iz"],
        "rotor_pos": layout, "k_eta": p["thrust_factor"], "k_m": p["drag_factor"],
        "k_d": 0.0, "k_z": 0.0, "k_h": 0.0, "k_flap": 0.0,
        "tau_m": float(tau_m), "rotor_speed_min": p["omega_min"],
        "rotor_speed_max": float(p["omega_max"] if rotor_speed_max is None else rotor_speed_max),
    })
    return params


@dataclass
class RotorPyRun:
    """One flight on RotorPy: samples at every control tick."""

    t: np.ndarray
    """Time (s), (n,)."""
    state: np.ndarray
    """The Euler state the controller measured, (n, 12)."""
    position_ref: np.ndarray
    """The reference position, (n, 3)."""
    inputs: np.ndarray
    """The controller's [u1, u2, u3, u4], (n, 4)."""
    rotor_speeds: np.ndarray
    """RotorPy's rotor speeds at each tick (rad/s), (n, 4)."""
    lost_at: float | None = None
    """When the flight was lost (``fly``'s ``lost_error``) and stopped; the
    arrays end there. ``None``: flown to the end."""

    @property
    def position_error(self) -> np.ndarray:
        """‖ξ − ξ_d‖ (m), (n,)."""
        return np.linalg.norm(self.state[:, 0:3] - self.position_ref, axis=1)

    def rms_error(self, after: float) -> float:
        """RMS of the position error over t ≥ ``after`` (s), as the
        simulator's ``rms_position_error_m`` after its transient."""
        e = self.position_error[self.t >= after]
        return float(np.sqrt(np.mean(e**2))) if e.size else math.nan


def _lost(x: np.ndarray, position_ref: np.ndarray, lost_error: float) -> bool:
    """Position error above ``lost_error``, tilt past 90° (cosφ·cosθ < 0),
    or a state that is not finite."""
    if not np.all(np.isfinite(x)):
        return True
    tilted = math.cos(x[3]) * math.cos(x[4]) < 0.0
    return bool(np.linalg.norm(x[0:3] - position_ref) > lost_error or tilted)


def _every(rate: float, control_rate: float, field: str) -> int:
    ratio = control_rate / rate
    n = round(ratio)
    if n < 1 or abs(ratio - n) > 1e-9:
        raise ScenarioError(f"field `{field}` = {rate}: must be control_rate divided by a whole number")
    return n


def _flat_output(r: Mapping[str, Any]) -> dict[str, Any]:
    """A quadsmc reference as RotorPy's flat output."""
    return {
        "x": np.asarray(r["pos"]), "x_dot": np.asarray(r["vel"]), "x_ddot": np.asarray(r["acc"]),
        "x_dddot": np.asarray(r["jerk"]), "x_ddddot": np.asarray(r["snap"]),
        "yaw": r["yaw"], "yaw_dot": r["yaw_rate"], "yaw_ddot": r["yaw_acc"],
    }


def fly(controller, scenario: str, quad_params: Mapping[str, Any] | None = None,
        duration: float | None = None, integrator_kwargs: Mapping[str, Any] | None = None,
        lost_error: float | None = None) -> RotorPyRun:
    """Fly ``controller`` (a quadsmc step controller, or a RotorPy controller
    such as ``rotorpy.controllers.quadrotor_control.SE3Control``) on RotorPy
    through the scenario ``scenario`` (a built-in name or a TOML path): its trajectory,
    initial position and velocity (attitude level, rates zero, rotors at
    hover), duration and loop rates. ``quad_params`` is RotorPy's vehicle
    (default: its Crazyflie, :func:`crazyflie_params`); the controller must
    model the same vehicle (``ProposedController(scenario=...)`` of a
    ``crazyflie`` scenario does). ``integrator_kwargs`` go to RotorPy's
    ``solve_ivp`` (default RotorPy's own, RK45).

    A RotorPy controller (an object with ``update`` and no ``position_step``)
    gets RotorPy's state and the reference as its flat output every tick, at
    one rate whatever the scenario's loop rates; its moments are recorded
    as inputs in quadsmc's form, [T, M_x/l, M_y/l, M_z].

    ``lost_error`` (m) stops the flight at the first tick whose position
    error is above it or whose tilt passes 90° (or whose state is not
    finite), and records when in ``lost_at``.
    """
    if lost_error is not None and not (math.isfinite(lost_error) and lost_error > 0):
        raise InputError(f"lost_error: {lost_error}, must be a finite number > 0")
    raw = _scenario_table(scenario)
    control_rate = float(raw["control_rate"])
    position_every = _every(float(raw.get("position_rate", control_rate)), control_rate, "position_rate")
    attitude_every = _every(float(raw.get("attitude_rate", control_rate)), control_rate, "attitude_rate")
    duration = float(raw["duration"] if duration is None else duration)
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"duration: {duration}, must be a finite number > 0")
    steps = round(duration * control_rate)
    initial = raw.get("initial", {})
    if any(np.any(np.asarray(initial.get(k, [0.0] * 3)) != 0) for k in ("attitude", "rates")):
        raise InputError("initial: RotorPy runs start level and at rest in rotation")
    params = crazyflie_params() if quad_params is None else dict(quad_params)
    arm = float(np.linalg.norm(params["rotor_pos"]["r1"]))
    hover = math.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"]))
    s = {
        "x": np.asarray(initial.get("position", [0.0] * 3), dtype=float),
        "v": np.asarray(initial.get("velocity", [0.0] * 3), dtype=float),
        "q": np.array([0.0, 0.0, 0.0, 1.0]),
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.full(4, hover),
    }
    kwargs = {} if integrator_kwargs is None else {"integrator_kwargs": dict(integrator_kwargs)}
    vehicle = _multirotor()(params, initial_state=s, control_abstraction="cmd_ctbm",
                            aero=False, enable_ground=False, **kwargs)
    dt = 1.0 / control_rate
    n = steps + 1
    t = np.arange(n) * dt
    states = np.empty((n, 12))
    refs = np.empty((n, 3))
    inputs = np.empty((n, 4))
    rotors = np.empty((n, 4))
    theirs = hasattr(controller, "update") and not hasattr(controller, "position_step")
    setpoint = None
    u = np.zeros(4)
    for k in range(n):
        r = reference(float(t[k]), scenario)
        x = euler_state(np.concatenate([s["x"], s["v"], s["q"], s["w"]]))
        if theirs:
            c = controller.update(float(t[k]), s, _flat_output(r))
            u = np.array([c["cmd_thrust"], c["cmd_moment"][0] / arm, c["cmd_moment"][1] / arm,
                          c["cmd_moment"][2]])
        else:
            if k % position_every == 0:
                setpoint = controller.position_step(x, r, dt * position_every)
            if k % attitude_every == 0:
                u = controller.attitude_step(x, setpoint, dt * attitude_every)["inputs"]
        states[k], refs[k], inputs[k], rotors[k] = x, r["pos"], u, s["rotor_speeds"]
        if lost_error is not None and _lost(x, r["pos"], lost_error):
            return RotorPyRun(t=t[:k + 1], state=states[:k + 1], position_ref=refs[:k + 1],
                              inputs=inputs[:k + 1], rotor_speeds=rotors[:k + 1], lost_at=float(t[k]))
        if k == steps:
            break
        control = {"cmd_thrust": u[0], "cmd_moment": np.array([arm * u[1], arm * u[2], u[3]])}
        s = vehicle.step(s, control, dt)
    return RotorPyRun(t=t, state=states, position_ref=refs, inputs=inputs, rotor_speeds=rotors)
