"""The claim registry of dqverify: claims, checks, computed verdicts, the runner and the CLI."""
from .model import Check, CheckContext, CheckResult, Claim, Verdict, combine, combine_parts
from .registry import PAPERS, Registry, UnknownClaim, default_registry
from .runner import RESULTS_SCHEMA, results_document, run_claims

__all__ = [
    "Check", "CheckContext", "CheckResult", "Claim", "Verdict", "combine", "combine_parts",
    "PAPERS", "Registry", "UnknownClaim", "default_registry",
    "RESULTS_SCHEMA", "results_document", "run_claims",
]
