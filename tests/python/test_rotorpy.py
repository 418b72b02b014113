"""The rigid-body plant against RotorPy's multirotor (PyPI `rotorpy`,
installed by `make python`), a simulator nobody here wrote: the same
vehicle, state and rotor commands must give the same derivative."""

import numpy as np
import pytest

import quadsmc

rotorpy_multirotor = pytest.importorskip("rotorpy.vehicles.multirotor")
crazyflie = pytest.importorskip("rotorpy.vehicles.crazyflie_params").quad_params


def quadsmc_params(rp):
    """RotorPy's Crazyflie as quadsmc parameters: the same mass, inertia,
    arm, thrust and yaw-moment coefficients and rotor limits; no linear drag
    and no rotor inertia, which RotorPy's multirotor does not model."""
    arm = float(np.linalg.norm(rp["rotor_pos"]["r1"]))
    params = quadsmc.paper_params()
    params.update(
        m=rp["mass"], l=arm, ix=rp["Ixx"], iy=rp["Iyy"], iz=rp["Izz"], jr=0.0,
        k_phi=0.0, k_theta=0.0, k_psi=0.0, k_x=0.0, k_y=0.0, k_z=0.0, g=9.81,
        thrust_factor=rp["k_eta"], drag_factor=rp["k_m"],
        omega_min=rp["rotor_speed_min"], omega_max=rp["rotor_speed_max"],
    )
    return params


def random_state(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return {
        "x": rng.uniform(-2, 2, 3),
        "v": rng.uniform(-3, 3, 3),
        "q": q,  # scalar last, as both take it
        "w": rng.uniform(-6, 6, 3),
        "wind": np.zeros(3),
        "rotor_speeds": rng.uniform(0, 2500, 4),
    }


def test_rigid_body_derivative_equals_rotorpys():
    vehicle = rotorpy_multirotor.Multirotor(crazyflie, aero=False, enable_ground=False)
    params = quadsmc_params(crazyflie)
    tau = crazyflie["tau_m"]
    rng = np.random.default_rng(15)
    worst = 0.0
    for _ in range(200):
        s = random_state(rng)
        # Commands inside the limits: RotorPy clips them before its
        # derivative, quadsmc holds them in the same range.
        cmd = rng.uniform(0, 2500, 4)
        theirs = vehicle._s_dot_fn(0.0, rotorpy_multirotor.Multirotor._pack_state(s), cmd)
        ours = quadsmc.rigid_body_derivative(
            np.concatenate([s["x"], s["v"], s["q"], s["w"], s["rotor_speeds"]]),
            cmd, params=params, frame="x", tau_up=tau,
        )
        expected = np.concatenate([theirs[0:13], theirs[16:20]])
        scale = np.maximum(1.0, np.abs(expected))
        worst = max(worst, float(np.max(np.abs(ours - expected) / scale)))
    # Both evaluate the same closed-form terms in f64; what differs is the
    # order of operations (RotorPy's matrices, our component sums) and
    # the quaternion-to-rotation conversion, a few ulps of each term, of
    # products up to 10³ times the result (ω × Jω at 6 rad/s, thrust at
    # 2 500 rad/s). Measured: 3.1e-14.
    print(f"largest relative difference {worst:.2e}")
    assert worst < 1e-12, worst


def test_bad_rigid_body_input_is_named():
    state = np.zeros(17)
    state[9] = 1.0
    with pytest.raises(quadsmc.InputError, match="commanded: shape"):
        quadsmc.rigid_body_derivative(state, np.zeros(3))
    with pytest.raises(quadsmc.InputError, match="frame"):
        quadsmc.rigid_body_derivative(state, np.zeros(4), frame="h")
    state[9] = 2.0
    with pytest.raises(quadsmc.InputError, match="quaternion norm 2"):
        quadsmc.rigid_body_derivative(state, np.zeros(4))
    state[9] = 1.0
    with pytest.raises(quadsmc.InputError, match="tau_down"):
        quadsmc.rigid_body_derivative(state, np.zeros(4), tau_up=0.05, tau_down=-1.0)
