#!/usr/bin/env python3
"""Every reference to a section of a doc page names a heading that page has.

A reference is a page of docs/ followed by a quoted title, as the sources and docs write them:
`docs/benchmarks.md "Replanning"`, `docs/policy.md, "The decode plan"` (also across a line break,
and with the quote after a comment's `//` or `#` continuation). The title must appear in one of
the page's headings or bold run-in titles (`**Costs.**`). Prints one line per broken reference (file:line: page "title") and exits 2
if there is any. Usage: scripts/check-doc-references.py [REPO_ROOT]
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
sources = [p for pattern in ("*.md", "*.cpp", "*.h", "*.sh", "*.py", "CMakeLists.txt")
           for p in root.rglob(pattern)
           if not any(part.startswith(".") or part.startswith("build") or part == "third_party" for part in p.relative_to(root).parts)]
reference = re.compile(r'((?:docs/)?(?:experiments/)?[a-z0-9-]+\.md),?\s*(?:(?://|#)\s*)?[“"]([^"”;{}$]{1,100})[”"]')
headings = {}


def page_headings(page):
    if page not in headings:
        path = root / "docs" / page
        if not path.exists():
            headings[page] = None
        else:
            text = path.read_text(encoding="utf-8")
            titles = [re.sub(r"^#+\s*", "", line).strip() for line in text.splitlines() if line.startswith("#")]
            titles += re.findall(r"\*\*([^*]+)\*\*", text)
            headings[page] = titles
    return headings[page]


broken = 0
for source in sorted(sources):
    text = source.read_text(encoding="utf-8", errors="replace")
    for m in reference.finditer(text):
        page = m.group(1).removeprefix("docs/")
        # A title broken across comment lines: drop the continuation's `//` or `#`.
        title = " ".join(re.sub(r"\n\s*(?://|#)?", " ", m.group(2)).split())
        found = page_headings(page)
        if found is None:
            continue  # not a page of docs/ (README.md, a model's notes): not checked here
        if not any(title in " ".join(h.split()) for h in found):
            line = text.count("\n", 0, m.start()) + 1
            print(f'{source.relative_to(root)}:{line}: docs/{page} has no section "{title}"')
            broken += 1
sys.exit(2 if broken else 0)
