"""The f64 kernel constants in `crates/quadsmc-core/src/math.rs` are the
ones `crates/quadsmc-core/scripts/fit_f64_kernels.py` derives."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "crates/quadsmc-core/scripts/fit_f64_kernels.py"
MATH = ROOT / "crates/quadsmc-core/src/math.rs"
CONST = re.compile(r"const (\w+): [^=]+= ([^;]+);", re.S)


def constants(text):
    out = {}
    for name, value in CONST.findall(text):
        numbers = re.findall(r"-?[0-9][0-9_.e+-]*", value.replace("[f64", ""))
        out[name] = [float(n.replace("_", "")) for n in numbers]
    return out


def test_math_rs_holds_the_fitted_constants():
    printed = subprocess.run(
        [sys.executable, str(SCRIPT)], check=True, capture_output=True, text=True
    ).stdout
    fitted = constants(printed)
    assert {"SIN", "COS", "ATAN", "PIO2_1", "PI_LO"} <= fitted.keys()
    module = MATH.read_text()
    native = module[module.index("pub mod f64_native"):]
    in_source = constants(native)
    for name, values in fitted.items():
        assert in_source.get(name) == values, name


def test_the_fit_is_accurate_enough_for_one_ulp():
    report = subprocess.run(
        [sys.executable, str(SCRIPT)], check=True, capture_output=True, text=True
    ).stderr
    errors = [float(e) for e in re.findall(r"error ([0-9.e+-]+)", report)]
    assert len(errors) == 3
    # Each kernel adds under 1/20 of an ulp (2^-52 ≈ 2.2e-16) to its result.
    assert max(errors) < 1.1e-17
