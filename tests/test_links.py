"""Every link and path the documentation names resolves inside the repository.

A user clones this repository and nothing else, so README.md, docs/, generated/README.md, the
templates, the generated C and the docstrings and comments of the Python code must not send
the reader to a file that is not in it. Walked: whatever markdown, Python, C and template
files exist (not a fixed list). Checked in each:

* markdown links and images ``[text](target)`` (relative to the file; absolute paths and
  ``file:`` URLs are outside the repository by definition, web URLs are not checked);
* paths that look like repository paths: they start with ``../`` or ``./``, or with a
  top-level entry of the repository (``docs/errata.md``, ``src/parloco_gen/impass.py``); in
  markdown the ones in inline code spans, in Python the ones in docstrings and comments, in C
  and templates the ones in comments (example commands, indented like a code block, are
  left out: they may name build products). Each must exist relative to the repository root or to the
  file's own folder, and stay inside the repository. ``[ch]``, ``*`` and ``<name>`` are
  wildcards that must match at least one file;
* bare markdown file names (``errata.md``) in the same places: a file of that name must
  exist in the repository.
"""
from __future__ import annotations

import ast
import io
import os
import re
import tokenize
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# Folders that are not the repository's content (build products, environments, caches).
SKIPPED_DIRS = {".git", ".venv", "venv", "build", "dist", "__pycache__", ".pytest_cache",
                ".mypy_cache", ".ruff_cache", ".hypothesis", "node_modules"}
# A referenced path: path characters, glob wildcards and <placeholders>.
PATH_TOKEN = re.compile(r"(?<![\w.:/<>-])(?:\.\.?/)*[\w.<>*\[\]-]+(?:/[\w.<>*\[\]-]*)*")
MARKDOWN_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
INLINE_CODE = re.compile(r"(`+)(.+?)\1")
BARE_MARKDOWN_NAME = re.compile(r"(?<![\w./-])[\w-]+\.md\b")
C_COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.S)
JINJA_COMMENT = re.compile(r"\{#.*?#\}", re.S)


@dataclass(frozen=True)
class Reference:
    file: Path
    line: int
    text: str

    def where(self, root: Path) -> str:
        return f"{self.file.relative_to(root)}:{self.line}: {self.text}"


def _files(root: Path):
    """Every file of the repository, in a fixed order, without the skipped folders."""
    for folder, subfolders, names in os.walk(root):
        subfolders[:] = sorted(d for d in subfolders
                               if d not in SKIPPED_DIRS and not d.endswith(".egg-info"))
        for name in sorted(names):
            yield Path(folder) / name


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def _markdown_lines(text: str):
    """(line number, inline code span) outside fenced and indented code blocks."""
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith(("```", "~~~")):
            fenced = not fenced
        elif not fenced and not line.startswith(("    ", "\t")):
            for match in INLINE_CODE.finditer(line):
                yield number, match.group(2)


def _prose_lines(first_line: int, text: str, leader: str = "", code_indent: int = 4):
    """(line number, line) of a docstring or comment, without its example-code lines (indented
    ``code_indent`` or more beyond the text, like a markdown code block): commands there may
    name build products (the static library, an example binary) that are not in the
    repository."""
    lines = [re.sub(leader, "", line, count=1) for line in text.splitlines()]
    indents = [len(line) - len(line.lstrip()) for line in lines[1:] if line.strip()]
    base = min(indents, default=0)
    for offset, line in enumerate(lines):
        indent = len(line) - len(line.lstrip())
        if offset == 0 or indent < base + code_indent:
            yield first_line + offset, line


def _python_lines(text: str):
    """(line number, line) of the docstrings and comments of a Python file."""
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                yield from _prose_lines(body[0].lineno, body[0].value.value)
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type == tokenize.COMMENT:
            yield token.start[0], token.string


def _comment_lines(text: str):
    """(line number, line) of the C and jinja comments of a file."""
    for pattern in (C_COMMENT, JINJA_COMMENT):
        for match in pattern.finditer(text):
            yield from _prose_lines(_line_of(text, match.start()), match.group(0),
                                    leader=r"^\s*(/\*+|\*+/?|//|\{#)?\s?", code_indent=2)


def _path_word(word: str) -> str:
    """A matched word without the sentence punctuation or closing bracket that follows it."""
    word = word.rstrip(".,;")
    while word.endswith("]") and word.count("]") > word.count("["):
        word = word[:-1].rstrip(".,;")
    return word


def references(path: Path, root: Path) -> tuple[list[Reference], list[Reference]]:
    """(links, paths) named in one file: markdown link targets, and path-like words."""
    text = path.read_text(encoding="utf-8", errors="replace")
    links, words = [], []
    if path.suffix == ".md":
        for match in MARKDOWN_LINK.finditer(text):
            links.append(Reference(path, _line_of(text, match.start()), match.group(1)))
        lines = _markdown_lines(text)
    elif path.suffix == ".py":
        lines = _python_lines(text)
    elif path.suffix in (".c", ".h", ".jinja"):
        lines = _comment_lines(text)
    else:
        return [], []
    for number, line in lines:
        for match in PATH_TOKEN.finditer(line):
            word = _path_word(match.group(0))
            if "/" in word:  # bare names: markdown ones below, others are not paths
                words.append(Reference(path, number, word))
        for match in BARE_MARKDOWN_NAME.finditer(line):
            words.append(Reference(path, number, match.group(0)))
    return links, words


def _exists(candidate: Path, root: Path) -> bool:
    """Whether ``candidate`` (wildcards allowed) names a file or folder inside ``root``."""
    relative = os.path.relpath(candidate, root)
    if relative == ".." or relative.startswith(".." + os.sep) or os.path.isabs(relative):
        return False  # outside the repository
    pattern = re.sub(r"<[^>/]*>", "*", relative)
    if not any(ch in pattern for ch in "*?[") and (root / relative).exists():
        return True
    if not Path(pattern).suffix:
        pattern += "*"  # a module named by its stem: generated/parloco_impass_topology
    return any(True for _ in root.glob(pattern))


def _resolves(target: str, base: Path, root: Path, *, link: bool = False) -> bool:
    """Whether a relative target names an existing file or folder inside the repository: a
    link relative to its file's folder (as markdown renders it), a named path relative to the
    repository root or to that folder."""
    target = target.split("#", 1)[0].split("?", 1)[0]
    if not target:
        return True  # an anchor in the same file
    if link or target.startswith("."):
        candidates = [base / target]
    else:
        candidates = [root / target, base / target]
    return any(_exists(c, root) for c in candidates)


def _looks_like_repository_path(word: str, top_level: set[str]) -> bool:
    if word.startswith(("../", "./")):
        return True
    first = word.split("/", 1)[0]
    return "/" in word and first in top_level


def check(root: Path) -> tuple[int, list[str]]:
    """(number of references checked, the ones that do not resolve, as 'file:line: ref')."""
    root = root.resolve()
    top_level = {p.name for p in root.iterdir() if p.name not in SKIPPED_DIRS
                 and not p.name.startswith(".")}
    markdown_names = {p.name for p in _files(root) if p.suffix == ".md"}
    checked, broken = 0, []
    for path in _files(root):
        links, words = references(path, root)
        for ref in links:
            target = ref.text
            if re.match(r"^[a-z][a-z0-9+.-]*:", target) and not target.startswith("file:"):
                continue  # https:, mailto: ... (not a repository file)
            checked += 1
            outside = target.startswith(("/", "file:"))
            if outside or not _resolves(target, path.parent, root, link=True):
                broken.append(ref.where(root))
        for ref in words:
            if "/" not in ref.text and ref.text.endswith(".md"):
                checked += 1
                if ref.text not in markdown_names:
                    broken.append(ref.where(root))
            elif _looks_like_repository_path(ref.text, top_level):
                checked += 1
                if not _resolves(ref.text, path.parent, root):
                    broken.append(ref.where(root))
    return checked, broken


def test_every_reference_resolves_inside_the_repository():
    checked, broken = check(ROOT)
    assert not broken, "references that do not resolve inside the repository:\n" + \
        "\n".join(broken)
    # Not trivially empty: README.md and docs/ name about 120 files, the docstrings and
    # comments of the Python and C code about 190 more.
    assert checked > 250, checked


def _planted_repository(tmp_path: Path) -> Path:
    (tmp_path / "docs").mkdir()
    (tmp_path / "src").mkdir()
    (tmp_path / "docs" / "guide.md").write_text("# Guide\n")
    (tmp_path / "src" / "module.py").write_text("x = 1\n")
    return tmp_path


@pytest.mark.parametrize("name, text, expected", [
    ("README.md", "See [the notes](" + "../" + "outside/NOTES.md).\n", "README.md:1:"),
    ("README.md", "ok [guide](docs/guide.md)\n\nbad [x](docs/missing.md)\n", "README.md:3:"),
    ("README.md", "Read `docs/missing.md` first.\n", "README.md:1: docs/missing.md"),
    ("README.md", "An [absolute](/etc/hosts) link.\n", "README.md:1: /etc/hosts"),
    ("docs/page.md", "[root-relative](docs/guide.md) renders as docs/docs/guide.md\n",
     "docs/page.md:1: docs/guide.md"),
    ("docs/page.md", "A bare `OTHER_NOTES.md` name.\n", "docs/page.md:1: OTHER_NOTES.md"),
    ("src/other.py", '"""Doc.\n\nSee ' + "../" + 'outside/DESIGN.md."""\n', "src/other.py:3:"),
    ("src/other.py", "x = 2  # from src/gone.py\n", "src/other.py:1: src/gone.py"),
    ("src/c.h", "/* as in docs/gone.md */\nint x;\n", "src/c.h:1: docs/gone.md"),
])
def test_checker_reports_a_planted_bad_reference(tmp_path, name, text, expected):
    root = _planted_repository(tmp_path)
    (root / name).write_text(text)
    checked, broken = check(root)
    assert checked >= 1
    assert len(broken) == 1 and broken[0].startswith(expected), broken


def test_checker_accepts_references_that_resolve(tmp_path):
    root = _planted_repository(tmp_path)
    (root / "README.md").write_text(
        "[guide](docs/guide.md), [again](./docs/guide.md#guide), [web](https://example.org), "
        "`src/module.py`, `docs/`, `src/*.py`, `docs/<name>.md`, `guide.md`\n\n"
        "    cc generated/libparloco.a   # indented code: a build product, not checked\n")
    (root / "docs" / "page.md").write_text("[up](../README.md) and [side](guide.md)\n")
    (root / "src" / "other.py").write_text('"""Uses src/module.py (docs/guide.md)."""\n'
                                           "y = 'docs/not-a-docstring.md'\n")
    checked, broken = check(root)
    assert broken == []
    assert checked == 11, checked
