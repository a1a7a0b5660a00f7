"""The documents the code cites exist and have the sections it names."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(
    path
    for folder in ("hunting_env", "baselines", "training", "benchmarks")
    for path in (ROOT / folder).rglob("*.py")
)
CITATION = re.compile(r"(docs/[\w/.-]+\.md)((?:,\s*\"[^\"]+\")(?:\s+and\s+\"[^\"]+\")*)?")


def _citations():
    for path in SOURCES:
        text = " ".join(path.read_text().split())  # citations may wrap across lines
        for match in CITATION.finditer(text):
            sections = re.findall(r"\"([^\"]+)\"", match.group(2) or "")
            yield path.relative_to(ROOT), match.group(1), sections


def _headings(doc: Path) -> set[str]:
    return {
        line.lstrip("#").strip() for line in doc.read_text().splitlines() if line.startswith("#")
    }


def test_the_code_cites_the_model():
    cited = {doc for _, doc, _ in _citations()}
    assert "docs/model.md" in cited


@pytest.mark.parametrize("source, doc, sections", list(_citations()), ids=str)
def test_every_citation_names_an_existing_document_and_section(source, doc, sections):
    path = ROOT / doc
    assert path.is_file(), f"{source} cites {doc}, which does not exist"
    headings = _headings(path)
    # A heading may carry the equations it covers: "Relative kinematics (eqs. 2–3)".
    missing = {s for s in sections if not any(h.split(" (")[0] == s for h in headings)}
    assert not missing, f"{source} cites sections {missing} that {doc} does not have"


def test_nothing_cites_a_document_outside_the_repository():
    # Paths that leave the repository, and top-level documents (README.md, CHANGELOG.md, ...)
    # that the repository does not have.
    pattern = re.compile(r"\.\./[\w./-]+|\b[A-Z][A-Z_]*\.md\b")
    for path in SOURCES:
        for cited in pattern.findall(path.read_text()):
            assert not cited.startswith("../"), (path, cited)
            assert (ROOT / cited).is_file() or (path.parent / cited).is_file(), (path, cited)
