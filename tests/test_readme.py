"""The Python examples of the README run as written and print what their comments promise."""

import re
from pathlib import Path

import pytest

BLOCKS = re.findall(r"```python\n(.*?)```", (Path(__file__).resolve().parents[1] / "README.md").read_text(), re.S)

# Each example prints the status of what it computed: a geodesic that reached its final time, a
# Fréchet mean whose iteration converged.  A wrong status (a collapse, an iteration that ran out)
# or a NaN fails the example.
EXPECTED = ["completed", "converged", "converged", "completed"]


def test_every_example_has_an_expectation():
    assert len(BLOCKS) == len(EXPECTED)


@pytest.mark.parametrize(("code", "expected"), list(zip(BLOCKS, EXPECTED)))
def test_readme_example_runs(code, expected, tmp_path):
    """Each block as a script of its own, with worker processes spawned as on macOS and Windows (a pool made
    outside ``if __name__ == "__main__":`` fails there)."""
    import subprocess
    import sys

    script = tmp_path / "example.py"
    script.write_text(code)
    run = ("import multiprocessing, runpy, sys; multiprocessing.set_start_method('spawn', force=True); "
           "runpy.run_path(sys.argv[1], run_name='__main__')")
    done = subprocess.run([sys.executable, "-c", run, str(script)], capture_output=True, text=True, timeout=600,
                          env={**__import__("os").environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr[-2000:]
    assert expected in done.stdout
    assert "nan" not in done.stdout.lower()
