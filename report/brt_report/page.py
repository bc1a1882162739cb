"""index.html: everything of the report on one page, readable offline (relative links
only, no scripts from elsewhere). Its last paragraph checks that every image loaded,
which the test reads back through headless Chromium."""

import datetime
import html
import os
import platform
import subprocess

from . import results as results_module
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


METRIC = (
    "Every error is the relative L2 error of a render a against the converged image, measured against two "
    "ground truths g1 and g2 (explicit geometry, path traced at different seeds) with their noise taken out: "
    "error<sup>2</sup> = &Sigma;(a&minus;g1)(a&minus;g2) / &Sigma;g1&middot;g2 over all pixels and channels, an "
    "unbiased estimate of |a&minus;g|<sup>2</sup>/|g|<sup>2</sup> since the two references' noise is independent "
    "(brt-render --reference twice). The ground truth's own noise is listed beside it. Per region: the "
    "silhouette band (pixels whose 3&times;3 neighbourhood holds more than one object), each object without it, "
    "and the ground's shadow region (ground pixels the ground truth shows darker than 0.7 of its 90th-percentile "
    "level). The table follows Table 9.4, the decomposition Fig. 9.9 and the grids Fig. 9.8 and 9.9 of Tsai's "
    "dissertation on all-frequency bi-scale radiance transfer (&sect;9.2), whose method brt implements.")


def provenance(tools, source_dir):
    """What made this page: the tools' versions, the source commit (when the tools run from
    a git checkout), the machine and the date."""
    def output(argv, cwd=None):
        try:
            return subprocess.run(argv, capture_output=True, text=True, cwd=cwd, timeout=30).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    return {"brt-compress": output([tools["brt-compress"], "--version"]),
            "brt-render": output([tools["brt-render"], "--version"]) if "brt-render" in tools else "",
            "commit": output(["git", "rev-parse", "--short", "HEAD"], cwd=source_dir) or "(not a git checkout)",
            "machine": f"{platform.node()}, {os.cpu_count()} cores, {platform.platform()}",
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def write(report_dir, results, grids, stability_rows, plan_notes, title, made_by=None):
    e = html.escape
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{e(title)}</title>"
             f"<style>{STYLE}</style></head><body><h1>{e(title)}</h1>"]
    parts.append(f"<h2>How to read this page</h2><p>{METRIC}</p>")
    if made_by:
        resolutions = ", ".join(f"{r.name} {r.plan.facts['camera']['resolution'][0]}&times;"
                                f"{r.plan.facts['camera']['resolution'][1]}" for r in results)
        parts.append("<p class='note'>" + "; ".join(f"{e(k)}: {e(str(v))}" for k, v in made_by.items())
                     + (f"; resolution: {resolutions}" if resolutions else "") + ".</p>")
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
        regions = results_module.region_table(r)
        if regions:
            names, rows, _ = regions
            parts.append("<h3>Error per region (noise-free; mean ratio to the ground truth in brackets; for a "
                         "baseline, its distance from BRT's render in units of the ground truths' noise)</h3>")
            parts.append(_table(["render"] + names, rows))
        environments = r.environment_rows()
        if environments:
            parts.append("<h3>Under further environments</h3><p class='note'>The same scene and transfer, the "
                         "lighting fitted to each map; errors noise-free against that environment's own two ground "
                         "truths, and the ground's shadow region's error with its mean ratio.</p>")
            parts.append(_table(results_module.ENVIRONMENT_HEADER,
                                [results_module.environment_cells(row) for row in environments]))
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
