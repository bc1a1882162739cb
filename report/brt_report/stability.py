"""The stability suite: stiff and extreme inputs through the whole pipeline (lighting
fit, material, transfer, the three renders), each case with what it measured against a
documented bound (README "brt-report", "Stability suite"). Every case also requires that
no image holds a NaN or Inf and that every number the tools wrote (their JSON facts) is
finite."""

import json
import math
import os

from . import images
from .steps import Step, with_sidecar, write_text

SIZE = 2.0  # the stability plane's side (world units)


def facts(path):
    """The JSON a tool wrote: a render's OUT.json, or an asset's sidecar ASSET.json."""
    with open(path[:-4] + ".json" if path.endswith(".exr") else path + ".json") as f:
        return json.load(f)


def render_error(path):
    return facts(path)["error"]["relative"]


def non_finite(value, where=""):
    """Where a JSON value holds a number that is not finite (written as null by the tools,
    NaN or Infinity by others); the keys whose absence is a plain null are skipped."""
    if isinstance(value, dict):
        return [p for k, v in value.items() if not (v is None and k in OPTIONAL) for p in non_finite(v, f"{where}.{k}")]
    if isinstance(value, list):
        return [p for i, v in enumerate(value) for p in non_finite(v, f"{where}[{i}]")]
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return [where]
    return []


OPTIONAL = {"hybrid", "votf", "reference", "error", "error_image"}  # null: not made, not a number


class Suite:
    def __init__(self, report_dir, tools, generated):
        self.dir = os.path.join(report_dir, "work", "stability")
        self.report_dir = report_dir
        self.tools = tools
        self.generated = generated  # the suite's scene files and meshes, written when the run needs them
        self.steps = []
        self.cases = []  # (name, what it checks, bound text, check function -> (measured text, ok))
        self.images = []  # every image a case renders (all must be finite)
        self._base()
        self._lighting_cases()
        self._material_cases()
        self._geometry_cases()

    def p(self, *parts):
        return os.path.join(self.dir, *parts)

    def add(self, sid, kind, why, argv, outputs, inputs=(), estimate=2, scene=""):
        self.steps.append(Step(f"stability.{sid}", kind, why, argv, with_sidecar(argv, outputs), list(inputs), self.dir,
                               estimate, scene=scene))
        return outputs[0]

    def compress(self, sid, why, args, out, inputs=(), estimate=2, scene=""):
        return self.add(sid, args[0], why, ["brt-compress", "-q"] + args + ["-o", out], [out], inputs, estimate, scene)

    def render(self, sid, scene, mode, spp=8, extra=(), reference=None):
        out = self.p("renders", f"{sid}.exr")
        argv = ["brt-render", "-q", scene, "-o", out, "--mode", mode, "--spp", str(spp)] + list(extra)
        inputs = [a for a in extra if a.endswith(".brt")]
        if reference:
            argv += ["--reference", reference]
            inputs.append(reference)
        self.images.append(out)
        return self.add(f"render.{sid}", "render", f"stability: {sid}", argv, [out, out[:-4] + ".json"], inputs,
                        scene=scene)

    def scene(self, name, material, env, mesh=None, tile=0.25, eye=(0.0, 1.4, 2.2)):
        """A plane (or `mesh`) with `material` under `env`, 64x64 pixels."""
        data = {"camera": {"eye": list(eye), "look_at": [0, 0, 0], "fov": 45, "resolution": [64, 64]},
                "environment": {"map": env},
                "materials": {"m": {"type": "bi_scale", "asset": material, "tile_size": tile}},
                "objects": [{"name": "surface", "mesh": mesh or self.plane, "material": "m"}],
                "integrator": {"max_depth": 3}}
        return self.generated.add(self.p(f"{name}.json"), json.dumps(data, indent=1))

    def brt_chain(self, sid, scene, lighting, transfer_args=(), ground_truth=True):
        """Transfer + BRT render (+ ground truth, the BRT render compared against it)."""
        transfer = self.compress(f"transfer.{sid}", f"stability: {sid}: the transfer",
                                 ["transfer", scene, "--srbf", "162", "--directions", "2048", "--bounce-directions",
                                  "256"] + list(transfer_args), self.p(f"{sid}_transfer.brt"), scene=scene)
        self.steps[-1].scene_reads = "transfer"
        gt = self.render(f"{sid}_gt", scene, "ground-truth", 16) if ground_truth else None
        brt = self.render(f"{sid}_brt", scene, "brt", 4, ["--transfer", transfer, "--lighting", lighting],
                          reference=gt)
        return brt, gt

    # -- inputs shared by the cases ------------------------------------------------------
    def _base(self):
        self.plane = self.compress("plane", "stability: a 2 x 2 plane (uvs, normals)",
                                   ["mesh", "--procedural", "plane", "--size", str(SIZE), "--quads", "16"],
                                   self.p("plane.obj"))
        self.dataset = self.add("dataset", "meso", "stability: a tiny rough plate with a hole (8^2 texels)",
                                ["brt-compress", "-q", "meso", "--procedural", "roughhole", "--lights", "icosa:1",
                                 "--views", "icosa:1", "--res", "8", "--spp", "2", "--bounces", "1", "-o",
                                 self.p("roughhole_dataset")], [self.p("roughhole_dataset")])
        self.material = self.compress("material", "stability: its material (CTA)",
                                      ["material", self.dataset, "--clusters", "3", "--btf-ranks", "4,4,4,4,3",
                                       "--votf-ranks", "4,4,4"], self.p("roughhole.brt"), [self.dataset])
        self.sky = self.compress("sky", "stability: a sky with a sun disc of radiance 1e5",
                                 ["sky", "--size", "512", "256", "--sun-elevation", "30"], self.p("sky.exr"))
        self.sky_light = self.compress("light.sky", "stability: its SRBF fit (162 + 16 free lobes)",
                                       ["light", self.sky, "--set", "162", "--free", "16"], self.p("sky.brt"),
                                       [self.sky])

    # -- lighting: sun 1e5, a single pixel (lambda towards 1e6), black --------------------
    def _lighting_cases(self):
        sun = self.scene("sun", self.material, self.sky)
        brt, gt = self.brt_chain("sun", sun, self.sky_light)
        self.case("sun of radiance 1e5", "SRBF fit and BRT under a 1e5 sun disc (free lobes with Ceres)",
                  "energy kept to 1e-3; BRT vs ground truth < 0.3",
                  lambda: self._fit_and_error(self.sky_light, brt, 0.3))

        pixel = self.add("pixel_map", "image", "stability: a 2048 x 1024 black map with one pixel of 1e5",
                         ["oiiotool", "--create", "2048x1024", "3", "--fill:color=1e5,1e5,1e5", "1x1+700+300",
                          "-d", "float", "-o", self.p("pixel.exr")], [self.p("pixel.exr")])
        pixel_light = self.compress("light.pixel", "stability: its SRBF fit (the free lobes narrow towards it)",
                                    ["light", pixel, "--set", "162", "--free", "4"], self.p("pixel.brt"), [pixel])
        pixel_scene = self.scene("pixel", self.material, pixel)
        brt_pixel, _ = self.brt_chain("pixel", pixel_scene, pixel_light, ground_truth=False)
        self.case("single-pixel light", "a light one texel wide: bandwidths towards 1e6, energy kept",
                  "energy kept to 1e-3; largest bandwidth finite and <= 1e6",
                  lambda: self._pixel_check(pixel_light))

        black = self.add("black_map", "image", "stability: an all-black environment",
                         ["oiiotool", "--create", "256x128", "3", "-d", "float", "-o", self.p("black.exr")],
                         [self.p("black.exr")])
        black_light = self.compress("light.black", "stability: its fit", ["light", black, "--set", "42", "--free", "0"],
                                    self.p("black.brt"), [black])
        black_scene = self.scene("black", self.material, black)
        brt_black, gt_black = self.brt_chain("black", black_scene, black_light)
        self.case("black environment", "no light at all: every render exactly black, no 0/0",
                  "largest pixel exactly 0 (ground truth and BRT)",
                  lambda: self._black_check(brt_black, gt_black))

        grazing = self.scene("grazing", self.material, self.sky, eye=(0.0, 0.02, 2.4))
        sunset = self.compress("sky.low", "stability: a sun 1 degree above the horizon",
                               ["sky", "--size", "512", "256", "--sun-elevation", "1"], self.p("sky_low.exr"))
        low_light = self.compress("light.low", "stability: its fit", ["light", sunset, "--set", "162", "--free", "16"],
                                  self.p("sky_low.brt"), [sunset])
        low_scene = self.scene("grazing_low", self.material, sunset, eye=(0.0, 0.02, 2.4))
        b1, _ = self.brt_chain("grazing", grazing, self.sky_light, ground_truth=False)
        b2, _ = self.brt_chain("grazing_light", low_scene, low_light, ground_truth=False)
        path = self.render("grazing_path", grazing, "path", 16)
        self.case("grazing views and lights", "a camera 0.5 degree above the plane; a sun 1 degree above the horizon",
                  "finite images (the views below the dataset's outer ring are clamped to it)",
                  lambda: (f"BRT max {images.stats(b1)['max']:.3g}, low sun max {images.stats(b2)['max']:.3g}, "
                           f"path max {images.stats(path)['max']:.3g}", True))

        dense = self.compress("light.2562", "stability: 2562 uniform SRBFs", ["light", self.sky, "--set", "2562",
                                                                               "--free", "0"],
                              self.p("sky_2562.brt"), [self.sky], estimate=10)
        t2562 = self.compress("transfer.2562", "stability: a transfer on 2562 SRBFs",
                              ["transfer", sun, "--srbf", "2562", "--directions", "16384", "--bounce-directions",
                               "256"], self.p("sun_transfer_2562.brt"), estimate=45, scene=sun)
        self.steps[-1].scene_reads = "transfer"
        b2562 = self.render("sun_brt_2562", sun, "brt", 4, ["--transfer", t2562, "--lighting", dense], reference=gt)
        self.case("2562 SRBFs", "the densest uniform set the spec uses, for lighting and transfer",
                  "BRT vs ground truth within 1.5x of the 162-lobe transfer's (+0.02)",
                  lambda: _within(render_error(b2562), render_error(brt), 1.5, 0.02))

    # -- materials: K-CTA with K = 1, rank 1, no holes, all holes -------------------------
    def _material_cases(self):
        sky = self.sky_light
        k1 = self.compress("material.kcta_k1", "stability: K-CTA with K = 1",
                           ["material", self.dataset, "--method", "kcta", "--k", "1", "--clusters", "3", "--btf-ranks",
                            "4,4,4,4,3", "--votf-ranks", "4,4,4"], self.p("roughhole_k1.brt"), [self.dataset])
        k1_scene = self.scene("kcta_k1", k1, self.sky)
        k1_brt, k1_gt = self.brt_chain("kcta_k1", k1_scene, sky)
        self.case("K-CTA with K = 1", "every view in one cluster: K-CTA reduces to CTA",
                  "material error within 1.05x of CTA's at the same ranks",
                  lambda: _within(self._material_error(k1), self._material_error(self.material), 1.05, 1e-6))

        r1 = self.compress("material.rank1", "stability: rank-1 BTF and VOTF",
                           ["material", self.dataset, "--clusters", "1", "--btf-ranks", "1,1,1,1,1", "--votf-ranks",
                            "1,1,1"], self.p("roughhole_rank1.brt"), [self.dataset])
        r1_scene = self.scene("rank1", r1, self.sky)
        r1_brt, _ = self.brt_chain("rank1", r1_scene, sky, ["--ranks", "1,1", "--clusters", "1"])
        self.case("rank-1 models", "rank-1 material and rank-1 transfer (lobes 1, vertices 1)",
                  "reported relative errors <= 1 (a best rank-1 fit never exceeds the data)",
                  lambda: self._rank1_check(r1, self.p("rank1_transfer.brt")))

        height = self.add("height", "image", "stability: a smooth height field (no holes)",
                          ["oiiotool", "--pattern", "fill:topleft=0:topright=1:bottomleft=1:bottomright=0", "16x16", "1",
                           "-d", "float", "-o", self.p("height.exr")], [self.p("height.exr")])
        solid_ds = self.add("dataset.solid", "meso", "stability: its dataset",
                            ["brt-compress", "-q", "meso", height, "--lights", "icosa:1", "--views", "icosa:1", "--res",
                             "16", "--spp", "2", "--bounces", "1", "-o", self.p("solid_dataset")],
                            [self.p("solid_dataset")], [height])
        solid = self.compress("material.solid", "stability: its material (the VOTF left out)",
                              ["material", solid_ds, "--clusters", "2", "--btf-ranks", "4,4,4,4,3"],
                              self.p("solid.brt"), [solid_ds])
        solid_scene = self.scene("solid", solid, self.sky)
        solid_brt, _ = self.brt_chain("solid", solid_scene, sky, ground_truth=False)
        solid_path = self.render("solid_path", solid_scene, "path", 16)
        self.case("material with no holes", "complete coverage: no VOTF stored, every hit kept",
                  "info says the VOTF is left out; BRT vs bi-scale path tracing < 0.3",
                  lambda: self._solid_check(solid, solid_brt, solid_path))

        # radius 0.7: the hole leaves only slivers at the tile's corners (0.707 from its centre;
        # a hole over all of it is an empty surface, refused by meso).
        open_ds = self.add("dataset.open", "meso", "stability: a plate whose hole covers nearly all the tile",
                           ["brt-compress", "-q", "meso", "--procedural", "roughhole", "--param", "radius=0.7",
                            "--lights", "icosa:1", "--views", "icosa:1", "--res", "8", "--spp", "2", "--bounces", "1",
                            "-o", self.p("open_dataset")], [self.p("open_dataset")])
        holes = self.compress("material.open", "stability: its material (all holes)",
                              ["material", open_ds, "--clusters", "2", "--btf-ranks", "4,4,4,4,3", "--votf-ranks",
                               "4,4,4"], self.p("open.brt"), [open_ds])
        holes_scene = self.scene("open", holes, self.sky)
        holes_brt, holes_gt = self.brt_chain("open", holes_scene, sky)
        self.case("material that is (nearly) all holes", "a hole of radius 0.7 tiles: nearly every ray passes",
                  "BRT vs ground truth < 0.25 (the ground truth's corner slivers, 0.2 % of the tile, are "
                  "below the 8^2-texel VOTF; an opaque plate would be about 1)",
                  lambda: _below(render_error(holes_brt), 0.25))

    # -- geometry: degenerate and sliver triangles, tile sizes 1e-4 to 1 ------------------
    def _geometry_cases(self):
        # a 2 x 2 quad fan, plus a zero-area and a sliver triangle
        raw = self.generated.add(self.p("degenerate_in.obj"),
                                 "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nv 0 0 0\nv 0.5 0 0.5\nv 1 0 1.000001\n"
                                 "f 1 5 2\nf 2 5 3\nf 3 5 4\nf 4 5 1\nf 5 6 6\nf 3 6 7\n")
        mesh = self.compress("mesh.degenerate", "stability: degenerate and sliver triangles through `mesh`",
                             ["mesh", raw], self.p("degenerate.obj"), [raw])
        scene = self.scene("degenerate", self.material, self.sky, mesh=mesh)
        brt, gt = self.brt_chain("degenerate", scene, self.sky_light)
        self.case("degenerate and sliver triangles", "a zero-area and a 1e-6-wide triangle in the macro mesh",
                  "BRT vs ground truth < 0.3", lambda: _below(render_error(brt), 0.3))
        for fraction in (1e-4, 1.0):
            name = f"tile_{fraction:g}"
            tiled = self.scene(name, self.material, self.sky, tile=fraction * SIZE)
            b, _ = self.brt_chain(name, tiled, self.sky_light, ground_truth=False)
            path = self.render(f"{name}_path", tiled, "path", 16)
            self.case(f"tile size {fraction:g} of the object", "texture far below a pixel (mipmap) or one tile "
                      "over the object", "BRT vs bi-scale path tracing < 0.3",
                      lambda b=b, path=path: _below(_relative(b, path), 0.3))

    # -- checks ---------------------------------------------------------------------------
    def case(self, name, checks, bound, check):
        self.cases.append((name, checks, bound, check))

    def lighting_info(self, asset):
        """The fit's energy ratio and largest bandwidth, from the light command's sidecar."""
        f = facts(asset)
        fit = f["hybrid"] or f["uniform"]
        return fit["energy_ratio"], f["bandwidth"][1]

    def _fit_and_error(self, asset, brt, bound):
        energy, _ = self.lighting_info(asset)
        error = render_error(brt)
        return (f"energy {energy:.6f}, BRT vs GT {error:.4f}", abs(energy - 1) < 1e-3 and error < bound)

    def _pixel_check(self, asset):
        energy, top = self.lighting_info(asset)
        return (f"energy {energy:.6f}, largest lambda {top:.4g}", abs(energy - 1) < 1e-3 and 0 < top <= 1e6)

    def _black_check(self, brt, gt):
        a, b = images.stats(brt)["max"], images.stats(gt)["max"]
        return (f"BRT max {a:g}, ground truth max {b:g}", a == 0 and b == 0)

    def _material_error(self, material):
        return facts(material)["btf"]["relative_error"]

    def _rank1_check(self, material, transfer):
        btf = self._material_error(material)
        t = [o["relative_error"] for o in facts(transfer)["objects"]]
        return (f"BTF {btf:.4f}, transfer {', '.join(f'{x:.4f}' for x in t)}",
                btf <= 1 and bool(t) and all(x <= 1 for x in t))

    def _solid_check(self, material, brt, path):
        skipped = facts(material)["votf"] is None
        error = _relative(brt, path)
        return (f"VOTF {'left out' if skipped else 'STORED'}, BRT vs path {error:.4f}", skipped and error < 0.3)

    def check(self):
        """Rows (case, checks, measured, bound, ok), after the steps ran."""
        bad = []
        for img in self.images:
            s = images.stats(img)
            if s["nan"] or s["inf"]:
                bad.append(f"{os.path.basename(img)}: {s['nan']:.0f} NaN, {s['inf']:.0f} Inf")
        written = [o for step in self.steps for o in step.outputs if o.endswith(".json")]
        for path in written:
            with open(path) as f:
                where = non_finite(json.load(f))
            if where:
                bad.append(f"{os.path.basename(path)}: not finite at {', '.join(where[:3])}")
        rows = [{"case": "every image and tool output", "checks": "no NaN or Inf anywhere",
                 "measured": "; ".join(bad) or f"{len(self.images)} images, {len(written)} JSON facts: all finite",
                 "bound": "none", "ok": not bad}]
        for name, checks, bound, fn in self.cases:
            try:
                measured, ok = fn()
            except (OSError, ValueError, KeyError, TypeError) as e:
                measured, ok = f"could not measure: {e}", False
            rows.append({"case": name, "checks": checks, "measured": measured, "bound": bound, "ok": bool(ok)})
        return rows

    def write(self, rows):
        lines = ["| case | what it checks | measured | bound | result |", "|---|---|---|---|---|"]
        lines += [f"| {r['case']} | {r['checks']} | {r['measured']} | {r['bound']} | {'pass' if r['ok'] else 'FAIL'} |"
                  for r in rows]
        write_text(os.path.join(self.report_dir, "stability.md"), "\n".join(lines) + "\n")


def _relative(image, reference):
    """Relative L2 difference of two EXRs."""
    return images.relative_difference(image, reference)


def _below(x, bound):
    return (f"{x:.4f}", x < bound)


def _within(x, base, factor, slack):
    return (f"{x:.4f} (against {base:.4f})", x <= base * factor + slack)
