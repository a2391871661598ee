"""The Python examples of the README run as written."""

import re
from pathlib import Path

import pytest

BLOCKS = re.findall(r"```python\n(.*?)```", (Path(__file__).resolve().parents[1] / "README.md").read_text(), re.S)


@pytest.mark.parametrize("code", BLOCKS)
def test_readme_example_runs(code, capsys):
    exec(compile(code, "README.md", "exec"), {})
    assert "completed" in capsys.readouterr().out
