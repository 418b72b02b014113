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
        mass=rp["mass"], arm_length=arm, ix=rp["Ixx"], iy=rp["Iyy"], iz=rp["Izz"], jr=0.0,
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


@pytest.mark.parametrize("scenario", ["crazyflie-hover", "crazyflie-helix"])
@pytest.mark.parametrize("kind", ["pc", "sbc"])
def test_closed_loop_flights_agree_with_rotorpy(scenario, kind):
    """The crazyflie preset (RotorPy's own parameter set) flown by the same
    controller, at the scenario's 100/500 Hz loops, on RotorPy's multirotor
    (its allocation, rotor clipping, motor lag and RK45) and on quadsmc's
    rigid body (its allocation, RK4). The derivatives agree to 3e-14 and
    neither flight reaches a rotor limit (quadsmc vehicles: 0 %), where the
    two allocations would differ, so the flights must agree to what the
    integrators leave: measured 1e-12 relative on the RMS error and
    ~1e-12 m on the position over 8 s. The bounds (1e-6) leave room for
    other platforms' arithmetic and would catch any difference of model,
    frame, sign or timing, which moves these numbers by percent."""
    import quadsmc.rotorpy as qr

    cls = {"pc": quadsmc.ProposedController, "sbc": quadsmc.Sbc}[kind]
    duration = 4.0
    theirs = qr.fly(cls(scenario=scenario), scenario, duration=duration)
    ours = quadsmc.simulate(scenario, controller=kind, duration=duration)
    assert ours.status == "completed"
    assert theirs.state.shape == ours.state.shape
    gap = float(np.max(np.abs(theirs.state[:, :3] - ours.state[:, :3])))
    assert gap < 1e-6, gap
    rms_ours = float(np.sqrt(np.mean(np.linalg.norm(ours.state[:, :3] - ours.reference[:, :3], axis=1)[ours.t >= 1.0] ** 2)))
    rms_theirs = theirs.rms_error(after=1.0)
    assert abs(rms_theirs - rms_ours) <= 1e-6 * rms_ours, (rms_theirs, rms_ours)
    # And the flight is a flight: the vehicle stays near its reference
    # (a flip or a fall leaves it by metres).
    assert theirs.position_error.max() < 0.5, theirs.position_error.max()


def test_euler_state_is_the_cores_conversion():
    """A quaternion of known ZYX angles, and body rates of known Euler rates."""
    from scipy.spatial.transform import Rotation

    angles = np.array([0.3, -0.2, 1.1])  # φ, θ, ψ
    q = Rotation.from_euler("ZYX", angles[::-1]).as_quat()  # scalar last
    phi, theta, _ = angles
    euler_rates = np.array([0.5, -0.4, 0.2])
    # Body rates of Euler-angle rates (ZYX): ω = W(φ, θ)·Θ̇.
    w = np.array([
        [1, 0, -np.sin(theta)],
        [0, np.cos(phi), np.sin(phi) * np.cos(theta)],
        [0, -np.sin(phi), np.cos(phi) * np.cos(theta)],
    ]) @ euler_rates
    x = quadsmc.euler_state(np.concatenate([[1, 2, 3], [4, 5, 6], q, w]))
    np.testing.assert_allclose(x[0:3], [1, 2, 3])
    np.testing.assert_allclose(x[3:6], angles, atol=1e-12)
    np.testing.assert_allclose(x[6:9], [4, 5, 6])
    np.testing.assert_allclose(x[9:12], euler_rates, atol=1e-12)
    with pytest.raises(quadsmc.InputError, match="quaternion norm"):
        quadsmc.euler_state(np.concatenate([np.zeros(6), [0, 0, 0, 2], np.zeros(3)]))
    with pytest.raises(quadsmc.InputError, match=r"shape \(12,\) given, \(13,\) expected"):
        quadsmc.euler_state(np.zeros(12))


def test_x500_params_fly_the_preset_and_a_lost_flight_stops():
    """RotorPy's x500 of ``quadsmc.rotorpy.x500_params`` is the preset the
    library's controllers model: SE3 built from ``x500-step`` holds its
    altitude on it (a mass or thrust factor off would leave a steady
    error); and ``lost_error`` ends a flight at its first tick past it."""
    import quadsmc.rotorpy as qr

    params = qr.x500_params()
    assert (params["mass"], params["tau_m"], params["rotor_speed_max"]) == (2.0, 0.0125, 1000.0)
    run = qr.fly(quadsmc.Se3(scenario="x500-step"), "x500-step", quad_params=params,
                 duration=1.0, lost_error=5.0)
    assert run.lost_at is None and run.t.shape == (1001,)
    assert np.max(np.abs(run.state[:, 2] - 1.0)) < 0.02, np.max(np.abs(run.state[:, 2] - 1.0))
    assert run.position_error[-1] < 0.5 * run.position_error[0]
    lost = qr.fly(quadsmc.Se3(scenario="x500-step"), "x500-step", quad_params=params,
                  duration=1.0, lost_error=0.5)
    assert lost.lost_at == 0.0 and lost.state.shape == (1, 12)
    with pytest.raises(quadsmc.InputError, match="lost_error: -1.0, must be a finite number > 0"):
        qr.fly(quadsmc.Se3(scenario="x500-step"), "x500-step", quad_params=params, lost_error=-1.0)


def test_pc_flies_rotorpys_clipping_mixer_with_slower_motors():
    """Issue 31's number that must hold on RotorPy: its x500 with 25 ms
    motors both ways, through RotorPy's own mixer (each rotor clipped on
    its own, nothing reported to the controller), PC built from
    ``x500-helix`` as the library builds it completes and tracks within
    RotorPy's ``SE3Control``'s 17.5 mm (RMS after 5 s; the 20 s flights of
    ``benches/scripts/rotorpy_lag.py``: PC 3.1 mm). Before the controllers'
    own desaturation and the per-loop bandwidths PC was lost at 4.3 s."""
    import quadsmc.rotorpy as qr

    params = qr.x500_params(tau_m=0.025)
    run = qr.fly(quadsmc.ProposedController(scenario="x500-helix"), "x500-helix",
                 quad_params=params, duration=10.0, lost_error=5.0)
    assert run.lost_at is None
    assert run.rms_error(after=5.0) <= 0.0175, run.rms_error(after=5.0)
