"""Paper axyb, Section 4: Algorithms 4.1 and 4.3 in every tier (float64, mp, ball) against the exact solution.
"""
from __future__ import annotations

import numpy as np

from dqverify.numeric import FLOAT64, ball_tier, mp_tier
from dqverify.numeric.agreement import agreement_digits
from dqverify.numeric.axyb import (
    solve_axyb,
    solve_axyb_hermitian,
)
from dqverify.proofs.authoring import Check, Claim, Verdict, axyb_ground_truth, hermitian_ground_truth, sampled_check

from .instances import axyb_instance, hermitian_instance, instance_record
from .theorems import printed_formula_7_sample, thm36_11_sample, thm36_11_witness

__all__ = ['claims']

# --- Algorithms 4.1 and 4.3 in every tier ------------------------------------------------------

#: (label in the tallies, tier, decimal digits its answer must agree to: float64 8, mp its 40 less
#: 10; a ball must enclose the exact answer instead)
_TIERS = (("float64", FLOAT64, 8), ("mp", mp_tier(40), 30), ("ball", ball_tier(200), None))


def _tiers_sample(hermitian: bool):
    def sample(rng, tally):
        wanted = sum(tally.counts.get(k, 0) for k in ("consistent", "inconsistent (least squares)")) % 2 == 0
        if hermitian:
            A, B, C = hermitian_instance(rng, tally, consistent=wanted, deficient=not wanted)
            exact = solve_axyb_hermitian(A, B, C)
            truth = hermitian_ground_truth(A, B, C)["minimal"]
        else:
            A, B, C = axyb_instance(rng, tally, max_size=2, consistent=wanted)
            exact = solve_axyb(A, B, C)
            truth = axyb_ground_truth(A, B, C)["minimal"]
        tally.add("consistent" if exact.consistent else "inconsistent (least squares)")
        record = instance_record(A, B, C)
        z = np.vstack([exact.X.vec_rows().psi_c(), exact.Y.vec_rows().psi_c()])
        if not (z == truth).all():
            return {"part": "exact tier equals the brute-force minimal-norm solution", **record}
        solver = solve_axyb_hermitian if hermitian else solve_axyb
        for label, tier, needed in _TIERS:
            other = solver(A.to_tier(tier), B.to_tier(tier), C.to_tier(tier))
            if tier.encloses:
                for ours, ref in ((other.X, exact.X), (other.Y, exact.Y)):
                    for ball, value in zip(ours.data.flat, ref.data.flat):
                        if not tier.contains(ball, value):
                            return {"part": "ball tier encloses the exact solution", **record}
                continue
            digits = min(agreement_digits(other.X, exact.X), agreement_digits(other.Y, exact.Y))
            tally.counts.setdefault(f"min digits {label}", 99)
            tally.counts[f"min digits {label}"] = min(tally.counts[f"min digits {label}"], int(digits))
            if digits < needed:
                return {"part": f"{tier.describe()} agrees with exact to {needed} digits", **record,
                        "digits": digits}
        return None
    return sample


def _algorithms() -> list[Claim]:
    return [
        Claim(id="axyb:alg4.1", title="Algorithm 4.1: the minimal F^R-norm solution via (5) and (7)",
              statement=r"Steps: fix $\psi$; compute $A\otimes I_p$, $I_m\otimes B^H$; form $[U\ V]$ of Theorem 3.5; "
                        r"if (5) holds, output (7).",
              expected=Verdict.REFUTED, uses=("axyb:thm3.5",),
              reading="The algorithm forms [U V] as printed in Theorem 3.5, so it inherits the N1 sign.",
              checks=(Check("Algorithm 4.1 as printed solves consistent equations", "exact",
                            sampled_check(printed_formula_7_sample, 20, 5, "exact", "axyb:alg4.1",
                                          "m, n, p in 1..3, C = AX0 - Y0B")),)),
        Claim(id="axyb:alg4.1/corrected", title="Algorithm 4.1 with the corrected V, in every tier",
              statement=r"Algorithm 4.1 with $[U\ V]$ of Theorem 3.5 (corrected) returns the minimal $F^R$-norm "
                        r"solution, and the least-squares minimal-norm solution when (5) fails.",
              form="corrected", expected=Verdict.CONFIRMED, uses=("axyb:thm3.5/corrected",),
              checks=(Check("exact = brute force; float64, mp(40), ball(200) agree", "exact",
                            sampled_check(_tiers_sample(False), 16, 6, "exact", "axyb:alg4.1/corrected",
                                          "m, n, p in 1..2 (mp SVD cost); float64 needs 8 digits, mp 30, ball must enclose",
                                          required_kinds=("consistent", "inconsistent (least squares)"))),)),
        Claim(id="axyb:alg4.3", title="Algorithm 4.3: the minimal F^R-norm Hermitian solution via (9) and (11)",
              statement=r"Steps: fix $\psi$; compute $A\otimes I_n$, $I_n\otimes B^H$; form $[U\mathcal H_D\ V\mathcal H_D]$; "
                        r"if (9) holds, output (11).",
              expected=Verdict.REFUTED, uses=("axyb:thm3.6",),
              reading="The algorithm outputs (11), so it inherits the non-minimality of (11).",
              checks=(Check("Algorithm 4.3 output is F^R-minimal", "exact",
                            sampled_check(thm36_11_sample, 12, 4, "exact", "axyb:alg4.3",
                                          "n = 2, rank-deficient, consistent")),
                      Check("Algorithm 4.3 output on a constructed instance", "exact", thm36_11_witness,
                            "The constructed counterexample of Theorem 3.6 (11).")),),
        Claim(id="axyb:alg4.3/corrected", title="Algorithm 4.3 with the F^R-minimal formula, in every tier",
              statement=r"Algorithm 4.3 with (11) replaced by $z=(MP)^\dagger\psi^c(V_r(C))$ returns the minimal "
                        r"$F^R$-norm Hermitian solution (least squares when (9) fails).",
              form="corrected", expected=Verdict.CONFIRMED, uses=("axyb:thm3.6/corrected",),
              checks=(Check("exact = brute force; float64, mp(40), ball(200) agree", "exact",
                            sampled_check(_tiers_sample(True), 12, 6, "exact", "axyb:alg4.3/corrected",
                                          "n in 1..2; float64 needs 8 digits, mp 30, ball must enclose",
                                          required_kinds=("consistent", "inconsistent (least squares)"))),)),
    ]




def claims() -> list[Claim]:
    return [*_algorithms()]
