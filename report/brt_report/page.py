"""index.html: everything of the report on one page, readable offline (relative links
only, no scripts from elsewhere). Its last paragraph checks that every image loaded,
which the test reads back through headless Chromium."""

import html
import os

from .steps import write_text

STYLE = """body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em}
table{border-collapse:collapse;margin:.5em 0 1.5em}td,th{border:1px solid #bbb;padding:2px 8px;font-size:13px}
th{background:#eee}img{max-width:100%;border:1px solid #ccc}.note{color:#555;font-size:13px}"""

CHECK = """<p id="image-check">images: not checked yet (scripts off?)</p>
<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  document.getElementById('image-check').textContent = bad.length
    ? 'images: ' + bad.length + ' of ' + imgs.length + ' failed to load: ' +
      bad.map(function (i) { return i.getAttribute('src'); }).join(', ')
    : 'images: all ' + imgs.length + ' loaded';
});
</script>"""


def _table(header, rows):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr>"]
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>")
    return "\n".join(out) + "</table>"


def write(report_dir, results, grids, stability_rows, plan_notes, title):
    e = html.escape
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{e(title)}</title>"
             f"<style>{STYLE}</style></head><body><h1>{e(title)}</h1>"]
    names = [r.name for r in results]
    columns = [r.column() for r in results]
    if columns:
        parts.append("<h2>Table 9.4</h2><p class='note'>Also as <a href='table.md'>table.md</a> and "
                     "<a href='table.csv'>table.csv</a>.</p>")
        parts.append(_table([""] + names, [[k] + [c[k] for c in columns] for k in columns[0]]))
    if os.path.exists(os.path.join(report_dir, "error_vs_time.png")):
        parts.append("<h2>Error against run time</h2><img src='error_vs_time.png' alt='error against time'>")
    for r in results:
        parts.append(f"<h2>{e(r.name)}</h2>")
        notes = plan_notes.get(r.name, [])
        if notes:
            parts.append("<p class='note'>Left out for this scene: " + "; ".join(e(n) for n in notes) + ".</p>")
        parts.append("<h3>Error decomposition</h3>")
        parts.append(_table(["render", "error vs GT", "seconds", "spp", "FPS", "note"],
                            [[d["what"], "" if d["error"] is None else f"{d['error']:.4f}",
                              "" if d["seconds"] is None else f"{d['seconds']:.3g}", d["spp"] or "",
                              "" if not d["fps"] else f"{d['fps']:.1f}", d["note"]] for d in r.decomposition()]))
        for grid_title, file in grids.get(r.name, []):
            parts.append(f"<h3>{e(grid_title)}</h3><img src='{e(file)}' alt='{e(grid_title)}'>")
    if stability_rows:
        parts.append("<h2>Stability: stiff and extreme cases</h2><p class='note'>Also as "
                     "<a href='stability.md'>stability.md</a>.</p>")
        parts.append(_table(["case", "what it checks", "measured", "bound", "result"],
                            [[s["case"], s["checks"], s["measured"], s["bound"], "pass" if s["ok"] else "FAIL"]
                             for s in stability_rows]))
    parts.append(CHECK + "</body></html>")
    path = os.path.join(report_dir, "index.html")
    write_text(path, "\n".join(parts))
    return path
