"""The verification ledger's data (book/ledger.yml) against the tests, the book and the paper.

The checks themselves run in ``python -m curvelib.verification`` (``make check``, ``make test``),
once; here: that every row cites tests that exist and a chapter of the book, names mutants that
exist, and that the ledger covers every theorem-like environment of the paper by its printed
number, with the label -> number table (book/paper_numbers.yml) checked against the LaTeX source.
"""

import ast
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import curvelib as cl
from curvelib.verification import load_ledger
from curvelib.verification.mutants import MUTANTS

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT.parent / "shared" / "paper" / "soliton-solutions.tex"
ENVIRONMENTS = ("theorem", "result", "lemma", "corollary", "definition", "remark", "example")


@pytest.fixture(scope="module")
def ledger():
    return load_ledger(ROOT / "book" / "ledger.yml")


def _test_functions(path):
    tree = ast.parse((ROOT / path).read_text())
    return {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}


def test_cited_tests_chapters_and_mutants_exist(ledger):
    toc = (ROOT / "_toc.yml").read_text()
    names = {m.name for m in MUTANTS}
    for entry in ledger.entries:
        if entry.check is None:
            assert entry.expect == "pending" and entry.pending, f"{entry.key}: a row without a check must say why"
            continue
        assert entry.tests, f"{entry.key} cites no test"
        assert entry.mutants, f"{entry.key} names no mutant of its statement"
        assert set(entry.mutants) <= names, f"{entry.key}: unknown mutants {set(entry.mutants) - names}"
        for test_id in entry.tests:
            path, name = test_id.split("::")
            assert name in _test_functions(path), f"{entry.key}: {test_id} does not exist"
        assert (ROOT / "book" / f"{entry.chapter}.ipynb").exists(), entry.chapter
        assert f"book/{entry.chapter}" in toc, f"{entry.chapter} is not in the table of contents"


def paper_environments(tex):
    """``[(printed number, label or None)]`` for every numbered theorem-like environment and figure.

    The preamble makes every environment share the subsection counter (``\\newaliascnt``), so the
    k-th environment of section s is "s.k"; sections after ``\\appendix`` are lettered.
    """
    tex = tex[tex.index(r"\begin{document}"):]
    pattern = (r"\\(section)(\*?)\{|\\(appendix)\b|\\begin\{(" + "|".join(ENVIRONMENTS) + r"|figure)\}"
               r"|\\label\{([^}]*)\}")
    section, appendix, k, figure, found, last = 0, False, 0, 0, [], None
    for m in re.finditer(pattern, tex):
        if m.group(1):
            if not m.group(2):
                section, k = section + 1, 0
            last = None
        elif m.group(3):
            appendix, section = True, 0
        elif m.group(4) == "figure":
            figure += 1
            last = [f"Figure {figure}", None]
            found.append(last)
        elif m.group(4):
            k += 1
            name = chr(ord("A") + section - 1) if appendix else str(section)
            last = [f"{m.group(4).capitalize()} {name}.{k}", None]
            found.append(last)
        elif m.group(5) and last is not None and last[1] is None:
            last[1] = m.group(5)
    return [tuple(x) for x in found]


@pytest.fixture(scope="module")
def environments():
    if not PAPER.exists():
        pytest.skip(f"the paper is not at {PAPER}")
    return paper_environments(PAPER.read_text())


def test_paper_numbers_table_matches_the_latex_source(environments):
    table = yaml.safe_load((ROOT / "book" / "paper_numbers.yml").read_text())["labels"]
    from_tex = {label: number for number, label in environments if label}
    wrong = {label: (number, from_tex.get(label)) for label, number in table.items()
             if not label.startswith("sec:") and from_tex.get(label) != number}
    assert not wrong, f"label: (table, LaTeX) disagree: {wrong}"
    assert set(from_tex) <= set(table), f"labels missing from the table: {set(from_tex) - set(table)}"


def test_ledger_covers_every_environment_of_the_paper(ledger, environments):
    """Every theorem-like environment and figure, labelled or not, has a row or a reason (Sections 2-7, A, B)."""
    covered = ({re.sub(r" \(.*\)$", "", p) for e in ledger.entries if not e.own for p in e.paper}
               | set(ledger.not_computable))
    missing = [number for number, _ in environments if number not in covered]
    assert not missing, f"statements without a ledger row or a reason: {missing}"
    unknown = covered - {number for number, _ in environments}
    assert not unknown, f"ledger rows for statements the paper does not have (mark the book's own with own: true): {unknown}"


def test_every_mutant_applies_to_the_current_source():
    """Each mutant's target occurs exactly once in its file (a moved target would fail only in the slow suite)."""
    from curvelib.verification.mutants import MUTANTS, PACKAGE

    counts = {m.name: (PACKAGE / m.path).read_text().count(m.old) for m in MUTANTS}
    assert all(n == 1 for n in counts.values()), {k: n for k, n in counts.items() if n != 1}
    assert len({m.name for m in MUTANTS}) == len(MUTANTS)


def test_a_mutant_of_a_compiled_function_recompiles_the_kernels_that_call_it(tmp_path):
    """numba's cache of a kernel does not see a change in another file: a mutant of curvelib/_compiled.py's _argsort
    (which best_angle of the matching kernels calls) must reach the copy without the cached code of the matching
    kernels that call it (seen: a broken _argsort passed the kernels' test with the copied cache, failed it without),
    and with that of the others; a mutant of a kernel that no other file calls keeps every other file's caches."""
    from curvelib.verification.mutants import PACKAGE, Mutant, apply_mutant, cached_kernel, compiled_importers

    assert compiled_importers("_compiled.py") == ["planar/_compiled_matching.py"]
    assert compiled_importers("_compiled_geodesic.py") == ["_compiled_elastic.py"]
    assert compiled_importers("planar/_compiled_stiefel.py") == []
    t = np.linspace(0, 2 * np.pi, 13)[:-1]
    c = np.stack([np.cos(t), np.sin(t) + 0.2 * np.cos(2 * t)], 1)
    cl.distance(c, 1.1 * c[:10], modulo_rotations=True, modulo_reparametrization=True)     # the caches exist
    cached = sorted(p.name for p in (PACKAGE / "planar/__pycache__").glob("_compiled_matching.*.nb[ci]"))
    assert cached
    broken_sort = Mutant("argsort-skips-the-root", "the heap built without its root", "_compiled.py",
                         "for root in range(n // 2 - 1, -1, -1):", "for root in range(n // 2 - 1, 0, -1):")
    callers = ("_argsort", "best_angle", "path_value", "crossings_matching", "follow", "polish_starts", "screen_share")
    without_callers = [n for n in cached if cached_kernel(n) not in callers]
    assert 0 < len(without_callers) < len(cached)
    by_name = {m.name: m for m in MUTANTS}
    for mutant, kept in ((broken_sort, without_callers), (by_name["sweep-kernel-drops-reflection"], cached)):
        root = apply_mutant(mutant, tmp_path / mutant.name)
        assert sorted(p.name for p in (root / "curvelib/planar/__pycache__").glob("_compiled_matching.*.nb[ci]")) \
            == kept, mutant.name


def test_a_mutant_of_a_kernel_recompiles_it_and_its_callers_only():
    """numba stamps a file's caches with the whole file: a mutant of one kernel keeps the cached code of the file's
    other kernels (restamped), but not of the mutated one, of the kernels that call it (their machine code holds it)
    or that read a changed constant, however indirectly; a statement that binds no name makes all stale."""
    from curvelib.verification.mutants import stale_definitions

    source = (
        "import math\n"
        "K = 2.0\n"
        "H = K * 3\n"
        "@jit\ndef leaf(x):\n    return x + 1\n"
        "@jit\ndef middle(x):\n    return leaf(x) * 2\n"
        "@jit\ndef top(x):\n    return middle(x) - 1\n"
        "@jit\ndef scaled(x):\n    return H * x\n"
        "@jit\ndef alone(x):\n    return math.sqrt(x)\n")
    assert stale_definitions(source, source.replace("x + 1", "x + 2")) == {"leaf", "middle", "top"}
    assert stale_definitions(source, source.replace("K = 2.0", "K = 2.5")) == {"K", "H", "scaled"}
    assert stale_definitions(source, source.replace("leaf(x) * 2", "leaf(x) * 3")) == {"middle", "top"}
    assert stale_definitions(source, source.replace("math.sqrt", "math.exp")) == {"alone"}
    assert stale_definitions(source, source + "if K:\n    pass\n") is None


def test_a_mutants_copy_keeps_the_fresh_kernels_and_drops_the_stale(tmp_path):
    """A mutant of one matching kernel (curvelib/planar/_compiled_matching.py): in the copy, the kernels it leaves
    as they were keep their caches, stamped for the mutated file (numba loads them there), and the mutated kernel and
    its callers have none."""
    import hashlib

    from numba.core.caching import IndexDataCacheFile

    from curvelib.verification.mutants import apply_mutant, cached_kernel

    t = np.linspace(0, 2 * np.pi, 13)[:-1]
    c = np.stack([np.cos(t), np.sin(t) + 0.2 * np.cos(2 * t)], 1)
    cl.distance(c, 1.1 * c[:10], modulo_rotations=True, modulo_reparametrization=True)     # the caches exist
    mutant = {m.name: m for m in MUTANTS}["cell-sign-fixed"]                # in cell_weights, which screen_runs calls
    root = apply_mutant(mutant, tmp_path)
    cache = root / "curvelib/planar/__pycache__"
    stamp = hashlib.sha256((root / "curvelib" / mutant.path).read_bytes()).digest()
    indexes = {cached_kernel(p.name): p.name[:-len(".nbi")]
               for p in cache.glob("_compiled_matching.*.nbi")}
    assert "cell_weights" not in indexes and "screen_runs" not in indexes
    assert {"polish_columns", "band_columns", "straight_angles", "path_value"} <= indexes.keys()
    assert all(IndexDataCacheFile(str(cache), base, stamp)._load_index() for base in indexes.values())
    data = {p.name.rsplit(".", 2)[0] for p in cache.glob("_compiled_matching.*.nbc")}
    assert data == set(indexes.values())


def test_a_mutant_runs_the_rows_that_call_its_function(ledger):
    """The mutant suite's row selection: traced on three rows, a mutant inside a function is run on the rows
    that call it and on no other; one outside every function (module level) on all of them."""
    from curvelib.verification.mutants import Mutant, rows_that_see, trace_ledger

    keys = ["Lemma 2.7, Lemma 3.2", "Lemma 4.6, Corollary 4.7", "Example 4.9"]
    entries = [e for e in ledger.entries if e.key in keys]
    coverage = trace_ledger(entries)
    assert all(e.passed for e in entries)
    by_name = {m.name: m for m in MUTANTS}
    assert rows_that_see(by_name["pair-momentum-dtheta"], coverage) == ["Lemma 4.6, Corollary 4.7"]
    assert rows_that_see(by_name["winding-orientation"], coverage) == ["Example 4.9"]
    assert "Lemma 2.7, Lemma 3.2" in rows_that_see(by_name["Ds^-1-off-by-one"], coverage)
    module_level = Mutant("module-level", "a module-level constant", "_routes.py", "EXHAUSTIVE_UP_TO = 12",
                          "EXHAUSTIVE_UP_TO = 11")
    assert rows_that_see(module_level, coverage) == keys
