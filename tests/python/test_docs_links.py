"""Every link and every reference to the method in the README, docs/, the C++ headers, the bindings'
docstrings, the Python sources and the shipped model points into the repository: nothing names the
team's reference folder outside it, every relative link and section reference resolves, and every
equation number (1)-(24) the code cites is stated in docs/method.md.
"""

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
METHOD = REPO / "docs" / "method.md"


def user_facing_files():
    files = [
        REPO / "README.md",
        *sorted((REPO / "docs").glob("*.md")),
        *sorted((REPO / "cpp" / "include" / "natmotion").rglob("*.hpp")),
        *sorted((REPO / "cpp" / "bindings").glob("*.?pp")),
        *sorted((REPO / "python" / "natmotion").rglob("*.py")),
        REPO / "python" / "natmotion" / "_core.pyi",
        *sorted((REPO / "models").glob("*.urdf")),
    ]
    return [f for f in files if f.is_file()]


def headings():
    return [line.lstrip("#").strip() for line in METHOD.read_text().splitlines() if line.startswith("#")]


def anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


@pytest.mark.parametrize("path", user_facing_files(), ids=lambda p: str(p.relative_to(REPO)))
def test_nothing_points_outside_the_repository(path):
    text = path.read_text()
    for outside in ("../shared", "shared/reference", "lwr4plus-facts", "petersen2015-paper"):
        assert outside not in text, f"{path.relative_to(REPO)} names '{outside}'"
    in_docs = path.parent == REPO / "docs"
    for match in re.finditer(r"(\S*)method\.md", text):
        prefix = match.group(1).lstrip("`[(\"'")
        # in docs/, a bare name or a markdown link's target: "(method.md" or "[...](method.md"
        assert prefix.endswith("docs/") or (in_docs and (prefix in ("", "(") or prefix.endswith("]("))), (
            f"{path.relative_to(REPO)}: '{match.group(0)}' is not docs/method.md"
        )


@pytest.mark.parametrize(
    "path", [p for p in user_facing_files() if p.suffix == ".md"], ids=lambda p: str(p.relative_to(REPO))
)
def test_relative_links_resolve(path):
    for target in re.findall(r"\]\(([^)\s]+)\)", path.read_text()):
        if re.match(r"^[a-z]+://", target):
            continue
        file, _, fragment = target.partition("#")
        resolved = (path.parent / file).resolve() if file else path
        assert resolved.exists() and REPO in resolved.parents, f"{path.relative_to(REPO)}: link '{target}'"
        if fragment and resolved == METHOD:
            assert fragment in {anchor(h) for h in headings()}, f"{path.relative_to(REPO)}: anchor '{target}'"


def test_section_references_name_sections_of_docs_method():
    names = headings()
    for path in user_facing_files():
        for section in re.findall(r'docs/method\.md[,:]? "([^"]+)"', path.read_text()):
            assert any(section in h for h in names), (
                f"{path.relative_to(REPO)}: no section '{section}' in docs/method.md"
            )


def test_every_cited_equation_is_stated_in_docs_method():
    stated = set(int(n) for n in re.findall(r"\((\d{1,2})\)\s*$", METHOD.read_text(), re.M))
    assert stated == set(range(1, 25)), sorted(set(range(1, 25)) - stated)
    cited = set()
    for path in user_facing_files():
        if path.suffix in (".hpp", ".cpp", ".py", ".pyi"):
            cited |= {int(n) for n in re.findall(r"(?:eqs?\.\s*\(?|(?<![\w\])])\()(\d{1,2})\)", path.read_text())}
    assert cited and cited <= stated, sorted(cited - stated)
