"""The Python examples of the README and the guide run as written (they must not rot)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_readme_python_example_runs(capsys):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README shows a Python example"
    exec(compile(blocks[0], "README.md", "exec"), {})
    printed = capsys.readouterr().out.split()
    assert printed[:3] == ["astar", "grid", "True"], printed


def test_the_gymnasium_tutorial_runs(capsys):
    """docs/tutorials/gymnasium.md: its Python block, Gymnasium's checker included."""
    text = (ROOT / "docs" / "tutorials" / "gymnasium.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1, "the tutorial shows one Python block"
    exec(compile(blocks[0], "gymnasium.md", "exec"), {})
    keys, steps = capsys.readouterr().out.rsplit("]", 1)
    assert "window" in keys and "goal" in keys, keys
    assert int(steps) >= 1
