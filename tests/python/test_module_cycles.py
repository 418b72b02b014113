"""The module-circle check of `make lint` (scripts/module_cycles.py) finds
circles and forbidden layers, follows re-exports and ignores test code."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _checker():
    spec = importlib.util.spec_from_file_location("module_cycles", ROOT / "scripts" / "module_cycles.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["module_cycles"] = module
    spec.loader.exec_module(module)
    return module


def _crate(tmp_path: Path, files: dict[str, str]) -> Path:
    crate = tmp_path / "crate"
    for name, text in files.items():
        path = crate / "src" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return crate


@pytest.fixture
def checker(monkeypatch: pytest.MonkeyPatch, tmp_path: Path):
    module = _checker()
    monkeypatch.setattr(module, "ROOT", tmp_path)
    monkeypatch.setattr(module, "FORBIDDEN", [("crate", ("control",), ("model",), "layers")])
    return module


def test_two_siblings_naming_each_other_are_a_circle(checker, tmp_path: Path) -> None:
    crate = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\n",
            "a.rs": "use crate::b::{B, other::C};\npub struct A;\n",
            "b.rs": "pub mod other;\nuse super::a::A;\npub struct B;\n",
            "b/other.rs": "pub struct C;\n",
        },
    )
    assert checker.check(crate) == ["crate: crate: circle a <-> b"]


def test_a_longer_circle_through_a_reexport_is_found(checker, tmp_path: Path) -> None:
    crate = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\npub mod c;\npub use c::C;\n",
            "a.rs": "use crate::b::B;\npub struct A;\n",
            "b.rs": "use crate::C;\npub struct B;\n",
            "c.rs": "pub struct C;\nfn f() -> crate::a::A { crate::a::A }\n",
        },
    )
    assert checker.check(crate) == ["crate: crate: circle a <-> b <-> c"]


def test_test_code_comments_and_parents_are_not_dependencies(checker, tmp_path: Path) -> None:
    crate = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\npub struct Shared;\n",
            "a.rs": "use crate::b::B;\nuse crate::Shared;\npub struct A;\n",
            "b.rs": (
                "pub struct B;\n/// See [`crate::a::A`].\n// crate::a::A\n"
                "#[cfg(test)]\nmod tests {\n    use crate::a::A;\n    fn f() { let _ = A; }\n}\n"
                "#[cfg(test)]\nuse crate::a::A;\n"
            ),
        },
    )
    assert checker.check(crate) == []


def test_a_control_module_naming_a_model_one_is_refused(checker, tmp_path: Path) -> None:
    crate = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod control;\npub mod model;\n",
            "control/mod.rs": "pub mod pc;\n",
            "control/pc.rs": "use crate::model::plant::Plant;\n",
            "model/mod.rs": "pub mod plant;\n",
            "model/plant.rs": "pub struct Plant;\n",
        },
    )
    assert checker.check(crate) == ["crate: control::pc names model::plant (layers)"]

