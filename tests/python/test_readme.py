"""Every ```python and ```sh block of README.md runs as written.

Each block is its own test case, executed with ``exec`` in a fresh
namespace, in a temporary working directory that holds a link to the
repository's ``scenarios/`` (so a block may name ``scenarios/*.toml``) and
receives whatever the block writes (``out/...``). Tracebacks point at the
block's lines in README.md.
"""

from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"

# What a block may read from the working directory, linked into the temporary one.
NEEDED = ("scenarios",)

_FENCE = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.MULTILINE | re.DOTALL)
_SHELL = re.compile(r"^```sh[ \t]*\n(.*?)^```[ \t]*$", re.MULTILINE | re.DOTALL)


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(first line number in the file, code) of each ```python block."""
    blocks = []
    for m in _FENCE.finditer(text):
        line = text.count("\n", 0, m.start(1)) + 1
        blocks.append((line, m.group(1)))
    return blocks


BLOCKS = python_blocks(README.read_text(encoding="utf-8"))


def _id(index: int, code: str) -> str:
    first = next((ln.strip() for ln in code.splitlines() if ln.strip()), "")
    return f"{index}: {first}"


def test_readme_has_python_blocks():
    assert BLOCKS, "README.md has no ```python block"


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    for name in NEEDED:
        source, link = ROOT / name, tmp_path / name
        try:
            link.symlink_to(source, target_is_directory=source.is_dir())
        except OSError:  # no symlinks here: copy
            if source.is_dir():
                shutil.copytree(source, link)
            else:
                shutil.copy2(source, link)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")  # headless, if pyplot is not imported yet
    yield tmp_path
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")


@pytest.mark.parametrize(
    ("line", "code"), BLOCKS, ids=[_id(i, code) for i, (_, code) in enumerate(BLOCKS)]
)
def test_readme_block_runs(line, code, workdir):
    # Pad with blank lines so that line numbers in a traceback are README.md's.
    source = "\n" * (line - 1) + code
    exec(compile(source, str(README), "exec"), {"__name__": "__readme__"})


def shell_blocks(text: str) -> list[tuple[int, str]]:
    """(first line number, commands) of each ```sh block but the one of the
    two set-up commands (`make paper`, `make test`: what runs this test)."""
    blocks = []
    for m in _SHELL.finditer(text):
        if re.search(r"^make ", m.group(1), re.MULTILINE):
            continue
        blocks.append((text.count("\n", 0, m.start(1)) + 1, m.group(1)))
    return blocks


SHELL_BLOCKS = shell_blocks(README.read_text(encoding="utf-8"))


def test_readme_has_a_command_line_block():
    assert SHELL_BLOCKS and any("quadsmc " in code for _, code in SHELL_BLOCKS)


@pytest.mark.parametrize(
    ("line", "code"), SHELL_BLOCKS, ids=[_id(i, code) for i, (_, code) in enumerate(SHELL_BLOCKS)]
)
def test_readme_shell_block_runs(line, code):
    """The block as a user types it after `make paper`, from the
    repository's root (its outputs go to out/, which git ignores), every
    command's exit status checked (`set -e`)."""
    import subprocess

    done = subprocess.run(["bash", "-euo", "pipefail", "-c", code], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, (
        f"README.md line {line}: exit {done.returncode}\n{done.stderr[-2000:]}")
