"""Paper sdqo, Sections 3-4: Proposition 3.1, its converse, Theorem 4.1, formulas (15)-(21).

Findings:

* Proposition 3.1 fails as printed.  QOPI (16) ignores whether a standard part admits a dual
  part meeting the constraints, so the standard part of an SDQO optimum need not solve QOPI.
  Replayable instance over real dual numbers: minimize f^(x^) = x^ subject to
  h^(x^) = x^2 (x^ - 1) + eps = 0.  x = 0 is the QOPI optimum, but h^(0 + eps x_d) = eps != 0
  for every x_d, so the SDQO optimum is x^ = 1 - eps.  ``prop3.1/corrected`` restricts QOPI to
  standard parts that admit a feasible dual part.
* (18) prints the equality constraint as h_j(x^I + eps x_d) = 0, i.e. its standard part, so the
  dual part of the equality constraints is dropped; read literally, x^_I may even be infeasible.
"""
from __future__ import annotations

import sympy

from dqverify.proofs.authoring import (
    Check, CheckContext, CheckResult, Claim, Tally, Verdict, random_sdqo_model as random_model, sampled_check,
)

__all__ = ["claims"]

_EPS_INSTANCE = "minimize x^ subject to x^^2 (x^ - 1) + eps = 0 over real dual numbers x^ = x + eps x_d"


def _polynomial_counterexample(context: CheckContext) -> CheckResult:
    """Exact: feasible set of the SDQO and the QOPI optimum, by solving the polynomial systems."""
    x, xd = sympy.symbols("x x_d", real=True)
    h_std = x**2 * (x - 1)
    h_dual = sympy.diff(h_std, x) * xd + 1                    # dual part of h(x + eps x_d) + eps
    roots = sorted(sympy.solve(h_std, x))
    feasible = []
    for root in roots:
        for solution in sympy.solve(h_dual.subs(x, root), xd, dict=True):
            feasible.append((root, solution[xd]))
        if not sympy.solve(h_dual.subs(x, root), xd) and h_dual.subs(x, root).free_symbols == set():
            pass                                               # no dual part works at this root
    sdqo_optimum = min(feasible)                              # f^ = x^: lexicographic = the total order
    qopi_optimum = min(roots)                                 # f = x over h(x) = 0
    evidence = {"instance": _EPS_INSTANCE, "roots of h": [str(r) for r in roots],
                "feasible dual quaternions": [f"{r} + ({d}) eps" for r, d in feasible],
                "SDQO optimum": f"{sdqo_optimum[0]} + ({sdqo_optimum[1]}) eps", "QOPI optimum": str(qopi_optimum)}
    if sdqo_optimum[0] != qopi_optimum:
        counter = {"part": "x^opt is a global optimal solution of QOPI", **evidence}
        return CheckResult("refuted", "one explicit instance, decided exactly with SymPy", "symbolic", evidence,
                           counter, 1, "the standard part of the SDQO optimum does not solve QOPI")
    return CheckResult("confirmed", "one explicit instance", "symbolic", evidence, None, 1)


def _prop31_sample(corrected: bool):
    def sample(rng, tally: Tally):
        model = random_model(rng)
        optima = model.sdqo_optima()
        if not optima:
            tally.add("SDQO infeasible")
            return None
        tally.add("SDQO solvable")
        x_opt, xd_opt = optima[0]
        if corrected:
            # QOPI': standard parts that admit a feasible dual part
            admissible = [x for x in model.xs if any(model.feasible(x, xd) for xd in model.xds)]
            best = min(model.f[x] for x in admissible)
            first = model.f[x_opt] == best
        else:
            first = x_opt in model.qopi_optima()
        second = xd_opt in model.dual_problem_optima(x_opt)
        if not first:
            tally.add("x^opt not optimal for QOPI")
            return {"part": "x^opt solves QOPI" + ("'" if corrected else ""), "model": model.as_record(),
                    "SDQO optimum": [x_opt, xd_opt], "QOPI optima": model.qopi_optima()}
        if not second:
            return {"part": "x_d^opt solves QOPII (17)", "model": model.as_record(), "SDQO optimum": [x_opt, xd_opt]}
        return None
    return sample


def _converse_witness(reading: str):
    def run(context: CheckContext) -> CheckResult:
        rng = context.rng("sdqo:prop3.1/converse", reading)
        for trial in range(2000):
            model = random_model(rng)
            sdqo = model.sdqo_optima()
            for x in model.qopi_optima():
                for xd in model.dual_problem_optima(x, dual_equality=(reading == "(h_j)_d")):
                    if (x, xd) not in sdqo:
                        witness = {"model": model.as_record(), "x^I": x, "x_d^I": xd, "SDQO optima": sdqo,
                                   "feasible": model.feasible(x, xd), "reading of (18)": reading}
                        return CheckResult("proved", f"existence shown by a witness (finite model, trial {trial})",
                                           "exact", witness, None, trial + 1)
        return CheckResult("inconclusive", "no witness in 2000 random finite models", "exact", {}, None, 2000,
                           "no witness found")
    return run


def _thm41_sample(rng, tally: Tally):
    model = random_model(rng, equality_only=True)
    stage = model.two_stage()
    sdqo = model.sdqo_optima()
    if not stage:
        tally.add("(21) has no solution" + (" although (19) has one" if sdqo else ""))
        return None
    tally.add("(21) solvable")
    for point in stage:
        if point not in sdqo:
            return {"part": "a global optimum of (21) is a global optimum of (19)", "model": model.as_record(),
                    "(21) optimum": list(point), "(19) optima": sdqo}
    return None


def claims() -> list[Claim]:
    scope_note = ("Finite models keep exactly the structure the statement uses: standard parts depend on x only, "
                  "dual parts on (x, x_d), and dual numbers compare in the paper's total order (lexicographic).")
    return [
        Claim(id="sdqo:prop3.1", title="Proposition 3.1: an SDQO optimum gives optima of QOPI and QOPII",
              statement=r"If $\hat{\mathbf x}^{opt}=\mathbf x^{opt}+\epsilon\mathbf x_d^{opt}$ is a global optimum of SDQO "
                        r"(15), then $\mathbf x^{opt}$ is a global optimum of QOPI (16) and $\mathbf x_d^{opt}$ of QOPII (17).",
              expected=Verdict.REFUTED, reading=scope_note,
              checks=(Check("explicit polynomial instance", "symbolic", _polynomial_counterexample,
                            "x^ real dual number; h^(x^) = x^2 (x - 1) + eps."),
                      Check("random finite models", "exact",
                            sampled_check(_prop31_sample(False), 300, 100, "exact", "sdqo:prop3.1",
                                          "finite models, 3 standard x 3 dual values, one inequality and one "
                                          "equality constraint")))),
        Claim(id="sdqo:prop3.1/corrected", title="Proposition 3.1, corrected: QOPI over dual-feasible standard parts",
              statement=r"If $\hat{\mathbf x}^{opt}$ is a global optimum of SDQO, then $\mathbf x^{opt}$ minimizes $f$ over the "
                        r"standard parts $\mathbf x$ that admit some $\mathbf x_d$ with $\mathbf x+\epsilon\mathbf x_d$ feasible, "
                        r"and $\mathbf x_d^{opt}$ is a global optimum of QOPII (17).", form="corrected",
              expected=Verdict.CONFIRMED, reading=scope_note,
              checks=(Check("random finite models", "exact",
                            sampled_check(_prop31_sample(True), 300, 100, "exact", "sdqo:prop3.1",
                                          "finite models, 3 x 3 values, inequality and equality constraints",
                                          required_kinds=("SDQO solvable",))),)),
        Claim(id="sdqo:prop3.1/converse", title="Proposition 3.1: the stated failure of the converse",
              statement=r"If $\mathbf x^I$ solves QOPI and $\mathbf x^I_d$ solves QOPIII (18), "
                        r"$\hat{\mathbf x}_I=\mathbf x^I+\epsilon\mathbf x^I_d$ may not be a global optimum of SDQO.",
              expected=Verdict.PROVED,
              reading="An existence statement, proved by a witness, under both readings of (18): as printed (the "
                      "equality constraint h_j, i.e. only its standard part) and with (h_j)_d.",
              checks=(Check("witness, (18) as printed", "exact", _converse_witness("h_j as printed")),
                      Check("witness, (18) with (h_j)_d", "exact", _converse_witness("(h_j)_d")))),
        Claim(id="sdqo:thm4.1", title="Theorem 4.1: the two-stage solution of EQSDQO",
              statement=r"If $L^I$ is the optimal value of EQQOPI (20) and $(\mathbf x^{opt},\mathbf x_d^{opt})$ a global "
                        r"optimum of EQQOPII (21), then $\mathbf x^{opt}+\epsilon\mathbf x_d^{opt}$ is a global optimum of (19).",
              expected=Verdict.CONFIRMED,
              reading=scope_note + " (21) prints a stray 'i in I_opt' (EQSDQO has no inequality constraints); ignored. "
                      "The tally also counts models where (21) has no solution although (19) has one: the theorem "
                      "is then silent, and the two-stage method does not find the optimum.",
              checks=(Check("random finite models", "exact",
                            sampled_check(_thm41_sample, 300, 100, "exact", "sdqo:thm4.1",
                                          "finite equality-constrained models, 3 x 3 values",
                                          required_kinds=("(21) solvable",))),)),
    ]
