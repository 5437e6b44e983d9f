"""A self-contained HTML report: sections of text, tables, figures and links.

The page references its figures and certificates by relative paths, so the
output folder opens in a browser from the file system, with no server.

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> section = Section("Demo", paragraphs=["A <b>bold</b> claim is escaped."],
...                   tables=[Table(["n", "TU"], [[1, "yes"]])])
>>> path = write_report(out, "tumcheck report", [section])
>>> "&lt;b&gt;bold&lt;/b&gt;" in path.read_text()
True
"""

from __future__ import annotations

import html
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from tumcheck import __version__

__all__ = ["Table", "Section", "write_report", "markdown_table", "markdown_html"]


@dataclass
class Table:
    """A table: a header and rows of cells (anything with ``str``)."""

    header: Sequence[str]
    rows: Sequence[Sequence[object]]
    caption: str = ""


@dataclass
class Section:
    """One part of the report.

    ``figures`` and ``links`` are paths (relative to the report folder, or
    absolute inside it) with a caption each; ``preformatted`` blocks keep
    their layout (verdict lines, submatrices).
    """

    title: str
    paragraphs: Sequence[str] = ()
    tables: Sequence[Table] = ()
    figures: Sequence[tuple[str | Path, str]] = ()
    links: Sequence[tuple[str | Path, str]] = ()
    preformatted: Sequence[str] = ()
    html: str = ""
    anchor: str = field(default="")


def markdown_table(table: Table) -> str:
    """The table as GitHub-flavoured Markdown.

    >>> print(markdown_table(Table(["a", "b"], [[1, 2]])))
    | a | b |
    | --- | --- |
    | 1 | 2 |
    """
    lines = ["| " + " | ".join(map(str, table.header)) + " |", "| " + " | ".join("---" for _ in table.header) + " |"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in table.rows]
    return "\n".join(lines)


def markdown_html(markdown: str, base: str = "") -> str:
    """Render Markdown (with tables) to HTML; relative links and images get the prefix ``base``.

    The reproductions write Markdown beside their pictures; the report lives
    one folder up, so their relative paths are re-rooted.

    >>> print(markdown_html("![fig](a.png) [cert](c/x.json) [web](https://x.org)", base="theorem1"))
    <p><img src="theorem1/a.png" alt="fig" /> <a href="theorem1/c/x.json">cert</a> <a href="https://x.org">web</a></p>
    """
    from markdown_it import MarkdownIt

    parser = MarkdownIt("commonmark", {"html": False}).enable("table")
    tokens = parser.parse(markdown)

    def rebase(url: str) -> str:
        if not base or not url or url.startswith(("#", "/")) or "://" in url or url.startswith("mailto:"):
            return url
        return f"{base.rstrip('/')}/{url}"

    for token in tokens:
        for child in token.children or ():
            if child.type == "image":
                child.attrSet("src", rebase(str(child.attrGet("src"))))
            elif child.type == "link_open":
                child.attrSet("href", rebase(str(child.attrGet("href"))))
    return parser.renderer.render(tokens, parser.options, {}).strip()


def _relative(path: str | Path, root: Path) -> str:
    p = Path(path)
    if p.is_absolute():
        p = Path(os.path.relpath(p, root))
    return p.as_posix()


def _table_html(table: Table) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in table.header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in table.rows)
    caption = f"<caption>{html.escape(table.caption)}</caption>" if table.caption else ""
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { border-bottom: 2px solid #345; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #eef; } caption { caption-side: top; font-style: italic; padding: 0.3em; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 32em; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; } nav a { margin-right: 1em; }
.md img { max-width: 32em; border: 1px solid #ddd; }
"""


def write_report(out_dir: str | Path, title: str, sections: Sequence[Section], filename: str = "index.html") -> Path:
    """Write ``out_dir/filename`` from the sections and return its path."""
    root = Path(out_dir)
    root.mkdir(parents=True, exist_ok=True)
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f"<p>tumcheck {__version__}, generated {datetime.now(UTC).strftime('%Y-%m-%d %H:%M UTC')}.</p>",
    ]
    anchors = [s.anchor or f"s{i}" for i, s in enumerate(sections)]
    parts.append(
        "<nav>" + "".join(f"<a href='#{a}'>{html.escape(s.title)}</a>" for a, s in zip(anchors, sections, strict=True))
    )
    parts.append("</nav>")
    for anchor, section in zip(anchors, sections, strict=True):
        parts.append(f"<h2 id='{anchor}'>{html.escape(section.title)}</h2>")
        parts += [f"<p>{html.escape(p)}</p>" for p in section.paragraphs]
        parts += [f"<pre>{html.escape(block)}</pre>" for block in section.preformatted]
        if section.html:
            parts.append(f"<div class='md'>{section.html}</div>")
        parts += [_table_html(t) for t in section.tables]
        for path, caption in section.figures:
            src = html.escape(_relative(path, root))
            parts.append(
                f"<figure><a href='{src}'><img src='{src}' alt='{html.escape(caption)}'></a>"
                f"<figcaption>{html.escape(caption)}</figcaption></figure>"
            )
        if section.links:
            items = "".join(
                f"<li><a href='{html.escape(_relative(p, root))}'>{html.escape(c)}</a></li>" for p, c in section.links
            )
            parts.append(f"<ul>{items}</ul>")
    parts.append("</body></html>")
    path = root / filename
    path.write_text("\n".join(parts), encoding="utf-8")
    return path
