"""Paper dqsys, Section 1: the projector identities L_A = I - A^+A, R_A = I - AA^+.
"""
from __future__ import annotations

from dqverify.numeric.dqsys import (
    L,
    R,
    pinv,
    rank,
)
from dqverify.proofs.authoring import Check, Claim, Verdict, sampled_check

from .common import ETAS, matrices_record
from .instances import (
    low_rank_q,
)

__all__ = ["claims"]


# --- Section 1: the projector identities -----------------------------------------------------

def _projector_sample(rng, tally):
    m, n = (int(v) for v in rng.integers(1, 4, size=2))
    r = int(rng.integers(0, min(m, n) + 1))
    A = low_rank_q(rng, m, n, r)
    tally.add("rank deficient" if rank(A) < min(m, n) else "full rank")
    P = pinv(A)
    penrose = {"AXA = A": A @ P @ A == A, "XAX = X": P @ A @ P == P,
               "(AX)* = AX": (A @ P).H == A @ P, "(XA)* = XA": (P @ A).H == P @ A}
    for name, ok in penrose.items():
        if not ok:
            return {"part": f"the M-P inverse satisfies {name}", **matrices_record(A=A)}
    LA, RA = L(A), R(A)
    identities = {
        "L_A = L_A*": LA == LA.H, "L_A = L_A^2": LA == LA @ LA, "L_A = L_A^+": LA == pinv(LA),
        "R_A = R_A^2": RA == RA @ RA, "R_A = R_A*": RA == RA.H, "R_A = R_A^+": RA == pinv(RA),
    }
    for eta in ETAS:
        Ae = A.eta_conjugate(eta)
        identities[f"(L_A)^{eta}* = R_(A^{eta}*)"] = LA.eta_conjugate(eta) == R(Ae)
        identities[f"(R_A)^{eta}* = L_(A^{eta}*)"] = RA.eta_conjugate(eta) == L(Ae)
    for name, ok in identities.items():
        if not ok:
            return {"part": name, **matrices_record(A=A)}
    return None


def _section1() -> list[Claim]:
    return [Claim(
        id="dqsys:sec1/projectors", title="Section 1: the M-P equations and the projector identities",
        statement=r"$A^\dagger$ satisfies $AXA=A$, $XAX=X$, $(AX)^*=AX$, $(XA)^*=XA$, and $L_A=(L_A)^*=(L_A)^2="
                  r"L_A^\dagger$, $R_A=(R_A)^2=(R_A)^*=R_A^\dagger$, $(L_A)^{\eta*}=R_{A^{\eta*}}$, "
                  r"$(R_A)^{\eta*}=L_{A^{\eta*}}$.",
        expected=Verdict.CONFIRMED,
        reading="Unnumbered identities of the introduction, checked for quaternion A and each eta in {i, j, k}.",
        checks=(Check("exact, every eta", "exact",
                      sampled_check(_projector_sample, 60, 15, "exact", "dqsys:sec1",
                                    "quaternion A, m, n in 1..3, rank chosen 0..min(m, n)",
                                    required_kinds=("rank deficient", "full rank"))),))]


def claims() -> list[Claim]:
    return [*_section1()]
