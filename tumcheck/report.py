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
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from tumcheck import __version__
from tumcheck.files import write_text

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

    ``figures`` and ``links`` are file paths (absolute, or relative to the
    working directory, as any path) with a caption each; the page links
    them relative to itself; ``preformatted`` blocks keep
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

    An image alone in its paragraph becomes a captioned figure:

    >>> print(markdown_html("![Fig. 4](f.png)"))
    <figure><a href="f.png"><img src="f.png" alt="Fig. 4" /></a><figcaption>Fig. 4</figcaption></figure>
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
    rendered = parser.renderer.render(tokens, parser.options, {}).strip()
    return _STANDALONE_IMAGE.sub(_figure_html, rendered)


# A paragraph that holds nothing but one image is a figure: its alt text becomes the caption.
_STANDALONE_IMAGE = re.compile(r'<p><img src="([^"]*)" alt="([^"]*)" /></p>')


def _figure_html(match: re.Match) -> str:
    src, alt = match.group(1), match.group(2)
    return f'<figure><a href="{src}"><img src="{src}" alt="{alt}" /></a><figcaption>{alt}</figcaption></figure>'


def _relative(path: str | Path, root: Path) -> str:
    """``path`` (absolute, or relative to the working directory like any path) as a link from ``root``."""
    return Path(os.path.relpath(Path(path).resolve(), Path(root).resolve())).as_posix()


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
th { background: #eef; } td:first-child { white-space: nowrap; }
caption { caption-side: top; font-style: italic; padding: 0.3em; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 32em; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; } nav a { margin-right: 1em; }
.md img { max-width: 32em; border: 1px solid #ddd; }
.md figure { display: inline-block; vertical-align: top; max-width: 33em; margin: 0.5em 1em 1em 0; }
.md figcaption { max-width: 32em; }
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
    write_text(path, "\n".join(parts))
    return path


def _markdown_section(md_path: Path, root: Path, anchor: str) -> Section:
    """A section from a reproduction's Markdown: its first ``# `` heading is the section title (shown once)."""
    base = os.path.relpath(md_path.resolve().parent, root.resolve())
    lines = md_path.read_text(encoding="utf-8").splitlines()
    title = anchor
    if lines and lines[0].startswith("# "):
        title, lines = lines[0][2:].strip(), lines[1:]
    # The page has its own <h1> and the section its <h2>; demote the reproduction's headings one level.
    text = "\n".join("#" + line if line.startswith("#") else line for line in lines)
    return Section(title, html=markdown_html(text, base="" if base == "." else base), anchor=anchor)


def reproduce_all(out_dir: str | Path, *, full: bool = False, progress: bool = True) -> dict:
    """Run the Theorem 1 reproduction, the phase table, the Fig. 5 series and the hemisphere experiment
    (:mod:`tumcheck.highdef`) into ``out_dir``.

    Writes ``out_dir/index.html`` (with links to every certificate, each
    re-checked by the independent verifier before it is linked) and returns a
    summary.  The default mode is sized for a 2-core machine (a few minutes);
    ``full`` also confirms the minimal violators by exhaustive search and runs
    the larger Fig. 5 hunt.
    """
    import time

    from tqdm import tqdm

    from tumcheck.fig5 import reproduce_fig5
    from tumcheck.highdef import reproduce_highdef
    from tumcheck.phase import reproduce_phase_table
    from tumcheck.theorem1 import reproduce_theorem1
    from tumcheck.verify import verify

    root = Path(out_dir)
    root.mkdir(parents=True, exist_ok=True)
    # Each part shows its own bar (cells, cases, LPs) under the bar over the parts.
    steps = [
        ("theorem1", lambda d: reproduce_theorem1(d, confirm=full, progress=progress)),
        ("phase-table", lambda d: reproduce_phase_table(d, progress=progress)),
        ("fig5", lambda d: reproduce_fig5(d, hunt="default" if full else "small", certify=1, progress=progress)),
        ("highdef", lambda d: reproduce_highdef(d, progress=progress)),
    ]
    summary: dict = {"out": str(root), "seconds": {}}
    sections = []
    bar = tqdm(steps, desc="reproduce all", unit="part", disable=not progress)
    for name, run in bar:
        bar.set_postfix_str(name)
        start = time.perf_counter()
        summary[name] = run(root / name)
        summary["seconds"][name] = round(time.perf_counter() - start, 2)
    md_files = {"theorem1": "theorem1.md", "phase-table": "phase-table.md", "fig5": "fig5.md", "highdef": "highdef.md"}
    for name, _ in steps:
        sections.append(_markdown_section(root / name / md_files[name], root, anchor=name))
    checked = []
    # Every reproduction writes its certificates into a folder of their own (certificates/ or proofs/); any JSON
    # file there is re-checked, whatever its kind, and nothing else (meshes' value files, data) is taken for one.
    certificate_files = sorted(p for p in root.rglob("*.json") if p.parent.name in ("certificates", "proofs"))
    for path in certificate_files:
        check = verify(path)
        verdict = "OK" if check.ok else "REJECTED " + "; ".join(check.reasons)
        checked.append((path, f"{path.relative_to(root)} ({check.kind}): {verdict}"))
    sections.append(
        Section(
            "Certificates",
            paragraphs=[
                f"{len(checked)} certificates, each re-checked just now by tumcheck.verify.verify, the checker behind "
                "`tumcheck verify FILE.json`: non-TU certificates with the matrix rebuilt from its provenance and "
                "the determinant and sums recomputed with sympy; fractional LP optima with the exact rational vertex, "
                "its exact rank and the exact dual; optimal solutions (the Fig. 5 series, the hemisphere) with the "
                "point checked in integers and the exact Lagrangian bound of the solver's dual."
            ],
            links=checked,
            anchor="certificates",
        )
    )
    timing = Table(["part", "seconds"], [[n, s] for n, s in summary["seconds"].items()])
    sections.append(Section("Run", tables=[timing], anchor="run"))
    summary["certificates_ok"] = all(text.split(": ", 1)[1] == "OK" for _, text in checked)
    summary["index"] = str(write_report(root, "tumcheck: reproduction of Schoenemann, Masnou, Cremers", sections))
    return summary
