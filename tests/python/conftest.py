"""Fixtures shared by the Python tests."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def asmc_toml(tmp_path_factory) -> Path:
    """The paper scenario as a TOML file whose `[controller] name` is asmc."""
    text = (ROOT / "scenarios" / "paper.toml").read_text(encoding="utf-8")
    assert '[controller]\nname = "pc"\n' in text
    path = tmp_path_factory.mktemp("asmc") / "paper-asmc.toml"
    path.write_text(text.replace('[controller]\nname = "pc"\n', '[controller]\nname = "asmc"\n'), encoding="utf-8")
    return path
