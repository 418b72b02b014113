"""The trajectories a scenario flies, from Python: the minimum-snap
segments against two solvers written independently of quadsmc's (RotorPy's
`MinSnap`, a QP solved by cvxopt, and the equality-constrained QP solved
here through its KKT system with scipy), and a CSV trajectory's path read
beside its scenario file."""

import math

import numpy as np
import pytest
import scipy.linalg

import quadsmc
from quadsmc import _quadsmc

POINTS = np.array([
    [0.0, 0.0, 1.0], [2.0, 1.0, 1.5], [3.0, -1.0, 2.0], [0.5, -2.0, 1.2], [-1.0, 0.5, 1.0],
])
YAW = np.array([0.0, 0.5, 1.0, -0.3, 0.2])


def samples(scenario, times):
    source, is_json = quadsmc._source(scenario, {})
    return _quadsmc._trajectory_samples(source, is_json, np.asarray(times, dtype=float))


def min_snap_scenario(times, points=POINTS, yaw=YAW):
    waypoints = [
        {"t": float(t), "position": [float(x) for x in p], "yaw": float(y)}
        for t, p, y in zip(times, points, yaw)
    ]
    return {
        "duration": float(times[-1]), "control_rate": 1000.0,
        "trajectory": {"kind": "min-snap", "waypoints": waypoints},
    }


def falling(k, d):
    return math.prod(range(k - d + 1, k + 1))


def kkt_min_snap(times, values):
    """min Σᵢ ∫ (d⁴pᵢ/dτ⁴)² dτ over degree-7 pᵢ(τ) = Σ cₖ τᵏ in each
    segment's own time τ ∈ [0, hᵢ], subject to the waypoints, rest (first
    to third derivative 0) at both ends and continuity of the first to
    third derivatives at interior waypoints, solved as the KKT system
    [2H Aᵀ; A 0]·[c; λ] = [0; b]. Returns the (n, 8) coefficients."""
    h = np.diff(times)
    n = len(h)
    size = 8 * n
    hessian = np.zeros((size, size))
    for i, hi in enumerate(h):
        for j in range(4, 8):
            for k in range(4, 8):
                power = j + k - 7
                hessian[8 * i + j, 8 * i + k] = falling(j, 4) * falling(k, 4) * hi**power / power
    rows, rhs = [], []

    def row(entries, value):
        r = np.zeros(size)
        for col, x in entries:
            r[col] += x
        rows.append(r)
        rhs.append(value)

    def derivative_at(i, tau, d):
        return [(8 * i + k, falling(k, d) * tau ** (k - d)) for k in range(d, 8)]

    for i, hi in enumerate(h):
        row(derivative_at(i, 0.0, 0), values[i])
        row(derivative_at(i, hi, 0), values[i + 1])
    for d in (1, 2, 3):
        row(derivative_at(0, 0.0, d), 0.0)
        row(derivative_at(n - 1, h[-1], d), 0.0)
        for i in range(1, n):
            left = derivative_at(i - 1, h[i - 1], d)
            right = [(c, -x) for c, x in derivative_at(i, 0.0, d)]
            row(left + right, 0.0)
    a = np.array(rows)
    m = a.shape[0]
    kkt = np.block([[2 * hessian, a.T], [a, np.zeros((m, m))]])
    solution = scipy.linalg.solve(kkt, np.concatenate([np.zeros(size), rhs]))
    return solution[:size].reshape(n, 8)


def kkt_evaluate(times, coeffs, t, d=0):
    i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
    tau = t - times[i]
    return sum(falling(k, d) * coeffs[i, k] * tau ** (k - d) for k in range(d, 8))


def test_min_snap_agrees_with_the_kkt_qp():
    times = np.array([0.0, 2.0, 3.5, 6.0, 8.5])
    grid = np.linspace(0.0, times[-1], 1701)
    ours = samples(min_snap_scenario(times), grid)
    for axis in range(4):
        values = POINTS[:, axis] if axis < 3 else YAW
        coeffs = kkt_min_snap(times, values)
        theirs = np.array([kkt_evaluate(times, coeffs, t) for t in grid])
        got = ours["pos"][:, axis] if axis < 3 else ours["yaw"]
        assert np.max(np.abs(got - theirs)) < 1e-6, axis
        # The 4th derivative too, which only the 4th-to-6th continuity the
        # closed form imposes (and the QP finds as optimal) makes agree.
        if axis < 3:
            snap = np.array([kkt_evaluate(times, coeffs, t, 4) for t in grid])
            assert np.max(np.abs(ours["snap"][:, axis] - snap)) < 1e-5, axis


def test_min_snap_agrees_with_rotorpy():
    minsnap = pytest.importorskip("rotorpy.trajectories.minsnap")
    # RotorPy allocates the times itself (distance / v_avg); fly the same
    # times. Its speed bound at each segment's midpoint is set far out of
    # reach, leaving the same equality-constrained problem.
    reference = minsnap.MinSnap(POINTS, yaw_angles=YAW, v_max=1e6, v_avg=1.3,
                                yaw_rate_max=1e6, verbose=False)
    times = np.asarray(reference.t_keyframes)
    assert len(times) == len(POINTS)
    grid = np.linspace(0.0, times[-1], 1301)
    ours = samples(min_snap_scenario(times), grid)
    flat = [reference.update(t) for t in grid]
    theirs = np.array([f["x"] for f in flat])
    assert np.max(np.abs(ours["pos"] - theirs)) < 1e-6
    assert np.max(np.abs(ours["yaw"] - np.array([f["yaw"] for f in flat]))) < 1e-6
    velocity = np.array([f["x_dot"] for f in flat])
    assert np.max(np.abs(ours["vel"] - velocity)) < 1e-5


def test_min_snap_refusals_name_the_waypoint():
    times = [0.0, 2.0, 2.0, 6.0, 8.0]
    with pytest.raises(quadsmc.ScenarioError) as e:
        samples(min_snap_scenario(times), [0.0])
    assert str(e.value) == (
        "field `trajectory.waypoints[2].t` = 2: must be greater than trajectory.waypoints[1].t (2)"
    )
    with pytest.raises(quadsmc.InputError, match=r"times\[1\] = NaN: must be finite"):
        samples(min_snap_scenario([0.0, 2.0, 3.5, 6.0, 8.0]), [0.0, float("nan")])


def test_a_csv_trajectory_is_read_beside_its_scenario_file(tmp_path):
    helix = quadsmc.reference  # the paper's helix, sampled with its derivatives
    rows = ["t,x,y,z,yaw,vx,vy,vz,yaw_rate,ax,ay,az,yaw_acc"]
    for t in np.arange(0.0, 4.0001, 0.05):
        r = helix(float(t))
        rows.append(",".join(repr(float(v)) for v in
                             [t, *r["pos"], r["yaw"], *r["vel"], r["yaw_rate"], *r["acc"], r["yaw_acc"]]))
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "helix.csv").write_text("\n".join(rows) + "\n")
    scenario = tmp_path / "csv.toml"
    start = helix(0.0)["pos"]
    scenario.write_text(
        "duration = 4.0\ncontrol_rate = 1000.0\n"
        '[trajectory]\nkind = "csv"\npath = "data/helix.csv"\n'
        f"[initial]\nposition = {list(start)}\n"
    )
    # Quintic Hermite, h = 0.05 s: within h⁶/46080·R·ω⁶ of the helix.
    bound = 0.05**6 / 46080 * 5 * 0.5**6
    for t in [0.013, 1.7, 3.99]:
        got = quadsmc.reference(t, str(scenario))
        assert np.max(np.abs(np.subtract(got["pos"], helix(t)["pos"]))) <= bound + 1e-14
    # With an override the scenario goes to Rust as JSON: still read beside
    # the file. The flight follows the one on the analytic helix (the
    # scenario without its [trajectory] table) to the interpolation error.
    run = quadsmc.simulate(str(scenario), duration=3.0, metrics={"transient_s": 1.0})
    analytic = scenario.with_name("analytic.toml")
    analytic.write_text(scenario.read_text().replace('[trajectory]\nkind = "csv"\npath = "data/helix.csv"\n', ""))
    assert "trajectory" not in analytic.read_text()
    on_helix = quadsmc.simulate(str(analytic), duration=3.0, metrics={"transient_s": 1.0})
    assert run.status == on_helix.status == "completed"
    got, want = run.metrics["rms_position_error_m"], on_helix.metrics["rms_position_error_m"]
    assert abs(got - want) < 1e-9, (got, want)
