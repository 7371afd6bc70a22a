"""dqverify: a verification suite and reference oracle for dual quaternion matrix equations.

The public Python API.  Names load on first use, so ``import dqverify.reports`` or
``import dqverify.symbolic`` pulls in only what that part needs.

Rooms (imports flow downward only; ``tests/test_layers.py`` enforces it):

==========================  =====================================================================
``dqverify.conventions``    component order, the i, j, k table, conjugation signs (pure Python)
``dqverify.schemas``        file contracts and the verdict vocabulary (pure Python)
``dqverify.symbolic``       exact algebra on SymPy
``dqverify.numeric``        tiers, quaternion and DQ matrices, solvers, the oracle corpus
``dqverify.proofs``         the claim registry: claims, checks, verdicts, the runner
``dqverify.reports``        results JSON -> HTML, LaTeX and PDF bytes (reads JSON only)
``dqverify.cli``            the ``dqverify`` command; nothing imports it
==========================  =====================================================================

``dqverify.authoring`` (``from dqverify import authoring``) is the claim-authoring API for papers
of one's own: claims, check builders, brute force, instance generators and predicates
(:mod:`dqverify.proofs.authoring`).

>>> import dqverify
>>> A = dqverify.DQMatrix.from_rows([[[1, 2, 0, 0, 0, 0, 0, 0]]], dqverify.EXACT)
>>> (A @ A).to_rows()
[[['-3', '4', '0', '0', '0', '0', '0', '0']]]
"""
from __future__ import annotations

import importlib

__version__ = "0.2.0"

#: public name -> module that defines it
_EXPORTS = {
    # matrices and tiers
    "QMatrix": "dqverify.numeric.matrices",
    "DQMatrix": "dqverify.numeric.matrices",
    "Tier": "dqverify.numeric.tiers",
    "FLOAT64": "dqverify.numeric.tiers",
    "EXACT": "dqverify.numeric.tiers",
    "mp_tier": "dqverify.numeric.tiers",
    "ball_tier": "dqverify.numeric.tiers",
    "tier_by_name": "dqverify.numeric.tiers",
    # quaternion linear algebra
    "quaternion_rank": "dqverify.numeric.qlinalg",
    "quaternion_pinv": "dqverify.numeric.qlinalg",
    "penrose_residuals": "dqverify.numeric.qlinalg",
    # solvers
    "solve_axyb": "dqverify.numeric.axyb",
    "solve_axyb_hermitian": "dqverify.numeric.axyb",
    "solve_axyb_structured": "dqverify.numeric.axyb_structured",
    "solve_dqsys": "dqverify.numeric.dqsys_solve",
    "solve_handeye_axxb": "dqverify.numeric.handeye",
    "solve_handeye_axyb": "dqverify.numeric.handeye",
    # the registry and checking
    "Claim": "dqverify.proofs.model",
    "Verdict": "dqverify.proofs.model",
    "CheckContext": "dqverify.proofs.model",
    "default_registry": "dqverify.proofs.registry",
    "check": "dqverify.proofs.runner",
    "results_document": "dqverify.proofs.runner",
    # the oracle
    "oracle_families": "dqverify.numeric.oracle",
    "build_oracle_family": "dqverify.numeric.oracle",
    "grade_vector": "dqverify.numeric.oracle",
    "oracle_array": "dqverify.numeric.oracle",
    # errors
    "InputError": "dqverify.errors",
}
#: public module name -> the module it is
_MODULES = {"authoring": "dqverify.proofs.authoring"}
_ALIASES = {"oracle_families": "FAMILIES", "build_oracle_family": "build_family", "oracle_array": "reference_array"}

__all__ = sorted([*_EXPORTS, *_MODULES]) + ["__version__"]


def __getattr__(name: str):
    if name in _MODULES:
        value = importlib.import_module(_MODULES[name])
        globals()[name] = value
        return value
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'dqverify' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), _ALIASES.get(name, name))
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | set(_MODULES))
