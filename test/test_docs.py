"""The documentation stays readable and its links stay whole (no network).

* README.md is a page a newcomer reads in ten minutes: at most ``README_MAX_LINES`` lines;
  everything else lives in ``docs/``.
* Every relative link in README.md, CHANGELOG.md and ``docs/*.md`` (``[text](target)``, images
  included) points to a file or folder that exists; a ``#fragment`` after a Markdown file must
  name one of its headings.  Links with a scheme (``https:``, ``mailto:``) and pure
  ``#fragment`` links are checked only for the fragment.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import pytest

REPO = Path(__file__).resolve().parent.parent
README_MAX_LINES = 250

#: Files another change will add; a link to one of them is allowed before it exists.
#: Remove an entry once its file has landed.
PENDING: set = set()  # files a link may name before they exist (none now)

_LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_FENCE = re.compile(r"^\s*(```|~~~)")
_SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def doc_files() -> list[Path]:
    files = [REPO / "README.md", REPO / "CHANGELOG.md", *sorted((REPO / "docs").glob("*.md"))]
    return [f for f in files if f.is_file()]


def _prose(text: str) -> str:
    """The text outside fenced code blocks and inline code spans (where ``[a](b)`` is not a link)."""
    out, fenced = [], False
    for line in text.splitlines():
        if _FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            out.append(re.sub(r"`[^`]*`", "", line))
    return "\n".join(out)


def links(path: Path) -> list[str]:
    return _LINK.findall(_prose(path.read_text(encoding="utf-8")))


def anchors(path: Path) -> set[str]:
    return anchors_of(path.read_text(encoding="utf-8"))


def anchors_of(text: str) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens."""
    found = set()
    for line in _prose(text).splitlines():
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            title = re.sub(r"[*_]", "", m.group(1)).strip().lower()
            found.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return found


def test_readme_is_short() -> None:
    n = len((REPO / "README.md").read_text(encoding="utf-8").splitlines())
    assert n <= README_MAX_LINES, f"README.md has {n} lines (at most {README_MAX_LINES}): move detail to docs/"


def test_docs_exist() -> None:
    assert (REPO / "docs").is_dir() and list((REPO / "docs").glob("*.md")), "docs/*.md missing"


@pytest.mark.parametrize("doc", doc_files(), ids=lambda p: str(p.relative_to(REPO)))
def test_relative_links_resolve(doc: Path) -> None:
    broken = []
    for target in links(doc):
        if _SCHEME.match(target):
            continue
        file_part, _, fragment = target.partition("#")
        dest = (doc.parent / unquote(file_part)).resolve() if file_part else doc
        rel = dest.relative_to(REPO).as_posix() if dest.is_relative_to(REPO) else str(dest)
        if rel in PENDING:
            continue
        if not dest.exists():
            broken.append(f"{target}: no such file {rel}")
        elif fragment and dest.suffix == ".md" and fragment.lower() not in anchors(dest):
            broken.append(f"{target}: no heading #{fragment} in {rel}")
    assert not broken, f"{doc.relative_to(REPO)}: broken links:\n  " + "\n  ".join(broken)


def test_every_doc_is_linked_from_the_readme() -> None:
    readme = REPO / "README.md"
    linked = {(readme.parent / t.partition("#")[0]).resolve() for t in links(readme) if not _SCHEME.match(t)}
    missing = [p.relative_to(REPO).as_posix() for p in sorted((REPO / "docs").glob("*.md")) if p.resolve() not in linked]
    assert not missing, f"docs not linked from README.md: {missing}"


def test_link_reader() -> None:
    """The checker itself: links in code are not links, pending files are allowed, fragments count."""
    text = "see [a](docs/x.md#y) and ![img](p.png)\n`[no](code.md)`\n```\n[no](fenced.md)\n```\n[w](https://e.org)"
    assert _LINK.findall(_prose(text)) == ["docs/x.md#y", "p.png", "https://e.org"]
    assert "a-b-c" in anchors_of("## A *b* c")
    assert "against-stlpy" in anchors_of("### Against stlpy")
    assert "colcon-ros-2-jazzy-or-newer" in anchors_of("## colcon (ROS 2 Jazzy or newer)")

