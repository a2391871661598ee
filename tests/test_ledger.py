"""The verification ledger: every listed statement has a check that runs and cites real tests and pages."""

import ast
import re
from pathlib import Path

import pytest

from curvelib import verification

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT.parent / "shared" / "paper" / "soliton-solutions.tex"


@pytest.fixture(scope="module")
def ledger():
    return verification.run_ledger()


def test_every_check_runs_and_has_the_expected_status(ledger):
    failed = [(e.label, e.expect, e.result.status, e.result.figure) for e in ledger if not e.passed]
    assert not failed, failed


def _test_functions(path):
    tree = ast.parse((ROOT / path).read_text())
    return {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}


def test_cited_tests_and_notebooks_exist():
    toc = (ROOT / "_toc.yml").read_text()
    for entry in verification.LEDGER:
        assert entry.tests, f"{entry.label} cites no test"
        for test_id in entry.tests:
            path, name = test_id.split("::")
            assert name in _test_functions(path), f"{entry.label}: {test_id} does not exist"
        if entry.notebook:
            assert (ROOT / "book" / f"{entry.notebook}.ipynb").exists(), entry.notebook
            assert f"book/{entry.notebook}" in toc, f"{entry.notebook} is not in the table of contents"


def test_ledger_covers_the_labelled_statements_of_the_paper():
    """Every lemma/theorem/corollary/example/remark/figure label of Sections 2-7 and App. B is in the ledger."""
    if not PAPER.exists():
        pytest.skip(f"the paper is not at {PAPER}")
    tex = PAPER.read_text()
    body = tex[tex.index(r"\section{A first order metric"):]
    appendix_a = body[body.index(r"\section{Smoothness of the arc length"):body.index(r"\section{The cometric on the space")]
    body = body.replace(appendix_a, "")
    labels = set(re.findall(r"\\label\{((?:def|thm|lem|cor|rem|ex|fig):[^}]*)\}", body))
    covered = set()
    for entry in verification.LEDGER:
        covered |= set(re.findall(r"(?:def|thm|lem|cor|rem|ex|fig):[\w:]+", entry.label))
    missing = labels - covered - set(verification.NOT_COMPUTABLE) - {"thm:p:mom", "thm:p:cometric"}
    assert not missing, f"labels without a ledger row or a reason: {sorted(missing)}"
