"""Execute every notebook of the book, in parallel, into the cache that the book's build reads.

``make book`` runs this before ``jupyter-book build`` (``_config.yml``: ``execute_notebooks: cache``):
the cache is cleared first, so every build still runs every notebook, once, but on all cores
(jupyter-cache's ``local-parallel`` executor: one process per core, each notebook in its own
directory as the serial build would run it).  A notebook that fails stops the build here, with its
traceback.  Without ``make``, ``jupyter-book build .`` executes whatever the cache does not hold,
serially, as before (after a change to curvelib, clear ``_build/.jupyter_cache`` or use ``make book``).

Usage: ``python book/_ext/execute_notebooks.py [repository root]``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from jupyter_cache import get_cache
from jupyter_cache.executors import load_executor

#: Seconds per cell, as ``execute.timeout`` in ``_config.yml``.
TIMEOUT = 300


def main(root: str = ".") -> int:
    root = Path(root).resolve()
    cache = get_cache(root / "_build" / ".jupyter_cache")
    cache.clear_cache()
    # the largest notebooks first: the pool hands them out in this order
    notebooks = sorted((root / "book").glob("*.ipynb"), key=lambda p: p.stat().st_size, reverse=True)
    for path in notebooks:
        cache.add_nb_to_project(str(path))
    start = time.perf_counter()
    result = load_executor("local-parallel", cache).run_and_cache(timeout=TIMEOUT, allow_errors=False)
    failed = result.excepted + result.errored
    for uri in failed:
        record = cache.get_project_record(uri)
        print(f"\n{uri} failed:\n{record.traceback or '(no traceback: the executor itself failed)'}", file=sys.stderr)
    print(f"executed {len(result.succeeded)} of {len(notebooks)} notebooks in {time.perf_counter() - start:.0f} s "
          f"({os.cpu_count()} processes); {len(failed)} failed")
    return 1 if failed or len(result.succeeded) != len(notebooks) else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
