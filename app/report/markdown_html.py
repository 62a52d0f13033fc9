"""A small markdown → self-contained HTML converter for the subset the report emits.

Block elements: ``#``-headings, paragraphs, ``- `` lists, pipe tables, images on their own
line ``![alt](file.png)`` (embedded as base64 data URIs, so the HTML stands alone).
Inline: ``**bold**``, ``*italic*``, ```code```. Everything else is escaped text.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path as FsPath

_IMAGE = re.compile(r"^!\[(?P<alt>[^\]]*)\]\((?P<src>[^)]+)\)$")
_HEADING = re.compile(r"^(?P<level>#{1,6})\s+(?P<text>.*)$")
_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*(.+?)\*\*")
_ITALIC = re.compile(r"(?<![*\w])\*(?!\s)(.+?)(?<!\s)\*(?![*\w])")

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto;
       padding: 0 1em; line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #f0f0f0; }
img { max-width: 100%; border: 1px solid #ddd; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""


def inline(text: str) -> str:
    """Escape, then code spans, bold and italic."""
    parts = _CODE.split(text)
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            out.append(f"<code>{html.escape(part)}</code>")
        else:
            esc = html.escape(part, quote=False)
            esc = _BOLD.sub(r"<strong>\1</strong>", esc)
            esc = _ITALIC.sub(r"<em>\1</em>", esc)
            out.append(esc)
    return "".join(out)


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(lines: list[str]) -> str:
    head = _cells(lines[0])
    body = [_cells(x) for x in lines[2:]]
    out = ["<table>", "<tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in row) + "</tr>" for row in body]
    out.append("</table>")
    return "\n".join(out)


def _image(alt: str, src: str, base_dir: FsPath | None) -> str:
    file = FsPath(src) if base_dir is None else base_dir / src
    data = base64.b64encode(file.read_bytes()).decode("ascii")
    mime = "image/png" if src.lower().endswith(".png") else "application/octet-stream"
    alt_e = html.escape(alt)
    return (
        f'<figure><img alt="{alt_e}" src="data:{mime};base64,{data}"/>'
        f"<figcaption>{inline(alt)}</figcaption></figure>"
    )


def to_html(markdown: str, base_dir: FsPath | None = None, title: str = "report") -> str:
    """The whole HTML document; images are read relative to ``base_dir``."""
    blocks: list[str] = []
    lines = markdown.splitlines()
    i = 0
    para: list[str] = []

    def flush() -> None:
        if para:
            blocks.append(f"<p>{inline(' '.join(para))}</p>")
            para.clear()

    while i < len(lines):
        line = lines[i].rstrip()
        if not line.strip():
            flush()
            i += 1
        elif m := _HEADING.match(line):
            flush()
            n = len(m["level"])
            blocks.append(f"<h{n}>{inline(m['text'])}</h{n}>")
            i += 1
        elif m := _IMAGE.match(line.strip()):
            flush()
            blocks.append(_image(m["alt"], m["src"], base_dir))
            i += 1
        elif line.lstrip().startswith("|"):
            flush()
            j = i
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                j += 1
            blocks.append(_table(lines[i:j]))
            i = j
        elif line.startswith("- "):
            flush()
            items: list[str] = []
            while i < len(lines) and lines[i].startswith(("- ", "  ")) and lines[i].strip():
                if lines[i].startswith("- "):
                    items.append(lines[i][2:].strip())
                else:
                    items[-1] += " " + lines[i].strip()
                i += 1
            blocks.append("<ul>" + "".join(f"<li>{inline(x)}</li>" for x in items) + "</ul>")
        else:
            para.append(line.strip())
            i += 1
    flush()
    body = "\n".join(blocks)
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head>\n"
        f"<body>\n{body}\n</body></html>\n"
    )
