"""The jinja2 environment: templates own the file skeleton, the printer owns expressions."""
from __future__ import annotations

import textwrap
from pathlib import Path

import jinja2

TEMPLATE_DIR = Path(__file__).resolve().parents[2] / "templates"


def _comment_lines(text: str, width: int = 92, prefix: str = " * ") -> str:
    """Wrap prose into C block-comment lines; blank lines separate paragraphs."""
    out: list[str] = []
    for paragraph in textwrap.dedent(text).strip().split("\n\n"):
        lines = paragraph.splitlines()
        if any(line.startswith("  ") for line in lines):  # preformatted block
            out.extend((prefix + line).rstrip() for line in lines)
        else:
            joined = " ".join(line.strip() for line in lines)
            out.extend(prefix + w for w in textwrap.wrap(joined, width - len(prefix)))
        out.append(prefix.rstrip())
    return "\n".join(out[:-1])


def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["comment_lines"] = _comment_lines
    return env
