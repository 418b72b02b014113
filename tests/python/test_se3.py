"""The geometric controller against RotorPy's `SE3Control` (PyPI `rotorpy`,
installed by `make python`), an implementation nobody here wrote: with
k_ff = 0 (RotorPy's rate reference [0, 0, ψ̇_d]) the same vehicle, gains,
state and flat output must give the same thrust and moments, and the same
closed loop on RotorPy's multirotor."""

import numpy as np
import pytest

import quadsmc
import quadsmc.rotorpy

control = pytest.importorskip("rotorpy.controllers.quadrotor_control")
from test_rotorpy import crazyflie, quadsmc_params  # noqa: E402

RTOL = 1e-9


def rotorpy_gains():
    """RotorPy's SE3Control gains in quadsmc's keys, its rate reference."""
    return {"kp_pos": [6.5, 6.5, 15.0], "kd_pos": [4.0, 4.0, 9.0],
            "k_r": [crazyflie["kp_att"]] * 3, "k_omega": [crazyflie["kd_att"]] * 3, "k_ff": 0.0}


def tilted_quaternion(rng, max_tilt):
    """A random attitude (scalar last) at most `max_tilt` rad from level."""
    yaw = rng.uniform(-np.pi, np.pi)
    axis = np.array([*rng.normal(size=2), 0.0])
    axis /= np.linalg.norm(axis)
    tilt = rng.uniform(0.0, max_tilt)
    q_tilt = np.array([*(np.sin(tilt / 2) * axis), np.cos(tilt / 2)])
    q_yaw = np.array([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)])
    # q_yaw ⊗ q_tilt, scalar last.
    (x1, y1, z1, w1), (x2, y2, z2, w2) = q_yaw, q_tilt
    return np.array([
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
    ])


def test_se3_equals_rotorpys_se3control_on_random_states():
    rng = np.random.default_rng(30)
    theirs = control.SE3Control(crazyflie)
    compared = 0
    for _ in range(200):
        # Errors a tracking flight has (the desired tilt and thrust inside
        # the Crazyflie's limits, which RotorPy's law does not have), any
        # heading, attitudes up to 0.8 rad off level.
        s = {"x": rng.uniform(-0.2, 0.2, 3), "v": rng.uniform(-0.3, 0.3, 3),
             "q": tilted_quaternion(rng, 0.8), "w": rng.uniform(-5, 5, 3)}
        yaw = rng.uniform(-3.0, 3.0)
        flat = {"x": rng.uniform(-0.2, 0.2, 3), "x_dot": rng.uniform(-0.3, 0.3, 3),
                "x_ddot": rng.uniform(-1, 1, 3), "x_dddot": rng.uniform(-5, 5, 3),
                "x_ddddot": np.zeros(3), "yaw": yaw, "yaw_dot": rng.uniform(-2, 2),
                "yaw_ddot": 0.0}
        reference = {"pos": flat["x"], "vel": flat["x_dot"], "acc": flat["x_ddot"],
                     "jerk": flat["x_dddot"], "yaw": yaw, "yaw_rate": flat["yaw_dot"]}
        ours = quadsmc.Se3(params=quadsmc_params(crazyflie), gains=rotorpy_gains())
        x = quadsmc.euler_state(np.concatenate([s["x"], s["v"], s["q"], s["w"]]))
        out = ours.step(x, reference, 1e-3)
        limits = out["limits"]
        if limits["tilt"] or limits["thrust"] or any(limits["torque"]):
            continue
        compared += 1
        want = theirs.update(0.0, s, flat)
        arm = np.linalg.norm(crazyflie["rotor_pos"]["r1"])
        u = out["inputs"]
        moment = np.array([arm * u[1], arm * u[2], u[3]])
        assert abs(u[0] - want["cmd_thrust"]) <= RTOL * abs(want["cmd_thrust"])
        scale = np.max(np.abs(want["cmd_moment"]))
        assert np.max(np.abs(moment - want["cmd_moment"])) <= RTOL * scale, (moment, want["cmd_moment"])
    # The limits act on few of these states: almost all are compared.
    assert compared >= 180, compared


def test_se3_closed_loop_on_rotorpy_equals_rotorpys_own(tmp_path):
    # crazyflie-helix at one rate (RotorPy's controller runs every tick), 4 s.
    text = (quadsmc._quadsmc._builtin_scenario("crazyflie-helix")
            .replace("position_rate = 100.0", "position_rate = 1000.0")
            .replace("attitude_rate = 500.0", "attitude_rate = 1000.0"))
    assert "position_rate = 1000.0" in text and "attitude_rate = 1000.0" in text
    scenario = tmp_path / "helix-one-rate.toml"
    scenario.write_text(text)
    ours = quadsmc.Se3(params=quadsmc_params(crazyflie), gains=rotorpy_gains())
    run = quadsmc.rotorpy.fly(ours, str(scenario), duration=4.0)
    own = quadsmc.rotorpy.fly(control.SE3Control(crazyflie), str(scenario), duration=4.0)
    rms, their_rms = run.rms_error(after=1.0), own.rms_error(after=1.0)
    assert rms < 0.01
    assert abs(rms - their_rms) <= 1e-6 * their_rms, (rms, their_rms)


def test_se3_gains_are_its_own_and_checked():
    with pytest.raises(quadsmc.InputError, match="as-printed"):
        quadsmc.Se3(mode="as-printed")
    with pytest.raises(quadsmc.InputError, match="k_ff"):
        quadsmc.Se3(gains={"k_ff": 1.5})
    with pytest.raises(quadsmc.InputError, match="kp_pos"):
        quadsmc.Se3(gains={"kp_pos": [1.0, -1.0, 1.0]})
    # The scenario's [controller.se3] table reaches the step controller.
    soft = quadsmc.Se3(scenario="crazyflie-hover", controller={"se3": {"kp_pos": [1.0, 1.0, 1.0]}})
    stiff = quadsmc.Se3(scenario="crazyflie-hover")
    x = np.zeros(12)
    x[0] = 0.1
    r = quadsmc.reference(0.0, "crazyflie-hover")
    assert soft.step(x, r, 1e-3)["attitude_ref"][1] != stiff.step(x, r, 1e-3)["attitude_ref"][1]
