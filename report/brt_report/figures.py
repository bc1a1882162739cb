"""The report's pictures: error against run time (matplotlib) and labelled image grids
(OpenImageIO's oiiotool: exposure, sRGB, captions, mosaics)."""

import os
import subprocess

import matplotlib

from . import images
from .results import time_to_error as results_time_to_error

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402

TILE_WIDTH = 320
CAPTION_HEIGHT = 44
FONT = "DejaVuSans"  # Debian fonts-dejavu-core
ERROR_GAIN = 4  # error images are shown 4x brighter than the renders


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


def _tile(image, exposure, line1, line2, gain, out):
    """One grid cell: the EXR at the scene's exposure in sRGB, TILE_WIDTH wide, a caption below."""
    width, height = images.size(image)
    h = round(TILE_WIDTH * height / width)
    k = exposure * gain
    subprocess.run(["oiiotool", image, "--ch", "R,G,B", "--mulc", f"{k},{k},{k}", "--colorconvert", "linear", "sRGB",
                    "--resize", f"{TILE_WIDTH}x{h}", "--create", f"{TILE_WIDTH}x{CAPTION_HEIGHT}", "3",
                    f"--text:x=6:y=18:size=15:color=1,1,1:font={FONT}", line1,
                    f"--text:x=6:y=38:size=13:color=0.8,0.8,0.8:font={FONT}", line2,
                    "--mosaic", "1x2", "--cut", f"{TILE_WIDTH}x{h + CAPTION_HEIGHT}+0+0", "-o", out],
                   check=True, capture_output=True)


def grid(cells, columns, path, work):
    """cells: (image, exposure, line1, line2, gain), or None for an empty cell; a mosaic of
    `columns` columns."""
    os.makedirs(work, exist_ok=True)
    tiles = []
    for i, cell in enumerate(cells):
        tile = os.path.join(work, f"{os.path.basename(path)[:-4]}_{i}.png")
        if cell:
            _tile(*cell, tile)
        tiles.append(tile if cell else None)
    width, height = images.size(next(t for t in tiles if t))
    blank = os.path.join(work, "blank.png")
    subprocess.run(["oiiotool", "--create", f"{width}x{height}", "3", "-d", "uint8", "-o", blank], check=True,
                   capture_output=True)
    tiles = [t or blank for t in tiles]
    rows = (len(tiles) + columns - 1) // columns
    subprocess.run(["oiiotool"] + tiles + ["--mosaic:pad=6", f"{columns}x{rows}", "-o", path + ".tmp.png"],
                   check=True, capture_output=True)
    os.replace(path + ".tmp.png", path)


def scene_grids(r, report_dir):
    """The scene's grids (Fig. 9.8: materials; Fig. 9.9: direct vs bounces; the
    decomposition); returns (title, file) pairs of those it could make."""
    exposure = r.r("ground_truth", "exposure") or 1.0
    work = os.path.join(report_dir, "work", r.name, "tiles")
    made = []

    def cell(role, title, gain=1.0, error_image=False):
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
        return (image, exposure, title + (" (error x4)" if error_image else ""), ", ".join(facts), gain)

    def make(file, title, roles):
        present = [(role, label) for role, label in roles if cell(role, label)]
        if len(present) < 2:
            return
        images = [cell(role, label) for role, label in present]
        errors = [None if role == "ground_truth" else cell(role, label, ERROR_GAIN, True) for role, label in present]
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
