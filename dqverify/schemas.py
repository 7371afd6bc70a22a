"""The file contracts and the verdict vocabulary: one copy, pure Python, shared by every layer.

Other tools depend on these identifiers (DESIGN.md, "File and command contracts"); a change of
shape gets a new version number.
"""

__all__ = ["RESULTS_SCHEMA", "PROBLEM_SCHEMA", "SOLUTION_SCHEMA", "VECTORS_SCHEMA", "CANDIDATE_SCHEMA",
           "HANDEYE_SCHEMA", "MANIFEST_SCHEMA", "PEERS_SCHEMA", "VERDICTS", "VERDICT_MEANING"]

RESULTS_SCHEMA = "dqverify.results/1"
PROBLEM_SCHEMA = "dqverify.problem/1"
SOLUTION_SCHEMA = "dqverify.solution/1"
VECTORS_SCHEMA = "dqverify.vectors/1"
CANDIDATE_SCHEMA = "dqverify.candidate/1"
HANDEYE_SCHEMA = "dqverify.handeye/1"
MANIFEST_SCHEMA = "dqverify.manifest/1"       # `dqverify list --json`; docs/claims-manifest.schema.json
PEERS_SCHEMA = "dqverify.peers/1"             # `dqverify oracle peers --json`; docs/peers.schema.json

#: Verdicts in report order; ``dqverify.proofs.model.Verdict`` is built from this tuple.
VERDICTS = ("PROVED", "CONFIRMED", "REFUTED", "INCONCLUSIVE", "VACUOUS", "NOT_CHECKED")
VERDICT_MEANING = {
    "PROVED": "holds symbolically or exactly for every instance in the stated scope",
    "CONFIRMED": "holds on every sampled instance (exact or high precision), none failed",
    "REFUTED": "a counterexample exists; it is stored and can be replayed",
    "INCONCLUSIVE": "ran out of time or precision, or only float64 agreed",
    "VACUOUS": "no sampled instance met the hypotheses",
    "NOT_CHECKED": "no check yet",
}
