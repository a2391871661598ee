"""Verification of the paper's computable statements: checks, the ledger, and a mutant suite.

- :mod:`~curvelib.verification.dense`: dense references from the definitions (tests and book use them).
- :mod:`~curvelib.verification.checks`: one check per statement, returning a :class:`Check`.
- :mod:`~curvelib.verification.ledger`: reads the ledger's data (``book/ledger.yml``) and runs it.
- :mod:`~curvelib.verification.mutants`: deliberate bugs, applied to temporary copies, that the
  checks and the cited tests must catch.

From the command line (in the repository)::

    python -m curvelib.verification            # run the ledger, print it, exit 1 on a wrong status
    python -m curvelib.verification --mutants  # also run every mutant, print the kill matrix
"""

from .checks import CHECKS, Check
from .dense import (
    dense_cometric_weights,
    dense_d_s,
    dense_momentum_matrix,
    difference_matrix,
    extended_cometric_steps,
    hamiltonian_hessian,
    lstsq_inverse,
    mass_matrix,
    penrose_residuals,
    random_polygon,
)
from .ledger import Entry, Ledger, format_table, load_ledger, run_ledger

__all__ = ["CHECKS", "Check", "Entry", "Ledger", "load_ledger", "run_ledger", "format_table",
           "random_polygon", "difference_matrix", "dense_d_s", "dense_momentum_matrix", "dense_cometric_weights",
           "lstsq_inverse", "mass_matrix", "hamiltonian_hessian", "penrose_residuals", "extended_cometric_steps"]


def __getattr__(name):
    # The checks by their function names (verification.check_metric() and so on), for the notebooks.
    if name.startswith("check_") and name[len("check_"):] in CHECKS:
        return CHECKS[name[len("check_"):]]
    raise AttributeError(f"module 'curvelib.verification' has no attribute {name!r}")
