"""The report's pictures: error against run time (matplotlib) and labelled image grids
(OpenImageIO's oiiotool: exposure, sRGB, captions, mosaics)."""

import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

import matplotlib

from . import images
from .results import time_to_error as results_time_to_error

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402

TILE_WIDTH = 320
CAPTION_HEIGHT = 44
FONT = "DejaVuSans"  # Debian fonts-dejavu-core
# Error images in false colour (inferno): black for none, yellow from ERROR_SCALE times the
# ground truth's mean luminance on; a colour bar under the grid says so.
ERROR_SCALE = 0.5


def error_vs_time(results, path):
    """Log-log: error against the ground truth over seconds, per scene: the path tracer's
    progression as a line, bi-scale path tracing and every BRT render as points, BRT's bias
    floor as a line and where the path tracer's fitted progression crosses it."""
    n = len(results)
    fig, axes = plt.subplots(n, 1, figsize=(11, 4.8 * n), squeeze=False)
    markers = "^v<>DpPX*hH"
    for ax, r in zip(axes[:, 0], results):
        prog = [p for p in r.progression if p and p["error"]]
        if prog:
            ax.plot([p["seconds"] for p in prog], [p["error"] for p in prog], "o-", color="black",
                    label="path tracer (explicit geometry)")
            for p in prog:
                ax.annotate(f"{p['spp']} spp", (p["seconds"], p["error"]), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        points = [row for row in r.decomposition()
                  if row["error"] is not None and row["seconds"] and row["role"] != "ground_truth"]
        for k, row in enumerate(points):
            marker = "s" if row["role"].startswith("bi_scale_path") else markers[k % len(markers)]
            ax.plot(row["seconds"], row["error"], marker, markersize=7, label=f"{row['what']} ({row['spp']} spp)")
        floor = r.r("brt_cta", "error")  # BRT at many samples: what is left is its bias
        if floor:
            ax.axhline(floor, color="tab:red", linestyle="--", linewidth=1,
                       label=f"BRT's bias floor (CTA, {r.r('brt_cta', 'spp')} spp)")
            crossing = results_time_to_error(r.progression, floor)
            if crossing:
                ax.plot(crossing, floor, "o", markerfacecolor="none", markeredgecolor="tab:red", markersize=11,
                        label=f"the path tracer reaches it: {crossing:.3g} s")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("render time (s)")
        ax.set_ylabel("relative error against the converged image\n(two ground truths, their noise taken out)")
        ax.set_title(r.name)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def _tile(image, exposure, line1, line2, error_full, out):
    """One grid cell, TILE_WIDTH wide with a caption below: the EXR at the scene's exposure
    in sRGB, or for an error image (error_full: the error shown full yellow) its luminance
    in false colour."""
    width, height = images.size(image)
    h = round(TILE_WIDTH * height / width)
    if error_full:
        look = ["--ch", "R,G,B", "--chsum:weight=0.2126,0.7152,0.0722", "--mulc", f"{1 / error_full}",
                "--clamp:min=0:max=1", "--colormap", "inferno"]
    else:
        look = ["--ch", "R,G,B", "--mulc", f"{exposure},{exposure},{exposure}", "--colorconvert", "linear", "sRGB"]
    subprocess.run(["oiiotool", image] + look + [
                    "--resize", f"{TILE_WIDTH}x{h}", "--create", f"{TILE_WIDTH}x{CAPTION_HEIGHT}", "3",
                    f"--text:x=6:y=18:size=15:color=1,1,1:font={FONT}", line1,
                    f"--text:x=6:y=38:size=13:color=0.8,0.8,0.8:font={FONT}", line2,
                    "--mosaic", "1x2", "--cut", f"{TILE_WIDTH}x{h + CAPTION_HEIGHT}+0+0", "-o", out],
                   check=True, capture_output=True)


def _colour_bar(error_full, width, out):
    """The error images' scale: inferno from 0 to error_full, labelled."""
    subprocess.run(["oiiotool", "--pattern", "fill:left=0:right=1", f"{width}x16", "1", "--colormap", "inferno",
                    "--create", f"{width}x{CAPTION_HEIGHT}", "3",
                    f"--text:x=6:y=20:size=13:color=1,1,1:font={FONT}",
                    f"error |render - ground truth|: black 0 to yellow {error_full:.3g} "
                    f"({ERROR_SCALE:g} x the ground truth's mean)",
                    "--mosaic", "1x2", "--cut", f"{width}x{16 + CAPTION_HEIGHT}+0+0", "-o", out],
                   check=True, capture_output=True)


def grid(cells, columns, path, work):
    """cells: (image, exposure, line1, line2, error_full), or None for an empty cell; a
    mosaic of `columns` columns, with the error images' colour bar below when there are any."""
    os.makedirs(work, exist_ok=True)
    tiles = [os.path.join(work, f"{os.path.basename(path)[:-4]}_{i}.png") if cell else None
             for i, cell in enumerate(cells)]
    with ThreadPoolExecutor(os.cpu_count()) as pool:  # an oiiotool per tile, on every core
        for made in [pool.submit(_tile, *cell, tile) for cell, tile in zip(cells, tiles) if cell]:
            made.result()  # a failed tile raises here
    width, height = images.size(next(t for t in tiles if t))
    blank = os.path.join(work, "blank.png")
    subprocess.run(["oiiotool", "--create", f"{width}x{height}", "3", "-d", "uint8", "-o", blank], check=True,
                   capture_output=True)
    tiles = [t or blank for t in tiles]
    rows = (len(tiles) + columns - 1) // columns
    subprocess.run(["oiiotool"] + tiles + ["--mosaic:pad=6", f"{columns}x{rows}", "-o", path + ".tmp.png"],
                   check=True, capture_output=True)
    error_full = next((c[4] for c in cells if c and c[4]), None)
    if error_full:
        bar = os.path.join(work, "colour_bar.png")
        _colour_bar(error_full, images.size(path + ".tmp.png")[0], bar)
        subprocess.run(["oiiotool", path + ".tmp.png", bar, "--mosaic", "1x2", "-o", path + ".tmp.png"],
                       check=True, capture_output=True)
    os.replace(path + ".tmp.png", path)


def scene_grids(r, report_dir):
    """The scene's grids (Fig. 9.8: materials; Fig. 9.9: direct vs bounces; the
    decomposition); returns (title, file) pairs of those it could make."""
    exposure = r.r("ground_truth", "exposure") or 1.0
    gt = r.renders.get("ground_truth")
    gt_mean = images.mean(gt["image"]) / 3 if gt and os.path.exists(gt["image"]) else 0
    error_full = ERROR_SCALE * gt_mean if gt_mean > 0 else None
    work = os.path.join(report_dir, "work", r.name, "tiles")
    made = []

    def cell(role, title, error_image=False):
        x = r.renders.get(role)
        if not x:
            return None
        image = x["error_image"] if error_image else x["image"]
        if not image or not os.path.exists(image):
            return None
        fps = r.r(role.replace("brt_", "fps_").replace("_1spp", ""), "fps") if role.startswith("brt_") else None
        facts = [f"{x['spp']} spp"]
        if x["error"] is not None and role != "ground_truth":
            facts.append(f"error {x['error']:.4f}")
        if fps:
            facts.append(f"{fps:.1f} fps")
        if error_image and not error_full:
            return None
        return (image, exposure, title + (" (error)" if error_image else ""), ", ".join(facts),
                error_full if error_image else None)

    def make(file, title, roles):
        present = [(role, label) for role, label in roles if cell(role, label)]
        if len(present) < 2:
            return
        images = [cell(role, label) for role, label in present]
        errors = [None if role == "ground_truth" else cell(role, label, True) for role, label in present]
        path = os.path.join(report_dir, f"{r.name}_{file}.png")
        grid(images + errors, len(images), path, work)
        made.append((title, os.path.basename(path)))

    own = next((m for m, a in r.plan.material_variants.items() if not a), "cta")
    materials = [("ground_truth", "ground truth")]
    for method in ("raw", "nsvd", "cta", "kcta"):
        role = "brt_cta" if method == own else f"brt_material_{method}"
        materials.append((role, f"BRT, {method} material"))
    make("materials", "Fig. 9.8: BRT with the raw, N-SVD, CTA and K-CTA materials", materials)
    make("bounces", "Fig. 9.9: direct light only against direct + indirect",
         [("ground_truth", "ground truth"), ("brt_direct", "BRT, direct only"), ("brt_cta", "BRT, with bounces")])
    make("decomposition", "The error decomposition: ground truth, bi-scale path tracing, BRT",
         [("ground_truth", "ground truth"), (f"bi_scale_path_{own}", "bi-scale path tracing"),
          ("brt_near_lossless", "BRT, near-lossless transfer"), ("brt_cta", "BRT, SRBF + CTA"),
          ("brt_kcta", "BRT, SRBF + K-CTA"), ("brt_no_votf", "BRT without the VOTF")])
    return made
