"""Arguments as numpy users pass them (issue 18, items 2 and 4).

A sweep puts each of a set of bad values in each argument of every public
function and method, and asserts that what comes out is either a result or
one of quadsmc's documented exceptions (``QuadsmcError`` and its
subclasses) — never a ``PanicException``, ``SystemError``, a bare
``TypeError`` from argument extraction or an ``OverflowError``. Then the
array-likes and numpy scalars that must work, and the messages that must
name the field."""

import math
import re

import numpy as np
import pytest

import quadsmc
import quadsmc.plot

BAD = [
    None, True, -1, 0, 2**70, -(2**70), 1e308, math.nan, math.inf, -math.inf, 1j, "x", "", b"\xff",
    [], [1.0], [[1.0]], (), {}, {"x": 1}, {"mass": "x"}, object(), np.zeros((2, 2)), np.array(["a"]),
    np.float32(math.nan), np.int64(-5), np.zeros(12)[::2], np.zeros((12, 1)),
]

STATE12 = np.array([0.5, 0.5, 0.0, 0.05, 0.05, 0.05, 0, 0, 0.01, 0, 0, 0])
STATE17 = np.array([0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 500, 500, 500, 500], dtype=float)
STATE13 = STATE17[:13]
REF = quadsmc.reference(0.0)


def _setpoint():
    return quadsmc.ProposedController().position_step(STATE12, REF, 1e-3)


def _cases():
    """(name, function, good positional arguments, good keyword arguments)."""
    c = quadsmc.ProposedController()
    return [
        ("simulate", quadsmc.simulate, ["paper", "pc", 0.05], {}),
        ("simulate overrides", lambda **kw: quadsmc.simulate("paper", "sbc", 0.05, **kw), [],
         {"vehicle": {"mass": 2.5}, "initial": {"position": [0.1, 0.0, 0.0]}, "log_every": 1}),
        ("compare", quadsmc.compare, ["paper"], {"duration": 0.05}),
        ("montecarlo", quadsmc.montecarlo, ["paper", 2, "pc", "mass=±10%", 1, 1, 0.05], {}),
        ("paper_params", quadsmc.paper_params, [], {}),
        ("plant_derivative", quadsmc.plant_derivative,
         [STATE12, [20.0, 0, 0, 0], 10.0, np.zeros(6), {"mass": 2.0}], {}),
        ("rigid_body_derivative", quadsmc.rigid_body_derivative,
         [STATE17, [500.0] * 4, np.zeros(6), {"mass": 2.0}, "x", 0.02, 0.03], {}),
        ("euler_state", quadsmc.euler_state, [STATE13], {}),
        ("reference", quadsmc.reference, [0.5, "paper"], {}),
        ("scenarios", quadsmc.scenarios, [], {}),
        ("ProposedController", quadsmc.ProposedController, [{"mass": 2.0}, {"c_att": [1, 1, 1]}, "robust"], {}),
        ("Sbc scenario", quadsmc.Sbc, [], {"scenario": "paper"}),
        ("step", c.step, [STATE12, REF, 1e-3, False], {}),
        ("position_step", c.position_step, [STATE12, REF, 1e-3, True], {}),
        ("attitude_step", c.attitude_step, [STATE12, _setpoint(), 1e-3, False], {}),
        ("set_actuator_saturation", c.set_actuator_saturation, [(True, False, False), True], {}),
        ("reset", c.reset, [], {}),
        ("position_errors", quadsmc.plot.position_errors, [quadsmc.simulate(duration=0.05)], {}),
    ]


def _call(function, args, kwargs):
    try:
        function(*args, **kwargs)
    except quadsmc.QuadsmcError:
        pass


@pytest.mark.parametrize("name,function,args,kwargs", _cases(), ids=[c[0] for c in _cases()])
def test_bad_arguments_raise_only_documented_errors(name, function, args, kwargs):
    _call(function, args, kwargs)  # the good call works
    for i in range(len(args)):
        for bad in BAD:
            trial = list(args)
            trial[i] = bad
            try:
                _call(function, trial, kwargs)
            except BaseException as e:
                pytest.fail(f"{name}: argument {i} = {bad!r} raised {type(e).__name__}: {e}")
    for key in kwargs:
        for bad in BAD:
            try:
                _call(function, args, {**kwargs, key: bad})
            except BaseException as e:
                pytest.fail(f"{name}: {key} = {bad!r} raised {type(e).__name__}: {e}")


def test_array_likes_convert_as_numpy_converts_them():
    u = np.array([20.0, 0.1, -0.2, 0.05])
    expected = quadsmc.plant_derivative(STATE12, u)
    big = np.zeros(24)
    big[::2] = STATE12
    for state, inputs in [
        (list(STATE12), tuple(u)),
        (STATE12.astype(">f8"), u.astype(">f8")),  # big-endian
        (big[::2], u),  # a strided view
    ]:
        np.testing.assert_array_equal(quadsmc.plant_derivative(state, inputs), expected)
    ints = np.arange(12, dtype=np.int64)
    np.testing.assert_array_equal(quadsmc.plant_derivative(ints, u), quadsmc.plant_derivative(ints.astype(float), u))
    f32 = STATE12.astype(np.float32)
    np.testing.assert_array_equal(quadsmc.plant_derivative(f32, u),
                                  quadsmc.plant_derivative(f32.astype(np.float64), u))
    c1, c2 = quadsmc.Bsmc(), quadsmc.Bsmc()
    a = c1.step(STATE12, REF, 1e-3)["inputs"]
    ref_lists = {k: (list(v) if isinstance(v, list) else v) for k, v in REF.items()}
    ref_arrays = {k: (np.asarray(v) if isinstance(v, list) else np.float32(v)) for k, v in REF.items()}
    b = c2.step(list(STATE12), ref_arrays, np.float64(1e-3))["inputs"]
    np.testing.assert_allclose(a, b, rtol=1e-6)
    assert ref_lists == REF


def test_shapes_and_types_name_the_argument():
    with pytest.raises(quadsmc.InputError, match=r"^state: shape \(12, 1\) given, \(12,\) expected$"):
        quadsmc.plant_derivative(STATE12.reshape(12, 1), np.zeros(4))
    with pytest.raises(quadsmc.InputTypeError, match=r"^inputs: 'abc' cannot be read as numbers") as e:
        quadsmc.plant_derivative(STATE12, "abc")
    assert isinstance(e.value, TypeError) and isinstance(e.value, quadsmc.InputError)
    with pytest.raises(quadsmc.InputTypeError, match=r"^dt: 'fast' is not a number$"):
        quadsmc.Sbc().step(STATE12, REF, "fast")
    with pytest.raises(quadsmc.InputError, match=r"^reference.vel: shape \(2,\) given, \(3,\) expected$"):
        quadsmc.Sbc().step(STATE12, {**REF, "vel": [0, 0]}, 1e-3)
    with pytest.raises(quadsmc.InputTypeError, match=r"^params.mass: 'heavy' is not a number$"):
        quadsmc.plant_derivative(STATE12, np.zeros(4), params={"mass": "heavy"})
    with pytest.raises(quadsmc.InputError, match=r"^seed = -1: must be in 0..=18446744073709551615$"):
        quadsmc.montecarlo(runs=1, seed=-1, duration=0.05)
    with pytest.raises(quadsmc.InputTypeError, match=r"^runs: 2.5 is not an integer$"):
        quadsmc.montecarlo(runs=2.5, duration=0.05)


def test_numpy_values_in_scenario_overrides():
    plain = quadsmc.simulate("paper", "sbc", 0.2, vehicle={"mass": 2.5}, initial={"position": [0.1, 0.0, 0.0]})
    numpy = quadsmc.simulate("paper", "sbc", np.int64(1) * 0.2, vehicle={"mass": np.float32(2.5)},
                             initial={"position": np.array([0.1, 0.0, 0.0])})
    np.testing.assert_array_equal(numpy.state, plain.state)
    batch = quadsmc.montecarlo(runs=np.int64(2), seed=np.uint64(3), threads=np.int32(1), duration=np.float32(0.1))
    np.testing.assert_array_equal(batch["run"], [0, 1])


def test_override_errors_give_the_field_path_not_a_json_position():
    with pytest.raises(quadsmc.ScenarioError) as e:
        quadsmc.simulate(vehicle={"mass": "heavy"}, duration=0.1)
    assert str(e.value) == 'field `vehicle.mass`: invalid type: string "heavy", expected f64'
    with pytest.raises(quadsmc.ScenarioError) as e:
        quadsmc.simulate(initial={"position": [1, 2]}, duration=0.1)
    assert str(e.value) == "field `initial.position`: invalid length 2, expected an array of length 3"
    with pytest.raises(quadsmc.ScenarioError, match=r"^field `vehicle.mass` = NaN: must be finite$"):
        quadsmc.simulate(vehicle={"mass": np.float32("nan")}, duration=0.1)


def test_a_scenario_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(quadsmc.ScenarioError, match=r"not UTF-8"):
        quadsmc.simulate(path, duration=0.1, vehicle={"mass": 2.0})
    with pytest.raises(quadsmc.ScenarioError, match=r"latin1.toml"):
        quadsmc.simulate(path)


def _cyclic() -> dict:
    d: dict = {}
    d["x"] = d
    return d


def _deep(n: int) -> dict:
    top = node = {}
    for _ in range(n):
        node["a"] = {}
        node = node["a"]
    return top


@pytest.mark.parametrize("call, field", [
    (lambda: quadsmc.simulate("paper", vehicle=_cyclic(), duration=0.05), "vehicle.x"),
    (lambda: quadsmc.simulate(_cyclic(), duration=0.05), "x"),
    (lambda: quadsmc.compare("paper", controller=_cyclic(), duration=0.05), "controller.x"),
    (lambda: quadsmc.montecarlo("paper", runs=2, trajectory=_cyclic(), duration=0.05), "trajectory.x"),
    (lambda: quadsmc.Sbc(scenario="paper", vehicle=_cyclic()), "vehicle.x"),
    (lambda: quadsmc.simulate("paper", initial={"position": (lambda v: v.append(v) or v)([0.0])}, duration=0.05),
     "initial.position[1]"),
])
def test_a_self_referential_override_is_a_scenario_error(call, field):
    with pytest.raises(quadsmc.ScenarioError, match=rf"^field `{re.escape(field)}`: refers back to a table or list"):
        call()


def test_a_deeply_nested_override_is_a_scenario_error():
    deep = "vehicle" + ".a" * (quadsmc._MAX_DEPTH - 1)
    with pytest.raises(quadsmc.ScenarioError,
                       match=rf"^field `{re.escape(deep)}`: nested more than {quadsmc._MAX_DEPTH} tables or lists deep$"):
        quadsmc.simulate("paper", vehicle=_deep(10_000))
    with pytest.raises(quadsmc.ScenarioError, match=r"nested more than"):
        quadsmc.simulate({**_deep(10_000), "name": "deep"})
    # The same list twice is no cycle.
    shared = [0.1, 0.0, 0.0]
    quadsmc.simulate("paper", duration=0.05, initial={"position": shared, "velocity": shared})


def test_zero_d_arrays_are_numbers_and_larger_arrays_are_refused():
    a = quadsmc.simulate("paper", "pc", np.array(0.1))
    b = quadsmc.simulate("paper", "pc", 0.1)
    np.testing.assert_array_equal(a.state, b.state)
    batch = quadsmc.montecarlo(runs=np.array(2), seed=np.array(3), threads=np.array(1), duration=np.array(0.05))
    np.testing.assert_array_equal(batch["run"], [0, 1])
    assert batch["summary"]["seed"] == 3
    for name in ("runs", "seed", "threads", "duration"):
        with pytest.raises(quadsmc.InputTypeError, match=rf"^{name}: an array of shape \(2,\), not a number$"):
            quadsmc.montecarlo(**{"runs": 2, "duration": 0.05, name: np.array([1, 2])})


@pytest.mark.parametrize("call, field", [
    (lambda: quadsmc.simulate(vehicle={"mass": None}, duration=0.05), "vehicle.mass"),
    (lambda: quadsmc.simulate(initial={"position": [0.0, None, 0.0]}, duration=0.05), "initial.position[1]"),
    (lambda: quadsmc.simulate(log_every=None, duration=0.05), "log_every"),
    (lambda: quadsmc.montecarlo({"name": None}, runs=2, duration=0.05), "name"),
    (lambda: quadsmc.compare(vehicle={"mass": None}, duration=0.05), "vehicle.mass"),
])
def test_none_in_a_scenario_is_refused_naming_the_field(call, field):
    with pytest.raises(quadsmc.ScenarioError, match=rf"^field `{re.escape(field)}` = None: "):
        call()


@pytest.mark.parametrize("cls", [quadsmc.Sbc, quadsmc.Bsmc, quadsmc.Asmc])
def test_the_baselines_refuse_the_as_printed_mode(cls):
    with pytest.raises(quadsmc.InputError, match=rf"^mode = 'as-printed': PC's only; {cls.__name__} runs the robust"):
        cls(mode="as-printed")
    cls(mode="robust")
    quadsmc.ProposedController(mode="as-printed")


def test_threads_are_bounded_by_the_machine():
    most = quadsmc._quadsmc._max_threads()
    assert most >= 1
    for threads in (0, most + 1, 1_000_000):
        with pytest.raises(quadsmc.InputError) as e:
            quadsmc.montecarlo(runs=2, threads=threads, duration=0.05)
        assert str(e.value) == f"threads = {threads}: must be in 1..={most}, the threads this machine runs at once"
    assert len(quadsmc.montecarlo(runs=2, threads=most, duration=0.05)["run"]) == 2
