"""docs/c_api.md from the generated headers' own text, so the reference cannot drift.

`python -m derive` renders the headers, then `c_api_markdown(headers)` reads back every
public declaration (macros, enums, functions) with the comment just above it and renders
templates/c_api.md.jinja. tests/test_docs.py renders the committed headers the same way and
compares with docs/c_api.md.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

# Header order of the reference: shared pieces first, then the robot modules.
HEADER_ORDER = ("parloco_common.h", "parloco_roots.h", "parloco_fk_elimination.h", "parloco_strider.h",
                "parloco_strider_fk.h", "parloco_strider_jacobian.h",
                "parloco_impass_topology.h", "parloco_impass.h", "parloco_leg.h",
                "parloco_leg_general_3r.h", "parloco_stance.h", "parloco_stance_jacobian.h",
                "parloco_stance_fit.h", "parloco_tracker.h")

_THESIS_REF = re.compile(
    r"\b(?:Eqs?\.|Secs?\.|Tables?|Figs?\.|Ch\.)\s*\d+(?:\.\d+)*\*?"
    r"(?:\s*(?:-|,|and)\s*\d+(?:\.\d+)*\*?)*")
_FUNCTION_START = re.compile(
    r"^(static inline |static )?((?:const )?(?:int|void|double|char|size_t)\s*\**)\s*"
    r"(parloco_\w+)\(")
_DEFINE = re.compile(r"^#define\s+(PARLOCO_\w+)(?:\s+(.+?))?\s*$")
_CONDITIONAL_OPEN = re.compile(r"^#\s*if(?:n?def)?\b")
_CONDITIONAL_CLOSE = re.compile(r"^#\s*endif\b")
_INCLUDE_GUARD = re.compile(r"^#\s*ifndef\s+PARLOCO_\w+_H\s*$")
_TAG = re.compile(r"^@(param\[(in|out|in,out)\]|return|returns)\s*(.*)$")


@dataclass
class Param:
    name: str
    ctype: str
    direction: str
    doc: str


@dataclass
class Function:
    name: str
    prototype: str
    description: str
    params: list[Param]
    returns: str
    thesis: list[str]


@dataclass
class Macro:
    """A public macro; ``values``: each definition's value, in the header's order (a macro
    chosen by #if/#else has one per branch)."""
    name: str
    values: list[str]
    doc: str


@dataclass
class Enum:
    name: str
    code: str
    doc: str


@dataclass
class Header:
    name: str
    brief: str
    macros: list[Macro] = field(default_factory=list)
    enums: list[Enum] = field(default_factory=list)
    functions: list[Function] = field(default_factory=list)


def _comment_text(lines: list[str]) -> str:
    """A C block comment's prose: delimiters and leading stars removed, indentation kept
    relative to the least-indented line."""
    body = []
    for i, line in enumerate(lines):
        text = line.strip()
        if i == 0:
            text = re.sub(r"^/\*\*?", "", text)
        if text.endswith("*/"):
            text = text[:-2]
        text = re.sub(r"^\* ?", "", text) if i > 0 else text.lstrip()
        body.append(text.rstrip())
    while body and not body[0].strip():
        body.pop(0)
    while body and not body[-1].strip():
        body.pop()
    return "\n".join(body)


def _split_params(prototype: str) -> list[tuple[str, str]]:
    """(ctype, name) of each parameter of a one-line prototype."""
    inside = prototype[prototype.index("(") + 1: prototype.rindex(")")]
    out = []
    for raw in inside.split(","):
        raw = raw.strip()
        if not raw or raw == "void":
            continue
        match = re.match(r"^(.*?)(\w+)\s*(\[[^\]]*\])?$", raw)
        if match is None:
            raise ValueError(f"cannot parse the C parameter {raw!r}")
        ctype, name, array = match.group(1).strip(), match.group(2), match.group(3) or ""
        out.append((f"{ctype}{array}", name))
    return out


def _direction(ctype: str) -> str:
    if "[" in ctype or "*" in ctype:
        return "in" if ctype.startswith("const") else "out"
    return "in"


def _parse_doc(text: str) -> tuple[str, dict[str, tuple[str, str]], str]:
    """(description, {param: (direction, doc)}, returns) of a doc comment."""
    description, params, returns = [], {}, []
    current = None  # ("param", name) or ("return",)
    for line in text.splitlines():
        stripped = line.strip()
        tag = _TAG.match(stripped)
        if tag:
            if tag.group(1).startswith("param"):
                name, _, doc = tag.group(3).partition(" ")
                params[name] = (tag.group(2), doc.strip())
                current = ("param", name)
            else:
                returns.append(tag.group(3))
                current = ("return",)
        elif current and stripped:
            if current[0] == "param":
                direction, doc = params[current[1]]
                params[current[1]] = (direction, f"{doc} {stripped}".strip())
            else:
                returns.append(stripped)
        elif current and not stripped:
            current = None
        else:
            description.append(line)
    return "\n".join(description).strip(), params, " ".join(returns).strip()


def _thesis_refs(text: str) -> list[str]:
    seen = []
    for match in _THESIS_REF.finditer(" ".join(text.split())):
        ref = match.group(0).rstrip(".,")
        if ref not in seen:
            seen.append(ref)
    return seen


def parse_header(name: str, text: str) -> Header:
    lines = text.splitlines()
    brief = ""
    banner = re.match(r"/\*\n \* \S+: (.*?)\n", text)
    if banner:
        brief = banner.group(1).strip()
    header = Header(name, brief)
    pending: list[str] | None = None
    conditional_docs: list[str] = []  # the doc of each enclosing #if block, innermost last
    run_doc = ""  # the doc of the #define just above, for the next one in its run
    i = 0
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if stripped.startswith("/*"):
            block = [line]
            while "*/" not in block[-1]:
                i += 1
                block.append(lines[i])
            text_ = _comment_text(block)
            # Banners, section rules and file-level prose are not declaration docs.
            is_rule = text_.startswith("----")
            pending = None if (is_rule or i + 1 >= len(lines)) else block
            if pending is not None and lines[i + 1].strip() == "" and not block[0].strip().startswith("/**"):
                pending = None  # a plain comment followed by a blank line is free prose
            i += 1
            continue
        if _CONDITIONAL_OPEN.match(stripped):
            # a comment just above #if documents every macro the block defines (not the
            # include guard's #ifndef: a header's banner is no macro's doc)
            if _INCLUDE_GUARD.match(stripped):
                conditional_docs.append("")
            else:
                conditional_docs.append(_comment_text(pending) if pending else
                                        (conditional_docs[-1] if conditional_docs else ""))
            pending = None
            run_doc = ""
            i += 1
            continue
        if _CONDITIONAL_CLOSE.match(stripped):
            if conditional_docs:
                conditional_docs.pop()
            pending = None
            run_doc = ""
            i += 1
            continue
        define = _DEFINE.match(stripped)
        if define and not define.group(1).endswith("_H"):
            # a comment above a run of #defines (no blank line between) documents the run
            doc = _comment_text(pending) if pending else (run_doc or (conditional_docs[-1] if conditional_docs else ""))
            _add_macro(header, define.group(1), define.group(2) or "", " ".join(doc.split()))
            pending = None
            run_doc = doc
            i += 1
            continue
        run_doc = ""
        if stripped.startswith("enum ") and stripped.endswith("{"):
            block = [line]
            while not lines[i].strip().startswith("};"):
                i += 1
                block.append(lines[i])
            enum_name = stripped.split()[1]
            doc = _comment_text(pending) if pending else ""
            header.enums.append(Enum(enum_name, "\n".join(block), " ".join(doc.split())))
            pending = None
            i += 1
            continue
        start = _FUNCTION_START.match(stripped)
        if start:
            block = [stripped]
            while not (block[-1].endswith(";") or block[-1].endswith(")")):
                i += 1
                block.append(lines[i].strip())
            prototype = " ".join(block).rstrip(";")
            if not block[-1].endswith(";"):
                depth = 0  # skip a static inline body
                i += 1
                while True:
                    depth += lines[i].count("{") - lines[i].count("}")
                    if depth == 0:
                        break
                    i += 1
            doc = _comment_text(pending) if pending else ""
            description, tagged, returns = _parse_doc(doc)
            params = []
            for ctype, pname in _split_params(prototype):
                direction, pdoc = tagged.get(pname, (_direction(ctype), ""))
                params.append(Param(pname, ctype, direction, pdoc))
            header.functions.append(Function(
                name=start.group(3), prototype=prototype + ";", description=description,
                params=params, returns=returns, thesis=_thesis_refs(doc)))
            pending = None
            i += 1
            continue
        if stripped:
            pending = None
        i += 1
    return header


def _add_macro(header: Header, name: str, value: str, doc: str) -> None:
    """One row per macro: a macro defined in several #if branches gets each branch's value."""
    for macro in header.macros:
        if macro.name == name:
            if value not in macro.values:
                macro.values.append(value)
            macro.doc = macro.doc or doc
            return
    header.macros.append(Macro(name, [value], doc))


def c_api_markdown(headers: dict[str, str]) -> str:
    """docs/c_api.md from {header file name: text}."""
    from derive.codegen.render import environment

    parsed = [parse_header(name, headers[name]) for name in HEADER_ORDER]
    return environment().get_template("c_api.md.jinja").render(headers=parsed)
