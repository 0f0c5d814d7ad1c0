"""A report as a list of blocks, rendered to Markdown and to a self-contained HTML page.

One source for both formats: headings, paragraphs, tables, figures and
preformatted text. Figures are referenced by file name (beside the report).

Examples
--------
>>> doc = Doc()
>>> doc.h(1, "Title"); doc.p("Some *text*."); doc.table(["a", "b"], [[1, 2.5]])
>>> print(doc.markdown())
# Title
<BLANKLINE>
Some *text*.
<BLANKLINE>
| a | b |
|---|---|
| 1 | 2.5 |
<BLANKLINE>
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any


def _cell(v: Any) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _inline_html(text: str) -> str:
    """Markdown's ``code``, **bold** and *italic* as HTML (everything else escaped)."""
    t = html.escape(text)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", t)
    t = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<em>\1</em>", t)
    return t


@dataclass
class Doc:
    """Blocks of a report; :meth:`markdown` and :meth:`html` render them."""

    blocks: list[tuple[str, Any]] = field(default_factory=list)

    def h(self, level: int, text: str) -> None:
        self.blocks.append(("h", (level, text)))

    def p(self, text: str) -> None:
        self.blocks.append(("p", text))

    def bullets(self, items: Sequence[str]) -> None:
        self.blocks.append(("ul", list(items)))

    def table(self, header: Sequence[str], rows: Sequence[Sequence[Any]]) -> None:
        self.blocks.append(("table", (list(header), [list(r) for r in rows])))

    def figure(self, name: str, caption: str) -> None:
        self.blocks.append(("img", (name, caption)))

    def pre(self, text: str) -> None:
        self.blocks.append(("pre", text))

    def markdown(self) -> str:
        out: list[str] = []
        for kind, v in self.blocks:
            if kind == "h":
                out += ["#" * v[0] + " " + v[1], ""]
            elif kind == "p":
                out += [v, ""]
            elif kind == "ul":
                out += [f"* {x}" for x in v] + [""]
            elif kind == "table":
                header, rows = v
                out.append("| " + " | ".join(header) + " |")
                out.append("|" + "---|" * len(header))
                out += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in rows]
                out.append("")
            elif kind == "img":
                out += [f"![{v[1]}]({v[0]})", "", f"*{v[1]}*", ""]
            elif kind == "pre":
                out += ["```", v.rstrip("\n"), "```", ""]
        return "\n".join(out)

    def html(self, title: str) -> str:
        body: list[str] = []
        for kind, v in self.blocks:
            if kind == "h":
                body.append(f"<h{v[0]}>{_inline_html(v[1])}</h{v[0]}>")
            elif kind == "p":
                body.append(f"<p>{_inline_html(v)}</p>")
            elif kind == "ul":
                body.append("<ul>" + "".join(f"<li>{_inline_html(x)}</li>" for x in v)
                            + "</ul>")
            elif kind == "table":
                header, rows = v
                head = "".join(f"<th>{_inline_html(h)}</th>" for h in header)
                trs = "".join("<tr>" + "".join(f"<td>{_inline_html(_cell(c))}</td>" for c in r)
                              + "</tr>" for r in rows)
                body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{trs}</tbody></table>")
            elif kind == "img":
                body.append(f'<figure><img src="{html.escape(v[0])}" alt="{html.escape(v[1])}">'
                            f"<figcaption>{_inline_html(v[1])}</figcaption></figure>")
            elif kind == "pre":
                body.append(f"<pre>{html.escape(v)}</pre>")
        style = ("body{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}"
                 "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
                 "padding:.2em .6em;text-align:left}th{background:#eee}img{max-width:100%}"
                 "figure{margin:1em 0}figcaption{color:#555;font-size:.9em}"
                 "pre{background:#f6f6f6;padding:.6em;overflow-x:auto}")
        return (f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
                f"{html.escape(title)}</title><style>{style}</style></head><body>\n"
                + "\n".join(body) + "\n</body></html>\n")
