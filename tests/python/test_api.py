"""The Python API: shapes, agreement with the CLI, analytic plant cases, errors."""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import quadsmc

ROOT = Path(__file__).resolve().parents[2]
PAPER_TOML = ROOT / "scenarios" / "paper.toml"


@pytest.fixture(scope="module")
def paper_pc():
    return quadsmc.simulate("paper", "pc")


def test_result_shapes_and_dtypes(paper_pc):
    r = paper_pc
    n = 20_001
    assert r.t.shape == (n,) and r.t.dtype == np.float64
    assert r.state.shape == (n, 12) and r.reference.shape == (n, 12)
    assert r.inputs.shape == (n, 4) and r.rotor_speeds.shape == (n, 4)
    assert r.disturbance.shape == (n, 6)
    assert set(r.sliding) == {"s_x", "s_y", "s_z", "s_phi", "s_theta", "s_psi"}
    assert len(r.estimates) == 24 and all(v.shape == (n,) for v in r.estimates.values())
    assert r.status == "completed"
    np.testing.assert_allclose(r.state[0, :3], [0.5, 0.5, 0.0])
    np.testing.assert_allclose(r.reference[0, :3], [5 * math.sin(4), 5 * math.cos(4), 1.0])


def cli(*args):
    exe = ROOT / "target" / "release" / "quadsmc"
    cmd = [str(exe), *args] if exe.exists() else ["cargo", "run", "-q", "--release", "-p", "quadsmc-cli", "--", *args]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)


def test_simulate_metrics_equal_the_cli_json(paper_pc):
    out = cli("run", "paper", "--controller", "pc", "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == paper_pc.metrics


def test_compare_has_the_cli_structure():
    c = quadsmc.compare("paper")
    out = cli("compare", "paper", "--json")
    # PX4's defaults diverge on the paper's vehicle: exit 1, the JSON whole.
    assert (out.returncode, out.stderr) == (1, "quadsmc: px4 diverged\n")
    assert c == json.loads(out.stdout)
    assert set(c["controllers"]) == {k["name"] for k in quadsmc.controllers()}
    assert {"sbc", "bsmc", "asmc", "pc", "se3", "px4"} <= set(c["controllers"])


def test_dict_scenario_equals_the_toml_one():
    import tomllib

    as_dict = tomllib.loads(PAPER_TOML.read_text())
    a = quadsmc.simulate(as_dict, "bsmc", duration=1.0)
    b = quadsmc.simulate(str(PAPER_TOML), "bsmc", duration=1.0)
    np.testing.assert_array_equal(a.state, b.state)
    assert a.metrics == b.metrics


def test_overrides_merge_into_the_scenario():
    heavy = quadsmc.simulate("paper", "pc", duration=1.0, vehicle={"mass": 2.5})
    base = quadsmc.simulate("paper", "pc", duration=1.0)
    assert not np.array_equal(heavy.state, base.state)


def test_paper_params_are_table_3():
    p = quadsmc.paper_params()
    for key in ["mass", "arm_length", "ix", "iy", "iz", "jr", "k_phi", "k_theta", "k_psi", "k_x", "k_y", "k_z", "g", "thrust_factor", "drag_factor"]:
        assert key in p
    assert (p["mass"], p["arm_length"], p["ix"], p["iy"], p["iz"], p["k_x"]) == (2.0, 0.2, 1.25, 1.25, 2.5, 0.012)


def test_preset_params_are_the_presets_and_a_bad_name_is_named():
    paper = quadsmc.preset_params("paper")
    assert paper == {"params": quadsmc.paper_params(), "frame": "plus", "tau_up": None, "tau_down": None}
    x500 = quadsmc.preset_params("x500")
    # PX4's Gazebo x500: 2 kg, rotors 0.174 m off both axes, 12.5/25 ms motors.
    assert (x500["frame"], x500["tau_up"], x500["tau_down"]) == ("x", 0.0125, 0.025)
    assert x500["params"]["mass"] == 2.0
    assert abs(x500["params"]["arm_length"] - 0.174 * math.sqrt(2.0)) < 1e-15
    assert quadsmc.preset_params("crazyflie")["tau_up"] == 0.072
    with pytest.raises(quadsmc.InputError, match='preset: "x5000": must be one of paper, crazyflie, x500'):
        quadsmc.preset_params("x5000")


def test_plant_derivative_hand_computed_case():
    p = quadsmc.paper_params()
    state = np.array([0, 0, 0, 0.1, 0.2, 0.3, 1.0, -2.0, 0.5, 0.4, -0.5, 0.6])
    u = np.array([25.0, 1.0, -2.0, 0.3])
    om, d = 100.0, np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    f = quadsmc.plant_derivative(state, u, om, d)
    phi, th, ps = state[3:6]
    dp, dq, dr = state[9:12]
    m, l, ix, iy, iz, jr, k = p["mass"], p["arm_length"], p["ix"], p["iy"], p["iz"], p["jr"], 0.012
    expect_acc = [
        (math.cos(phi) * math.sin(th) * math.cos(ps) + math.sin(phi) * math.sin(ps)) * u[0] / m - k / m * 1.0 + 0.4,
        (math.cos(phi) * math.sin(th) * math.sin(ps) - math.sin(phi) * math.cos(ps)) * u[0] / m - k / m * -2.0 + 0.5,
        math.cos(phi) * math.cos(th) * u[0] / m - p["g"] - k / m * 0.5 + 0.6,
        dq * dr * (iy - iz) / ix - jr / ix * dq * om + l / ix * (u[1] + 0.1) - k / ix * dp,
        dp * dr * (iz - ix) / iy + jr / iy * dp * om + l / iy * (u[2] + 0.2) - k / iy * dq,
        dp * dq * (ix - iy) / iz + (u[3] + 0.3) / iz - k / iz * dr,
    ]
    np.testing.assert_allclose(f[:6], state[6:], rtol=0, atol=0)
    np.testing.assert_allclose(f[6:], expect_acc, rtol=1e-12, atol=1e-12)


def test_step_controllers_step_and_reset():
    state = np.array([0.5, 0.5, 0.0, 0.05, 0.05, 0.05, 0, 0, 0.01, 0, 0, 0])
    ref = quadsmc.reference(0.0)
    for cls in [quadsmc.ProposedController, quadsmc.Sbc, quadsmc.Bsmc, quadsmc.Asmc, quadsmc.Px4]:
        c = cls()
        first = c.step(state, ref, 1e-3)
        assert first["inputs"].shape == (4,) and np.all(np.isfinite(first["inputs"]))
        c.step(state, ref, 1e-3)
        c.reset()
        again = c.step(state, ref, 1e-3)
        np.testing.assert_array_equal(first["inputs"], again["inputs"])
        assert set(again["estimates"]) == set(c.estimate_names)
    nan_state = state.copy()
    nan_state[4] = np.nan
    out = quadsmc.ProposedController().step(nan_state, ref, 1e-3)
    assert out["limits"]["invalid_input"]
    np.testing.assert_allclose(out["inputs"], [2.0 * 9.81, 0, 0, 0])


def test_errors_are_typed_and_name_the_field():
    with pytest.raises(quadsmc.ScenarioError, match=r"field `vehicle.mass` = -1: must be > 0"):
        quadsmc.simulate("paper", vehicle={"mass": -1.0})
    with pytest.raises(ValueError, match=r"field `duration` = 0"):
        quadsmc.simulate("paper", duration=0.0)
    with pytest.raises(quadsmc.ScenarioError, match=r"unknown scenario `nope`"):
        quadsmc.simulate("nope")
    with pytest.raises(quadsmc.ScenarioError, match=r"unknown field `colour`"):
        quadsmc.simulate({"duration": 1.0, "control_rate": 1000.0, "colour": "red"})
    with pytest.raises(quadsmc.InputError, match=r"unknown controller `pid`"):
        quadsmc.simulate("paper", "pid", duration=0.1)
    with pytest.raises(quadsmc.InputError, match=r"state: shape \(3,\) given, \(12,\) expected"):
        quadsmc.plant_derivative(np.zeros(3), np.zeros(4))
    with pytest.raises(quadsmc.InputError, match=r"inputs: contains NaN, must be finite"):
        quadsmc.plant_derivative(np.zeros(12), np.array([1.0, np.nan, 0, 0]))
    with pytest.raises(quadsmc.InputError, match=r'params: unknown key "m": must be one of mass, arm_length'):
        quadsmc.plant_derivative(np.zeros(12), np.zeros(4), params={"m": 2.0})
    with pytest.raises(quadsmc.InputError, match=r'reference: missing key "acc"'):
        quadsmc.ProposedController().step(np.zeros(12), {"pos": [0, 0, 0], "vel": [0, 0, 0]}, 1e-3)
    with pytest.raises(quadsmc.InputError, match=r'gains.c_att: shape \(2,\) given, \(3,\) expected'):
        quadsmc.Sbc(gains={"c_att": [1.0, 2.0]})
    with pytest.raises(quadsmc.InputError, match=r"gains.c_att\[1\] = -2: must be > 0"):
        quadsmc.Sbc(gains={"c_att": [1.0, -2.0, 3.0]})
    with pytest.raises(quadsmc.InputError, match=r'gains: unknown key "k1_att": must be one of c_att, c_pos, .*, '
                                                 r'mu_max, k_s_att, k_s_pos, kp_pos, kd_pos, k_r, k_omega, k_ff, mpc_xy_p, .*, imu_dgyro_cutoff, filter_omega'):
        quadsmc.Sbc(gains={"k1_att": [1.0, 1.0, 1.0]})
    with pytest.raises(quadsmc.InputError, match=r"gains.mu_max: \[0.5\] is not a number"):
        quadsmc.ProposedController(gains={"mu_max": [0.5]})
    assert issubclass(quadsmc.ScenarioError, quadsmc.QuadsmcError)


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"colour": "red"}, r"unknown field `colour`"),
        ({"duration": "long"}, r"field `duration` = 'long': must be a number"),
        ({"vehicle": {"ix": "heavy"}}, r"field `vehicle.ix`: invalid type: string \"heavy\""),
        ({"vehicle": {"mass": -2.0}}, r"field `vehicle.mass` = -2: must be > 0"),
        ({"control_rate": 0.0}, r"field `control_rate` = 0: must be > 0"),
        ({"duration": -1.0}, r"field `duration` = -1: must be > 0"),
        ({"initial": {"position": [0.0, float("nan"), 0.0]}}, r"field `initial.position\[1\]` = NaN: must be finite"),
    ],
)
def test_every_malformed_scenario_names_the_field_and_value(overrides, message):
    with pytest.raises(quadsmc.ScenarioError, match=message):
        quadsmc.simulate("paper", "pc", **overrides)


def test_the_benchmark_helper_times_the_rust_run_and_rejects_bad_names():
    seconds = quadsmc._quadsmc._rust_run_seconds("paper", False, "pc")
    assert 0.0 < seconds < 5.0
    with pytest.raises(quadsmc.ScenarioError, match="no-such-scenario"):
        quadsmc._quadsmc._rust_run_seconds("no-such-scenario", False, "pc")
    with pytest.raises(quadsmc.InputError):
        quadsmc._quadsmc._rust_run_seconds("paper", False, "pid")


def test_step_takes_gyro_body_rates_when_asked():
    ref = quadsmc.reference(0.0)
    level = np.array([0.5, 0.5, 0.0, 0.0, 0.0, 0.05, 0, 0, 0.01, 0.1, -0.2, 0.3])
    # Level, W(0, 0) is the identity: body rates are Euler rates.
    a = quadsmc.ProposedController().step(level, ref, 1e-3)
    b = quadsmc.ProposedController().step(level, ref, 1e-3, body_rates=True)
    np.testing.assert_array_equal(a["inputs"], b["inputs"])
    # Tilted, the same numbers read as body rates are other Euler rates.
    tilted = level.copy()
    tilted[3:5] = [0.3, -0.2]
    c = quadsmc.ProposedController().step(tilted, ref, 1e-3)
    d = quadsmc.ProposedController().step(tilted, ref, 1e-3, body_rates=True)
    assert np.abs(c["inputs"][1:] - d["inputs"][1:]).max() > 1e-6


def test_controller_from_a_scenario_is_the_simulators():
    """``scenario=`` builds the controller the simulator flies: stepping it
    by hand through the scenario's two loops on the paper plant reproduces
    the simulator's inputs."""
    name = "crazyflie-hover"
    pc = quadsmc.ProposedController(scenario=name)
    r = quadsmc.simulate(name, controller="pc", duration=0.05)
    state = r.state[0]
    setpoint = pc.position_step(state, quadsmc.reference(0.0, name), 0.01)
    assert isinstance(setpoint, quadsmc.Setpoint)
    out = pc.attitude_step(state, setpoint, 0.002)
    np.testing.assert_allclose(out["inputs"], r.inputs[0], rtol=1e-12)
    # The scaled rule's gains are not Table 3's: the same state asks less
    # of the Crazyflie from the paper's gains.
    paper_gains = quadsmc.ProposedController(params=None).step(state, quadsmc.reference(0.0, name), 0.002)
    assert not np.allclose(paper_gains["inputs"], out["inputs"])


def test_controller_scenario_overrides_and_conflicts():
    pc = quadsmc.ProposedController(scenario="x500-helix", controller={"gain_rule": "paper"})
    assert pc.estimate_names[0] == "d1_phi"
    with pytest.raises(quadsmc.ScenarioError, match=r"controller.bsmc.k_s_att\[0\]` = -1"):
        quadsmc.Bsmc(scenario="x500-helix", controller={"bsmc": {"k_s_att": [-1.0, 1.0, 1.0]}})
    with pytest.raises(quadsmc.InputError, match="come from the scenario"):
        quadsmc.Sbc(params=quadsmc.paper_params(), scenario="x500-helix")
    with pytest.raises(quadsmc.InputError, match="need scenario="):
        quadsmc.Asmc(controller={"gain_rule": "scaled"})


def test_sizes_are_refused_before_anything_is_allocated():
    """A duration whose run would not fit in memory is a ScenarioError
    naming the field, the value and the limit, never an abort of the
    interpreter; so are too many Monte Carlo runs and threads."""
    with pytest.raises(quadsmc.ScenarioError, match=r"field `duration` = 1e9: makes 1e12 control steps"):
        quadsmc.simulate("paper", duration=1e9)
    with pytest.raises(quadsmc.ScenarioError, match=r"a log_every of at least 2"):
        quadsmc.simulate("paper", duration=3600.0)
    with pytest.raises(quadsmc.ScenarioError, match=r"field `duration`"):
        quadsmc.simulate({"duration": 1e12, "control_rate": 1000.0})
    with pytest.raises(quadsmc.InputError, match=r"runs = 1000001: more than the 1000000 rows a batch may return in memory"):
        quadsmc.montecarlo("paper", runs=1_000_001, duration=0.01)
    with pytest.raises(quadsmc.InputError, match=r"threads = 100000: must be in 1..="):
        quadsmc.montecarlo("paper", runs=2, threads=100_000, duration=0.01)


def test_a_run_shorter_than_its_windows_reports_nan_not_zero():
    """4 s of the paper scenario end before transient_s = 5 s: the windowed
    metrics are NaN (JSON null), never a perfect-looking 0.0, and the
    summary says which windows were missed."""
    r = quadsmc.simulate("paper", "pc", duration=4.0)
    m = r.metrics
    for key in ("rms_position_error_m", "max_position_error_m", "chattering_index", "disturbance_rejection_rms_m"):
        assert np.isnan(m[key]), key
    assert all(np.isnan(v) for v in m["input_total_variation"])
    assert "before transient_s = 5 s" in m["short_of_windows"]
    eight = quadsmc.simulate("paper", "pc", duration=8.0).metrics
    assert eight["rms_position_error_m"] > 0 and np.isnan(eight["disturbance_rejection_rms_m"])
    assert "steady_state_s = 10 s" in eight["short_of_windows"]
    assert quadsmc.simulate("paper", "pc", duration=12.0).metrics["short_of_windows"] is None


def test_the_scenarios_controller_flies_by_default(asmc_toml):
    # As `quadsmc run` flies it: the file's `[controller] name`, from a
    # file or a dict, unless controller= says otherwise.
    import tomllib

    as_dict = tomllib.loads(asmc_toml.read_text())
    assert quadsmc.simulate(asmc_toml, duration=0.1).controller == "asmc"
    assert quadsmc.simulate(as_dict, duration=0.1).controller == "asmc"
    assert quadsmc.simulate(asmc_toml, "pc", duration=0.1).controller == "pc"
    assert quadsmc.simulate("paper", duration=0.1, controller=None).controller == "pc"
    assert quadsmc.montecarlo(asmc_toml, runs=2, duration=0.1)["summary"]["controller"] == "asmc"
    assert quadsmc.montecarlo(as_dict, runs=2, duration=0.1, controller="sbc")["summary"]["controller"] == "sbc"


def test_the_same_attitude_in_any_turn_gives_the_same_inputs():
    """Issue 28, item 1: roll -0.05 rad and 2π - 0.05 are one attitude
    (u2 was +46.9 N against -5 843.6 N)."""
    r = quadsmc.reference(0.0, "paper")
    x = np.array([0.5, 0.5, 0.0, -0.05, 0.05, 0.05, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0])
    turned = x.copy()
    turned[3] += 2 * np.pi
    turned[5] -= 4 * np.pi
    for body_rates in (False, True):
        a = quadsmc.ProposedController().step(x, r, 1e-3, body_rates=body_rates)["inputs"]
        b = quadsmc.ProposedController().step(turned, r, 1e-3, body_rates=body_rates)["inputs"]
        assert a[1] > 0
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9)


def test_a_setpoint_is_held_to_the_attitude_loops_limits():
    """Issue 28, item 2: the attitude loop holds a setpoint (here an x500's,
    about 20 N) to its own thrust limit and flags it; the vehicle rule's
    own desaturation (issue 31) then lowers the thrust as far as the
    torques need room, never raises it."""
    x500 = quadsmc.ProposedController(scenario="x500-helix")
    cf = quadsmc.ProposedController(scenario="crazyflie-hover", controller={"desaturate": False})
    state = np.zeros(12)
    setpoint = x500.position_step(state, quadsmc.reference(0.0, "x500-helix"), 0.01)
    assert setpoint.thrust > 10.0
    out = cf.attitude_step(state, setpoint, 0.002)
    assert out["limits"]["thrust"] and not out["limits"]["invalid_input"]
    # The Crazyflie's rotors give 4 b Ω_max² = 0.575 N; the rule holds 2 m g.
    held = min(2 * 0.03 * 9.81, 4 * 2.3e-8 * 2500**2)
    assert out["inputs"][0] == pytest.approx(held)
    # Rolled 0.3 rad at full thrust, the roll torque needs room the rotors
    # only have below their limit: the desaturation lowers the thrust.
    rolled = state.copy()
    rolled[3] = 0.3
    desaturated = quadsmc.ProposedController(scenario="crazyflie-hover")
    out = desaturated.attitude_step(rolled, setpoint, 0.002)
    assert out["inputs"][1] < 0.0
    assert out["limits"]["thrust"] and 0.9 * held < out["inputs"][0] < held


def test_gains_take_every_key_of_the_scenario_tables():
    """A controller's gains= takes PC's gains, its boxes and BSMC's
    switching gains by their scenario names: each moves the controller
    the scenario's table moves."""
    state = np.zeros(12)
    state[3] = 0.1
    ref = quadsmc.reference(0.0)
    u2 = lambda c: c.step(state, ref, 1e-3)["inputs"][1]  # noqa: E731
    paper = u2(quadsmc.Bsmc())
    stronger = u2(quadsmc.Bsmc(gains={"k_s_att": [3.0, 1.5, 1.5]}))
    as_scenario = u2(quadsmc.Bsmc(scenario="paper", controller={"bsmc": {"k_s_att": [3.0, 1.5, 1.5]}}))
    assert stronger == as_scenario != paper
    boxed = quadsmc.ProposedController(gains={"delta_att_max": [0.0, 0.0, 0.0]})
    free = quadsmc.ProposedController()
    for _ in range(50):
        held, moved = (c.step(state, ref, 1e-3)["estimates"]["delta1_hat"] for c in (boxed, free))
    assert held == 0.0 != moved


def test_controllers_lists_the_registry_and_every_name_flies():
    """quadsmc.controllers() is the core's registry: every name it lists
    flies through simulate, and a name outside it is refused with the list."""
    kinds = quadsmc.controllers()
    names = [k["name"] for k in kinds]
    assert names[0] == "pc" and sorted(names) == ["asmc", "bsmc", "pc", "px4", "sbc", "se3"]
    assert all(k["description"] for k in kinds)
    for name in names:
        r = quadsmc.simulate("paper", name, duration=0.05)
        assert r.status == "completed", name
    with pytest.raises(quadsmc.InputError, match="must be one of pc, sbc, bsmc, asmc, se3"):
        quadsmc.simulate("paper", "lqr", duration=0.05)
    with pytest.raises(quadsmc.InputTypeError, match="one of pc, sbc, bsmc, asmc, se3"):
        quadsmc.simulate("paper", 3, duration=0.05)


def test_a_scenario_as_a_dict_flies_as_its_file_bit_for_bit():
    """A scenario handed over as the dict of its TOML flies exactly as the
    file: the JSON between Python and Rust keeps every float's last bit
    (serde_json parsed ``-3.7840124765396412``, the x500 helix's start, one
    ulp off before it was built with ``float_roundtrip``)."""
    import tomllib

    root = Path(__file__).resolve().parents[2] / "scenarios"
    for name in quadsmc.scenarios():
        path = root / f"{name}.toml"
        table = tomllib.loads(path.read_text())
        if "path" in table.get("trajectory", {}):
            continue  # a CSV trajectory's path is relative to the file
        a = quadsmc.simulate(name, duration=0.2)
        b = quadsmc.simulate(table, duration=0.2)
        assert np.array_equal(a.state, b.state), name
        assert np.array_equal(a.inputs, b.inputs), name


def test_a_gain_file_flies_its_controller_from_python(tmp_path):
    """``[controller.gains]`` from Python: a dict scenario names a gain file
    (read from the current directory, here an absolute path); PC flies the
    file's gains, SBC the scenario's; a file for another vehicle is refused
    with its field named."""
    gains = tmp_path / "pc.toml"
    gains.write_text('controller = "pc"\nvehicle = "x500"\n[pc]\nc_att = [8.0, 8.0, 8.0]\n')
    import tomllib

    root = Path(__file__).resolve().parents[2] / "scenarios"
    table = tomllib.loads((root / "x500-helix.toml").read_text())
    tuned = dict(table, controller=dict(table["controller"], gains={"pc": str(gains)}))
    a = quadsmc.simulate(tuned, "pc", duration=0.5)
    b = quadsmc.simulate(table, "pc", duration=0.5)
    assert not np.array_equal(a.inputs, b.inputs)
    c = quadsmc.simulate(tuned, "sbc", duration=0.5)
    d = quadsmc.simulate(table, "sbc", duration=0.5)
    assert np.array_equal(c.inputs, d.inputs)
    gains.write_text('controller = "pc"\nvehicle = "crazyflie"\n')
    with pytest.raises(quadsmc.ScenarioError, match=r'controller.gains.pc \(".*pc.toml"\) vehicle'):
        quadsmc.simulate(tuned, "pc", duration=0.5)
