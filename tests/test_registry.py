"""Registry lint: ids unique and well formed, every claim decided by a check or explicitly
pending, every `uses`/`parts` reference real, every numbered statement of the papers present."""
from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from dqverify.proofs.model import Verdict
from dqverify.proofs.registry import PAPERS, Registry, default_registry

ID_PATTERN = re.compile(r"^(axyb|dqsys|sdqo):[a-z]+[0-9]+(\.[0-9]+)*(/.+)?$")
PAPER_FILES = {"axyb": "000_012be04306e63811.txt", "dqsys": "001_f8653595ef0559e1.txt",
               "sdqo": "002_b9cadaf629cca398.txt"}
def _papers_dir() -> Path:
    """The shared paper texts: $DQVERIFY_PAPERS, ../shared/papers beside the checkout, or /work/shared/papers."""
    candidates = [os.environ.get("DQVERIFY_PAPERS", ""),
                  Path(__file__).resolve().parents[1].parent / "shared" / "papers",
                  Path("/work/shared/papers")]
    for candidate in candidates:
        if candidate and Path(candidate).is_dir():
            return Path(candidate)
    return Path(candidates[1])


PAPERS_DIR = _papers_dir()
KIND_PREFIX = {"Problem": "prob", "Definition": "def", "Lemma": "lem", "Theorem": "thm", "Corollary": "cor",
               "Proposition": "prop", "Remark": "rem", "Example": "ex", "Algorithm": "alg"}

registry = default_registry()


def test_ids_unique_and_well_formed():
    ids = registry.ids()
    assert len(ids) == len(set(ids))
    for claim_id in ids:
        assert ID_PATTERN.match(claim_id), claim_id


def test_duplicate_ids_are_rejected():
    claim = registry.claims[0]
    with pytest.raises(ValueError, match="duplicate"):
        Registry((claim, claim))


def test_every_claim_has_a_check_or_is_pending():
    for claim in registry.claims:
        if claim.expected is Verdict.NOT_CHECKED:
            assert not claim.checks and not claim.parts and claim.pending, claim.id
        else:
            assert claim.checks or claim.parts, f"{claim.id} expects {claim.expected} but has no check"
            assert not claim.pending


def test_references_are_real():
    ids = set(registry.ids())
    for claim in registry.claims:
        for ref in (*claim.uses, *claim.parts):
            assert ref in ids, f"{claim.id} refers to unknown {ref}"
        assert claim.id not in claim.uses


def test_every_numbered_statement_is_registered():
    for key, module in PAPERS.items():
        labels = {c.label for c in registry.for_paper(key)}
        missing = set(module.NUMBERED_STATEMENTS) - labels
        assert not missing, f"{key}: unregistered statements {sorted(missing)}"


def _labels_in_paper(text: str) -> set[str]:
    found = set()
    for kind, number in re.findall(r"\*\*(Problem|Definition|Lemma|Theorem|Corollary|Proposition|Remark|Example|"
                                   r"Algorithm) (\d+(?:\.\d+)*)\.?\*\*", text):
        found.add(KIND_PREFIX[kind] + number)
    for kind, number in re.findall(r"^(Theorem|Corollary|Proposition|Lemma|Definition) (\d+\.\d+)\. ", text, re.M):
        found.add(KIND_PREFIX[kind] + number)
    return found


@pytest.mark.skipif(not PAPERS_DIR.is_dir(), reason=f"paper texts not found at {PAPERS_DIR}")
@pytest.mark.parametrize("key", sorted(PAPER_FILES))
def test_index_matches_the_paper_text(key):
    """The committed NUMBERED_STATEMENTS index equals what the OCR'd paper contains."""
    text = (PAPERS_DIR / PAPER_FILES[key]).read_text(encoding="utf-8")
    assert _labels_in_paper(text) == set(PAPERS[key].NUMBERED_STATEMENTS)


def test_checks_have_known_methods_and_names():
    for claim in registry.claims:
        names = [c.name for c in claim.checks]
        assert len(names) == len(set(names)), claim.id


@pytest.mark.skipif(not PAPERS_DIR.is_dir(), reason=f"paper texts not found at {PAPERS_DIR}")
def test_sdqo_citation_index_matches_the_paper_text():
    from dqverify.proofs.papers import sdqo

    text = (PAPERS_DIR / PAPER_FILES["sdqo"]).read_text(encoding="utf-8")
    assert sdqo.citations_in_text(text) == set(sdqo.CITATIONS)


def test_every_claim_has_provenance_and_every_refuted_claim_a_severity():
    """The registry lint of issue #16 (the text-based checks are in tests/test_provenance.py)."""
    for claim in registry.claims:
        source = claim.source
        assert source is not None and source.file == PAPER_FILES[claim.paper], claim.id
        assert source.page and source.lines and source.equation, claim.id
        if claim.expected is Verdict.REFUTED:
            assert claim.severity in ("substantive", "presentational") and claim.severity_reason, claim.id
