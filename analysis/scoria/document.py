"""A small document model and its two renderings: one self-contained HTML page and Markdown.

A document is a list of blocks (plain tuples), rendered in order:

* ``("h", level, text, anchor)`` heading; ``("p", text)`` paragraph; ``("list", [text, ...])``;
* ``("banner", text)`` a warning box; ``("missing", text, command)`` an input not given, with the
  command that produces it;
* ``("table", table_id, headers, rows)``: cells are text or :class:`Badge`;
* ``("figure", file, caption)``: an image beside the page, linked by its relative name.

The HTML has its style inline and loads nothing from the network (no script, font or CSS
link); every ``src``/``href`` is a file beside it or an anchor of the page.

>>> doc = [("h", 1, "Report", "top"), ("table", "t", ["run", "profile"], [["a", Badge("quick")]])]
>>> "badge-quick" in to_html(doc, "R") and "| a | **[quick]** |" in to_markdown(doc)
True
"""
import html

#: Colours of the profile badges (paper scale green; reductions orange / red; unknown grey).
BADGE_COLOURS = {"paper": "#1b7a1b", "quick": "#c25e00", "smoke": "#b00020"}

STYLE = """
body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.9em}
th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#eee}
.badge{display:inline-block;padding:0 .45em;border-radius:.6em;color:#fff;font-size:.8em;font-weight:bold}
.banner{border:2px solid #b00020;background:#fdecea;padding:.6em 1em;margin:1em 0}
.missing{border-left:4px solid #888;background:#f4f4f4;padding:.4em .8em;margin:.6em 0}
figure{margin:1em 0}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.85em;color:#444}
code{background:#f0f0f0;padding:0 .2em}
nav a{margin-right:.8em}
"""


class Badge:
    """A profile badge: ``Badge("quick")`` renders as a coloured label (HTML) or ``**[quick]**``."""

    def __init__(self, profile):
        self.profile = str(profile or "unknown")

    def html(self):
        colour = BADGE_COLOURS.get(self.profile, "#666")
        return (f'<span class="badge badge-{html.escape(self.profile)}" style="background:{colour}">'
                f"{html.escape(self.profile)}</span>")

    def markdown(self):
        return f"**[{self.profile}]**"

    def __str__(self):
        return f"[{self.profile}]"


def _cell_html(c):
    return c.html() if isinstance(c, Badge) else html.escape(str(c))


def _cell_md(c):
    return c.markdown() if isinstance(c, Badge) else str(c).replace("|", "\\|").replace("\n", " ")


def to_html(blocks, title):
    """The page as one HTML string (style inline, no external resource)."""
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>"]
    for b in blocks:
        kind = b[0]
        if kind == "h":
            _, level, text, anchor = b
            out.append(f'<h{level} id="{html.escape(anchor)}">{html.escape(text)}</h{level}>')
        elif kind == "p":
            out.append(f"<p>{html.escape(b[1])}</p>")
        elif kind == "list":
            out.append("<ul>" + "".join(f"<li>{html.escape(t)}</li>" for t in b[1]) + "</ul>")
        elif kind == "nav":
            out.append("<nav>" + "".join(f'<a href="#{html.escape(a)}">{html.escape(t)}</a>'
                                         for a, t in b[1]) + "</nav>")
        elif kind == "banner":
            out.append(f'<div class="banner"><strong>Warning:</strong> {html.escape(b[1])}</div>')
        elif kind == "missing":
            out.append(f'<div class="missing">{html.escape(b[1])}<br>produce it with: '
                       f"<code>{html.escape(b[2])}</code></div>")
        elif kind == "table":
            _, tid, headers, rows = b
            out.append(f'<table id="{html.escape(tid)}"><thead><tr>'
                       + "".join(f"<th>{html.escape(h)}</th>" for h in headers) + "</tr></thead><tbody>")
            out.extend("<tr>" + "".join(f"<td>{_cell_html(c)}</td>" for c in row) + "</tr>" for row in rows)
            out.append("</tbody></table>")
        elif kind == "figure":
            _, name, caption = b
            out.append(f'<figure><a href="{html.escape(name)}"><img src="{html.escape(name)}" '
                       f'alt="{html.escape(caption)}"></a><figcaption>{html.escape(caption)}'
                       "</figcaption></figure>")
        else:
            raise ValueError(f"unknown block {kind!r}")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def to_markdown(blocks):
    """The same content as Markdown (GitHub flavour: pipe tables, relative image links)."""
    out = []
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append(f'<a id="{b[3]}"></a>\n\n{"#" * b[1]} {b[2]}\n')
        elif kind == "p":
            out.append(b[1] + "\n")
        elif kind == "list":
            out.append("\n".join(f"- {t}" for t in b[1]) + "\n")
        elif kind == "nav":
            out.append(" · ".join(f"[{t}](#{a})" for a, t in b[1]) + "\n")
        elif kind == "banner":
            out.append(f"> **Warning:** {b[1]}\n")
        elif kind == "missing":
            out.append(f"> {b[1]} Produce it with: `{b[2]}`\n")
        elif kind == "table":
            _, _tid, headers, rows = b
            lines = ["| " + " | ".join(_cell_md(h) for h in headers) + " |",
                     "|" + "---|" * len(headers)]
            lines += ["| " + " | ".join(_cell_md(c) for c in row) + " |" for row in rows]
            out.append("\n".join(lines) + "\n")
        elif kind == "figure":
            out.append(f"![{b[2]}]({b[1]})\n\n*{b[2]}*\n")
        else:
            raise ValueError(f"unknown block {kind!r}")
    return "\n".join(out)
