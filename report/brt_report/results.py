"""The numbers of a finished run: per scene, Table 9.4's column and the error
decomposition, read from the JSON the tools wrote (the renders' OUT.json, the transfers'
TRANSFER.brt.json)."""

import csv
import io
import json
import math
import os

from .pipeline import environment_role
from .steps import write_text


def render_stats(path):
    """A render's JSON: its error against the ground truth with the two ground truths' noise
    taken out (brt-render's error.noise_free; the plain error against one as `plain_error`),
    the references' own noise, the errors per region, seconds, frames per second."""
    try:
        with open(path[:-4] + ".json") as f:
            j = json.load(f)
    except OSError:
        return None
    error = j.get("error", {})
    noise_free = error.get("noise_free", {})
    versus = j.get("versus", {}).get("regions", {})
    regions = {name: {"error": _number(r.get("noise_free", {}).get("relative", r.get("relative"))),
                      "mean_ratio": _number(r.get("mean_ratio")), "pixels": r.get("pixels"),
                      "reference_noise": _number(r.get("noise_free", {}).get("reference_noise")),
                      "versus_in_noise": _number(versus.get(name, {}).get("in_reference_noise"))}
               for name, r in error.get("regions", {}).items()}
    return {"error": _number(noise_free.get("relative", error.get("relative"))),
            "plain_error": error.get("relative"), "reference_noise": _number(noise_free.get("reference_noise")),
            "regions": regions, "psnr": error.get("psnr"),
            "seconds": j["render_seconds"], "spp": j["samples_per_pixel"], "fps": j["frames"]["fps"],
            "frames": j["frames"]["count"], "exposure": j.get("preview_exposure"), "image": path,
            "error_image": j.get("error_image"), "invalid_samples": j.get("invalid_samples", 0)}


def transfer_stats(path):
    """A transfer's sidecar (brt-compress transfer writes TRANSFER.brt.json): its objects,
    stage times and peak memory."""
    try:
        with open(path + ".json") as f:
            j = json.load(f)
    except OSError:
        return None
    return {"objects": j["objects"], "precompute_seconds": j["seconds"]["precompute"],
            "compression_seconds": j["seconds"]["compression"], "peak_gb": j["peak_memory_gb"]}


def time_to_error(progression, error):
    """Seconds the path tracer needs to reach `error`: a Monte Carlo error falls as
    1/sqrt(time), so error * sqrt(time) is fitted (least squares in log space) over the
    progression's renders and solved for the target."""
    points = [(p["seconds"], p["error"]) for p in progression if p and p["error"] and p["seconds"] > 0]
    if not points or not error:
        return None
    log_c = sum(math.log(e) + 0.5 * math.log(t) for t, e in points) / len(points)
    return math.exp(2 * (log_c - math.log(error)))


class SceneResults:
    def __init__(self, plan):
        self.plan = plan
        self.name = plan.name
        self.renders = {role: render_stats(path) for role, path in plan.renders.items()}
        self.transfers = {variant: transfer_stats(path) for variant, path in plan.transfers.items()}
        self.progression = [self.renders[r] for r in sorted(self.renders, key=_spp_key)
                            if r.startswith("path_tracer_")]

    def r(self, role, field):
        x = self.renders.get(role)
        return x.get(field) if x else None

    def column(self):
        """Table 9.4's rows for this scene (name -> text)."""
        t = self.transfers.get("cta") or {"objects": []}
        objects = t["objects"]
        brt1 = self.r("brt_cta_1spp", "error")
        pt_seconds = time_to_error(self.progression, brt1)
        fps = self.r("fps_cta", "fps")
        rows = {
            "vertices": " + ".join(f"{o['vertices']} ({o['name']})" for o in objects),
            "SRBFs": str(objects[0]["lobes"]) if objects else "",
            "raw transfer size (MB)": _mb(sum(o["raw_bytes"] for o in objects)),
            "ranks (lobes, vertices)": self._ranks(objects),
            "clusters": " + ".join(str(o["clusters"]) for o in objects),
            "compressed size (MB)": _mb(sum(o["compressed_bytes"] for o in objects)),
            "transfer compression error": " / ".join(f"{o['relative_error']:.3g}" for o in objects),
            "precompute time (s)": _num(t.get("precompute_seconds")),
            "compression time (s)": _num(t.get("compression_seconds")),
            "transfer peak memory (GB)": _num(t.get("peak_gb")),
            "FPS with visibility AA": _num(self.r("fps_cta_aa", "fps")),
            "FPS without AA": _num(fps),
            "the ground truth's own noise (relative)": _err(self.r("brt_cta", "reference_noise")),
            "error vs GT: bi-scale path tracing": _err(self._own_material_path_error()),
            "error vs GT: BRT, 1 spp": _err(brt1),
            f"error vs GT: BRT, {self.plan.s['brt_spp']} spp": _err(self.r("brt_cta", "error")),
            f"error vs GT: BRT with AA, {self.plan.s['brt_spp']} spp": _err(self.r("brt_cta_aa", "error")),
            "path tracer time to BRT's 1-spp error (s)": _num(pt_seconds),
            "BRT faster at equal error": f"{pt_seconds / (1 / fps):.0f}x" if pt_seconds and fps else "",
            **self._kcta_rows(),
        }
        for row, value in self.plan.s.get("spec", {}).items():  # the published figure beside ours
            rows[row] = f"{rows[row]} (spec: {value})"
        return rows

    def _kcta_rows(self):
        """K-CTA beside CTA (empty without the kcta variant): its size, time (CTA's rounds and
        its own) and errors."""
        k = self.transfers.get("kcta") or {"objects": []}
        objects = k["objects"]
        return {
            "K-CTA compressed size (MB)": _mb(sum(o["compressed_bytes"] for o in objects)) if objects else "",
            "K-CTA compression time (s)": _num(k.get("compression_seconds")),
            "K-CTA transfer compression error": " / ".join(f"{o['relative_error']:.3g}" for o in objects),
            f"error vs GT: BRT with K-CTA, {self.plan.s['brt_spp']} spp": _err(self.r("brt_kcta", "error")),
        }

    def _ranks(self, objects):
        """The ranks each object's transfer used, and why (auto: chosen for the error target)."""
        used = " + ".join(f"{o.get('lobe_rank')},{o.get('vertex_rank')} ({o['name']})" for o in objects)
        t = self.plan.s["transfer"]
        if t.get("ranks") == "auto":
            own = "".join(f", {name} {e:g}" for name, e in sorted(t.get("error_targets", {}).items()))
            return f"{used}: --ranks auto, the fewest bytes reaching {t.get('error_target', 0.05):g}{own}"
        return used

    def _own_material_path_error(self):
        """Bi-scale path tracing with the scene's own material (the variant replacing none)."""
        for method, assets in self.plan.material_variants.items():
            if not assets:
                return self.r(f"bi_scale_path_{method}", "error")
        return None

    def decomposition(self):
        """Rows (what, error vs GT, seconds, fps): the spec's Fig. 9.9/9.10 chain, then the
        baselines."""
        rows = []

        def add(label, role, note=""):
            x = self.renders.get(role)
            if x:
                rows.append({"what": label, "role": role, "error": x["error"], "seconds": x["seconds"],
                             "spp": x["spp"], "fps": self.r(role.replace("brt_", "fps_").replace("_1spp", ""), "fps")
                             if role.startswith("brt_") else None, "note": note})

        gt = self.renders.get("ground_truth")
        if gt:
            rows.append({"what": "ground truth (explicit geometry)", "role": "ground_truth", "error": 0.0,
                         "seconds": gt["seconds"], "spp": gt["spp"], "fps": None, "note": "the reference"})
        for method in self.plan.material_variants:
            own = not self.plan.material_variants[method]
            add(f"bi-scale path tracing, {method} material" + (" (the scene's)" if own else ""),
                f"bi_scale_path_{method}")
        t = self.transfers.get("cta")
        if t:
            proj = " / ".join(f"{o['projection_error']:.3g}" for o in t["objects"])
            rows.append({"what": "BRT with the raw transfer", "role": "", "error": None, "seconds": None, "spp": None,
                         "fps": None, "note": "not rendered: the raw transfer is never stored (tens of GB); its "
                         f"SRBF projection error is measured instead: {proj} (per object)"})
        add("BRT, SRBF-projected transfer (near lossless: ranks lobes, 256)", "brt_near_lossless")
        add("BRT, SRBF + CTA transfer", "brt_cta")
        add("BRT, SRBF + K-CTA transfer", "brt_kcta")
        add("BRT, SRBF + CTA, 1 spp (one interactive frame)", "brt_cta_1spp")
        add("BRT, direct light only (Fig. 9.9 left)", "brt_direct")
        add("baseline: BRT without traced sharp lights (all light through the transfer)", "brt_no_sharp_lights")
        add("baseline: BRT without the VOTF", "brt_no_votf")
        add("baseline: transfer without meso-scale visibility", "brt_no_meso_visibility")
        for method in self.plan.material_variants:
            add(f"BRT with the {method} material", f"brt_material_{method}")
        return rows

    def environment_rows(self):
        """Per further environment: the ground truths' noise and, for bi-scale path tracing, BRT
        and BRT without sharp lights, the noise-free error of the whole image and of the
        shadow region with its mean ratio (None where a render is missing)."""
        rows = []
        for name in self.plan.environments:
            row = {"environment": name, "reference_noise": self.r(environment_role(name, "brt"), "reference_noise")}
            for key in ("bi_scale_path", "brt", "brt_no_sharp_lights"):
                x = self.renders.get(environment_role(name, key))
                shadow = (x or {}).get("regions", {}).get("shadow", {})
                row[key] = {"error": x["error"] if x else None, "shadow": shadow.get("error"),
                            "shadow_ratio": shadow.get("mean_ratio")}
            rows.append(row)
        return rows


ENVIRONMENT_HEADER = ["environment", "GT noise", "bi-scale path tracing", "BRT", "BRT without sharp lights"]


def environment_cells(row):
    """A row of the environments table: each render's whole-image error, then its shadow
    region's error and mean ratio."""
    def cell(x):
        if x["error"] is None:
            return ""
        shadow = (f"; shadow {_err(x['shadow'])} ({x['shadow_ratio']:.3f})"
                  if x["shadow"] is not None and x["shadow_ratio"] is not None else "")
        return _err(x["error"]) + shadow
    return [row["environment"], _err(row["reference_noise"])] + [cell(row[k]) for k in
                                                                  ("bi_scale_path", "brt", "brt_no_sharp_lights")]


def _number(x):
    """A JSON number, or None for what brt-render writes as "nan" or "inf" (or nothing)."""
    return x if isinstance(x, (int, float)) else None


def _spp_key(role):
    digits = "".join(c for c in role if c.isdigit())
    return int(digits) if digits else 0


def _mb(n):
    return f"{n / 1e6:.2f}" if n else ""


def _num(x):
    if x is None:
        return ""
    return f"{x:.3g}" if abs(x) < 100 else f"{x:.0f}"


def _err(x):
    return "" if x is None else f"{x:.4f}"


def region_table(result):
    """The errors per region: (region names, rows of cells, pixels per region), one row per
    render of the decomposition (noise-free error, mean ratio to the ground truth in
    brackets), after a row of the ground truths' own noise per region. A baseline's cell adds
    its distance from BRT's render (brt-render --versus) in units of that noise: a baseline
    that visibly differs is at least 3. None without regions."""
    rows = [(row["what"], row["role"], result.renders[row["role"]]["regions"]) for row in result.decomposition()
            if row["role"] and result.renders.get(row["role"]) and result.renders[row["role"]].get("regions")]
    if not rows:
        return None
    names = sorted({n for _, _, regions in rows for n in regions})
    noise = {n: next((reg[n]["reference_noise"] for _, _, reg in rows if reg.get(n, {}).get("reference_noise")), None)
             for n in names}
    table = [["the ground truths' own noise"] + [_err(noise[n]) for n in names]]
    for what, role, regions in rows:
        cells = []
        for n in names:
            r = regions.get(n)
            if not r or r["error"] is None or r["mean_ratio"] is None:
                cells.append("")
                continue
            cell = f"{_err(r['error'])} ({r['mean_ratio']:.3f})"
            if r.get("versus_in_noise") is not None:
                cell += f" [{r['versus_in_noise']:.1f}× noise from BRT]"
            cells.append(cell)
        table.append([what] + cells)
    pixels = rows[0][2]
    return names, table, {n: pixels[n]["pixels"] for n in names if n in pixels}


def _regions_markdown(result):
    t = region_table(result)
    if not t:
        return ""
    names, rows, pixels = t
    out = io.StringIO()
    out.write(f"### {result.name}: error per region (noise-free relative error, and mean ratio to the ground "
              "truth; baselines: their distance from BRT's render in units of the ground truths' noise)\n\n| render | "
              + " | ".join(names) + " |\n|---|" + "---|" * len(names) + "\n")
    for row in rows:
        out.write("| " + " | ".join(row) + " |\n")
    out.write("\npixels: " + ", ".join(f"{n} {pixels[n]}" for n in names if n in pixels) + "\n\n")
    return out.getvalue()


def write_tables(results, report_dir):
    """table.md and table.csv (one column per scene), decomposition.md (with the errors per
    region); returns their texts."""
    names = [r.name for r in results]
    columns = [r.column() for r in results]
    keys = list(columns[0]) if columns else []
    md = io.StringIO()
    md.write("| | " + " | ".join(names) + " |\n|---|" + "---|" * len(names) + "\n")
    for k in keys:
        md.write(f"| {k} | " + " | ".join(c[k] for c in columns) + " |\n")
    write_text(os.path.join(report_dir, "table.md"), md.getvalue())
    table = io.StringIO()
    w = csv.writer(table)
    w.writerow(["row"] + names)
    for k in keys:
        w.writerow([k] + [c[k] for c in columns])
    write_text(os.path.join(report_dir, "table.csv"), table.getvalue())
    dec = io.StringIO()
    for r in results:
        dec.write(f"## {r.name}\n\nErrors are relative L2 against the converged image: measured against two ground "
                  "truths at different seeds with their noise taken out (brt-render --reference twice).\n\n"
                  "| render | error vs GT | seconds | spp | FPS | note |\n|---|---|---|---|---|---|\n")
        for row in r.decomposition():
            dec.write(f"| {row['what']} | {_err(row['error'])} | {_num(row['seconds'])} | {row['spp'] or ''} | "
                      f"{_num(row['fps'])} | {row['note']} |\n")
        dec.write("\n" + _regions_markdown(r))
        environments = r.environment_rows()
        if environments:
            dec.write(f"### {r.name} under further environments (noise-free error; shadow region's error and mean "
                      "ratio)\n\n| " + " | ".join(ENVIRONMENT_HEADER) + " |\n|---|" + "---|" * (len(ENVIRONMENT_HEADER) - 1)
                      + "\n")
            for row in environments:
                dec.write("| " + " | ".join(environment_cells(row)) + " |\n")
            dec.write("\n")
    write_text(os.path.join(report_dir, "decomposition.md"), dec.getvalue())
    return md.getvalue(), dec.getvalue()
