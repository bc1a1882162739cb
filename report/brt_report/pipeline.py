"""The work a report needs for one scene, as steps (steps.Step), with the skip rules
applied and said: README "brt-report" lists the steps and the rules."""

import json
import os

from . import facts as facts_of
from . import scenes
from .steps import Step, with_sidecar

# What every scene entry of a config may set (README "brt-report", the config keys; their
# types and ranges: report-config.schema.json beside it).
DEFAULTS = {
    "scene": None,                   # required: the scene file, relative to the config
    "name": None,                    # default: the scene file's name
    "lighting": {"set": 642, "free": 64},
    "ground_truth_spp": 128,
    "path_tracer_spp": [4, 16, 64],  # the plain path tracer's progression (error against time)
    "bi_scale_path_spp": 64,
    "brt_spp": 16,
    "fps_frames": 36,
    "fps_resolution": None,          # [w, h]: the FPS runs at another resolution than the scene's
    "transfer": {"ranks": [64, 12], "srbf": 642},
    "sharp_lights": 4,               # BRT's traced sharp lights (0: all light through the transfer)
    "environments": [],              # more lightings: {"name", "sky": [brt-compress sky options]} or {"name", "map"}
    "variants": ["materials", "kcta", "near_lossless", "direct_only", "no_votf", "no_meso_visibility"],
}
MATERIAL_METHODS = ["raw", "nsvd", "cta", "kcta"]
# A material's compression on 2 cores, by method: measured on the 81 x 81 sponge dataset
# (the table run at 18be255: 17, 6, 11 and 53 s).
MATERIAL_SECONDS = {"raw": 14, "nsvd": 5, "cta": 11, "kcta": 50}


def scene_settings(entry, config_dir, where):
    """A validated scene entry (the schema checked its keys and types) with its defaults."""
    s = {**DEFAULTS, **entry}
    s["scene"] = os.path.normpath(os.path.join(config_dir, entry["scene"]))
    if not os.path.exists(s["scene"]):
        raise ValueError(f"{where}.scene: {s['scene']}: no such file")
    s["name"] = s["name"] or os.path.splitext(os.path.basename(s["scene"]))[0]
    names = [e["name"] for e in s["environments"]]
    for k, e in enumerate(s["environments"]):
        if names.count(e["name"]) > 1:
            raise ValueError(f"{where}.environments[{k}].name: '{e['name']}' is used twice")
        if "map" in e:
            e["map"] = os.path.normpath(os.path.join(config_dir, e["map"]))
            if not os.path.exists(e["map"]):
                raise ValueError(f"{where}.environments[{k}].map: {e['map']}: no such file")
    return s


def asset_steps(scene_path, name, brt=False):
    """Steps building the scene's assets/ files (meso simulation, material compression,
    meshes; with `brt` also its "brt" key's lighting and transfer) from recipes.json beside
    it, and the material recipes by asset path."""
    folder = os.path.dirname(os.path.abspath(scene_path))
    recipes = scenes.recipes(scene_path)
    steps, material_recipes, samples = [], {}, {}
    scene = scenes.load(scene_path)
    for asset in scenes.referenced_assets(scene, brt):
        if asset not in recipes:
            if not os.path.exists(os.path.join(folder, asset)):
                raise ValueError(f"{scene_path}: {asset} does not exist and recipes.json beside it has no recipe")
            continue
        for k, args in enumerate(recipes[asset]):
            outputs = [os.path.normpath(os.path.join(folder, args[i + 1])) for i, a in enumerate(args) if a == "-o"]
            # An argument is an input when it names a file: a path, or a name in the scene's folder.
            inputs = [os.path.normpath(os.path.join(folder, a)) for a in args[1:]
                      if not a.startswith("-") and ("/" in a or os.path.exists(os.path.join(folder, a)))
                      and os.path.normpath(os.path.join(folder, a)) not in outputs]
            kind = args[0]
            if kind == "transfer":  # it reads what the scene names, which the recipes before it build
                inputs += [os.path.normpath(os.path.join(folder, a)) for a in scenes.referenced_assets(scene)]
            why = {"meso": f"the dataset (BTF + VOTF) behind {asset}",
                   "material": f"the compressed material {asset} the scene names",
                   "mesh": f"the macro mesh {asset} (uvs, normals, subdivision)",
                   "light": f"the SRBF lighting {asset} of the scene's \"brt\" key",
                   "transfer": f"the transfer {asset} of the scene's \"brt\" key"}.get(kind, asset)
            argv = ["brt-compress", "-q"] + args
            steps.append(Step(f"{name}.asset.{os.path.basename(asset)}.{k}", kind, why, argv,
                              with_sidecar(argv, outputs), inputs, folder, asset_seconds(args, samples)))
            if kind == "meso":
                samples[_option(args, "-o", "")] = (_directions(_option(args, "--lights", "bonn81"))
                                                    * _directions(_option(args, "--views", "bonn81"))
                                                    * int(_option(args, "--res", "32")) ** 2)
            if kind == "material":
                material_recipes[os.path.normpath(os.path.join(folder, asset))] = args
    return steps, material_recipes


def _directions(spec):
    """How many directions a meso --lights/--views set has (brt-compress's direction_set;
    an icosa set's upper hemisphere is about 45 % of its sphere's vertices)."""
    base, _, horizon = spec.partition("+")
    level = base.partition(":")[2]
    # A set brt-compress refuses counts as bonn81 here: the step itself names the error.
    upper = round(0.45 * (10 * 4 ** int(level) + 2)) if level.isdigit() and int(level) <= 5 else 81
    return (upper + (24 if horizon else 0)) * (2 if base == "bonn162" or base.startswith("icosa-both") else 1)


def asset_seconds(args, samples):
    """A recipe's run time on 2 cores, from its arguments and (samples) the lights x views x
    texels of the datasets the recipes before it simulate: fitted to the table runs' assets
    (meshes 0.4-3.3 s, datasets 16-55 s; materials 5.5-20 s built for x86-64-v4, 9-34 s for
    plain x86-64) within 1.4x, and to the small sponge's (1.3 s, 1.1 s)."""
    kind = args[0]
    if kind == "mesh":
        if "--charts" in args:  # the automatic atlas of a procedural mesh
            return 3.0
        if "--subdivide" in args:
            return 0.9
        return 0.4 + int(_option(args, "--quads", "0")) / 500
    if kind == "meso":  # simulated per light direction and texel
        lights = _directions(_option(args, "--lights", "bonn81"))
        res, spp = int(_option(args, "--res", "32")), int(_option(args, "--spp", "8"))
        return 1 + 21 * lights / 81 * (res / 32) ** 2 * spp / 8 * int(_option(args, "--bounces", "2")) / 2
    if kind == "material":  # its tensors grow with the dataset it reads
        return 7.5 * (samples.get(args[1], 81 * 81 * 32 ** 2) / (81 * 81 * 32 ** 2)) ** 0.8
    return {"light": 40, "transfer": 240}.get(kind, 5)


class ScenePlan:
    """The steps of one scene entry, and where their results are (for the report). Until
    the scene's assets are built its facts are unknown, and only the asset steps are
    planned (`complete` is False): the rest is planned from the facts once they are."""

    def __init__(self, settings, report_dir, facts, generated):
        self.s = settings
        self.name = settings["name"]
        self.scene = settings["scene"]
        self.folder = os.path.dirname(os.path.abspath(self.scene))
        self.work = os.path.join(report_dir, "work", self.name)
        self.generated = generated
        self.steps = []
        self.notes = []   # skip rules applied, said in the plan and the report
        self.renders = {}  # role -> render output (.exr; its .json holds the numbers)
        self.transfers = {}  # variant -> transfer asset
        self.indirect = {}  # variant -> its transfer of the bounces only (sharp lights)
        self.environments = []  # the further environments' names, in order
        self._asset_steps()
        self.facts = facts.of(self.scene)
        self.complete = self.facts is not None
        if not self.complete:
            self.notes.append(f"the rest of its steps are planned once its assets are built ({self._unplanned_why(facts)})")
            return
        self._lighting_step()
        self._material_steps()
        self._transfer_steps()
        self._render_steps()
        self._environment_steps()

    def _unplanned_why(self, facts):
        """Why the scene's facts are not known yet: a missing asset its own steps will build
        is the usual reason, said as such; anything else (an asset there but unreadable
        included) is brt-compress's own error."""
        why = facts.failed.get(os.path.abspath(self.scene), "not known yet")
        outputs = [os.path.abspath(os.path.join(st.cwd, o)) for st in self.steps for o in st.outputs]
        unbuilt = any(o in why and not os.path.exists(o) for o in outputs)
        return "they are not built yet" if unbuilt else why

    def path(self, *parts):
        return os.path.join(self.work, *parts)

    def add(self, step_id, kind, why, argv, outputs, inputs=(), estimate=1.0, skip="", cwd=".", checkpoint="",
            scene=""):
        step = Step(f"{self.name}.{step_id}", kind, why, argv, with_sidecar(argv, outputs), list(inputs), cwd,
                    estimate, skip, checkpoint, scene)
        self.steps.append(step)
        return step

    def _asset_steps(self):
        steps, self.material_recipes = asset_steps(self.scene, self.name)
        self.steps += steps

    def _lighting_step(self):
        env = self.facts["environment"]["map"]
        if not env:
            raise ValueError(f"{self.scene}: BRT needs an environment map (environment.map) to fit SRBF lighting to")
        self.lighting = self._light(env, "lighting.brt", "the environment's SRBF lighting, for every BRT render")

    def _light(self, env, name, why, step_id="light"):
        lighting = self.s["lighting"]
        out = self.path(name)
        self.add(step_id, "light", why,
                 ["brt-compress", "-q", "light", env, "-o", out, "--set", str(lighting["set"]),
                  "--free", str(lighting["free"])], [out], [env],
                 estimate=8 + 14 * lighting["set"] / 642)  # measured (x86-64-v4): 26 s at 642 lobes, 64 s at 2562
        return out

    # -- material variants: raw, N-SVD, CTA, K-CTA of each bi_scale material's dataset -------
    def _material_steps(self):
        self.material_variants = {}  # method -> {material name: asset}
        self.variant_rows = {}  # method -> {material name: its light basis rows, estimated}
        used = facts_of.used_materials(self.facts)
        self.materials = {n: m for n, m in facts_of.bi_scale_materials(self.facts).items() if n in used}
        self.has_votf = any(m["votf"] for m in self.materials.values())
        self.rows = {n: m["light_basis"] for n, m in self.materials.items()}
        for name, m in self.materials.items():
            if not m["votf"]:
                self.notes.append(f"material '{name}': no VOTF stored (coverage complete or none in the "
                                  "dataset): no occlusion test on it anywhere")
        if "materials" not in self.s["variants"] or not self.materials:
            self.material_variants = {"scene": {}}
            return
        for name, m in self.materials.items():
            recipe = self.material_recipes.get(os.path.abspath(m["asset"]))
            if not recipe:
                self.notes.append(f"material '{name}': no recipe, so no raw/N-SVD/CTA/K-CTA variants")
                continue
            dataset = os.path.join(self.folder, recipe[1])
            options = _without(recipe[2:], {"-o", "--method"})
            scene_method = _option(recipe, "--method", "cta")
            for method in MATERIAL_METHODS:
                if method == scene_method:
                    self.material_variants.setdefault(method, {})
                    continue
                out = self.path(f"material_{name}_{method}.brt")
                argv = (["brt-compress", "-q", "material", dataset, "-o", out]
                        + (["--method", "nsvd", "--btf-ranks", "0,0,0,0,0", "--votf-ranks", "0,0,0"]
                           if method == "raw" else options + ["--method", method]))
                self.add(f"material.{name}.{method}", "material",
                         f"material '{name}' compressed by {method} (Fig. 9.8: what the material's compression costs)",
                         argv, [out], [dataset], estimate=MATERIAL_SECONDS[method])
                self.material_variants.setdefault(method, {})[name] = out
                self.variant_rows.setdefault(method, {})[name] = _light_rows(dataset, method, options, self.rows[name])

    # -- transfers ------------------------------------------------------------------------
    def _skip_rules(self):
        """What the scene's transfer leaves out (said in self.notes): bounces and macro
        visibility rays for a lone convex object, bounces for a direct-only scene."""
        self.bounces, self.transfer_flags = 2, []
        convex = facts_of.lone_convex_object(self.facts)
        depth = self.facts["integrator"]["max_depth"]
        if convex:
            self.notes.append(f"'{convex}' is a lone convex object: no macro visibility rays (--unoccluded) and "
                              "no bounces (nothing to inter-reflect with)")
            self.transfer_flags.append("--unoccluded")
            self.bounces = 0
        elif depth <= 2:
            self.notes.append(f"integrator.max_depth {depth}: direct light only, no bounces in the transfer")
            self.bounces = 0
        if not self.has_votf:
            self.notes.append("no material has a VOTF: the transfer traces no occlusion tests on them")
        used = facts_of.used_materials(self.facts)
        if self.bounces and all(self.facts["materials"][m].get("grey") for m in used):
            self.notes.append("every material is grey: the bounces are computed in one colour channel, not three")

    def _transfer_estimate(self, lobes, bounces, codings, lobe_rank, rows_of=None):
        """Seconds on 2 cores, stage by stage (the coefficients fitted to the transfers of the
        level-2 bunny, BunnyPlane at 2562 lobes and the 75k-vertex Teapot built for plain
        x86-64, then scaled stage by stage by brt_transfer_bench's ratio of an x86-64-v4 build
        to that one: sample 0.89, bases 0.36, direct 0.90, bounces 0.73, compression 0.55;
        docs/design.md, the report's plan): per object of V vertices and R light-basis rows
        (a Lambert object 1), light from below twice the rays."""
        sample = bases = direct = bounce = compression = 0.0
        for o in self.facts["objects"]:
            v = o["vertices"]
            m = self.facts["materials"].get(o["material"] or "", {})
            rows = {**self.rows, **(rows_of or {})}.get(o["material"], 1)
            sides = 2 if m.get("lit_from_below") else 1
            sampled = v / max(1, v // 2048)  # the lobe sample: every (V / 2048)th vertex
            sample += 2.6e-8 * sampled * rows * lobes
            bases += 6.1e-12 * sampled * rows * lobes * lobes  # the sample's scatter, a GEMM
            lambert = o["material"] not in self.rows  # its rays cost per vertex: no table to read
            direct += sides * v * (rows * (3.15e-6 + 1.08e-9 * lobes) + (2.25e-4 if lambert else 0))
            bounce += bounces * sides * v * (rows * 4.4e-6 + (1.46e-4 if lambert else 0))
            compression += codings * v * rows * 1.8e-5 * lobe_rank / 64
        # An eigen-decomposition per object, two at a time.
        bases += (len(self.facts["objects"]) + 1) // 2 * 5.8e-10 * lobes ** 3
        return 5 + sample + bases + direct + bounce + compression

    def _transfer_bytes(self, lobes, lobe_rank, clusters, rows_of=None):
        """The asset's size, estimated (a BRT render's load time grows with it): per cluster
        its lobe basis (lobes x lobe rank floats) and its coding, which grows with the light
        basis rows R (fitted to the table run's assets, within 10 %); per vertex its
        coordinates."""
        total = 0.0
        for o in self.facts["objects"]:
            v = o["vertices"]
            rows = {**self.rows, **(rows_of or {})}.get(o["material"], 1)
            k = clusters or min(180, max(1, v // 200))
            total += k * (4 * lobes * lobe_rank + 30 * rows * rows + 157 * rows * lobe_rank) + 52 * v
        return total

    def _transfer(self, variant, why, scene_file, options=None, flags=(), skip="", kcta=False, direct=False,
                  rows_of=None):
        """A transfer step: the scene's settings with `options` replacing some and `flags` added.
        From the same precompute it may also code `kcta` (K-CTA, `variant` then the CTA coding
        its rounds start from) and `direct` (the direct light alone, by CTA). `rows_of`: light
        basis rows per material where the scene's own do not apply (a material variant's)."""
        t = self.s["transfer"]
        ranks = t.get("ranks", [64, 12])
        merged = {"--srbf": str(t.get("srbf", 642)),
                  "--ranks": "auto" if ranks == "auto" else ",".join(map(str, ranks)), "--bounces": str(self.bounces),
                  **(options or {})}
        inputs = []
        scale = 1.0  # of the compression's time
        if merged["--ranks"] == "auto":
            if variant == "cta":
                scale *= 1.7  # the search's trial codings (the demo's: 43 s against 26 s at fixed ranks)
                merged["--error-target"] = str(t.get("error_target", 0.05))
                flags = list(flags) + [x for name, e in sorted(t.get("error_targets", {}).items())
                                       for x in ("--error-target-of", f"{name}={e}")]
            else:  # a variant is compressed at the ranks the scene's transfer chose
                del merged["--ranks"]
                merged["--ranks-from"] = self.transfers["cta"]
                inputs = [self.transfers["cta"], self.transfers["cta"] + ".json"]
        out = self.path(f"transfer_{variant}.brt")
        # The lobe rank coded (each lobe coordinate is a feature): auto and --ranks-from as the default.
        ranks_given = merged.get("--ranks", "auto") != "auto"
        lobe_rank = min(int(merged["--ranks"].split(",")[0]) if ranks_given else 64, int(merged["--srbf"]))
        # With sharp lights, their bounce light comes from the transfer of the bounces alone.
        indirect = self.s["sharp_lights"] > 0 and merged["--bounces"] != "0"
        written = {variant: out}  # variant -> its asset
        if kcta:
            merged["--method"] = "kcta"
            scale *= 1.3  # K-CTA's rounds after CTA's (at level 2 its coding took 6 min against CTA's 5.3)
            written["kcta"] = self.path("transfer_kcta.brt")
        main = written["kcta" if kcta else variant]  # -o: its sidecar is with_sidecar's
        argv = ["brt-compress", "-q", "transfer", scene_file, "-o", main]
        argv += [x for kv in merged.items() for x in kv] + self.transfer_flags + list(flags)
        twins = {v: p[:-4] + "_indirect.brt" for v, p in written.items()} if indirect else {}
        if kcta:
            argv += ["--cta-output", out]
        if indirect:
            argv += ["--indirect", twins["kcta" if kcta else variant]] + (["--cta-indirect", twins[variant]] if kcta else [])
        if direct:
            written["direct"] = self.path("transfer_direct.brt")
            argv += ["--direct-output", written["direct"]]
        outputs = [main] + [x for p in list(written.values()) + list(twins.values()) if p != main
                            for x in (p, p + ".json")]
        # Its codings: the transfer (and its bounce twin), K-CTA's rounds, the direct light's.
        codings = (2 if indirect else 1) * scale + (1 if direct else 0)
        estimate = self._transfer_estimate(int(merged["--srbf"]), int(merged["--bounces"]), codings, lobe_rank, rows_of)
        size = self._transfer_bytes(int(merged["--srbf"]), lobe_rank, int(merged.get("--clusters", 0)), rows_of)
        self.transfer_bytes.update({p: size for p in list(written.values()) + list(twins.values())})
        step = self.add(f"transfer.{variant}", "transfer", why, argv, outputs, inputs, estimate=estimate, skip=skip,
                        checkpoint=written["kcta" if kcta else variant] + ".checkpoint", scene=scene_file)
        step.scene_reads = "transfer"
        if not skip:
            self.transfers.update(written)
            self.indirect.update(twins)

    def _transfer_steps(self):
        self.transfer_bytes = {}  # asset -> its size, estimated
        self._skip_rules()
        variants = self.s["variants"]
        kcta = "kcta" in variants
        direct = "direct_only" in variants and self.bounces > 0
        self._transfer("cta", "the scene's transfer (SRBF + CTA): BRT's main render, its FPS and Table 9.4's column"
                       + (", and from the same precompute the transfer by K-CTA (which starts from CTA's clusters: "
                          "the decomposition's last row)" if kcta else "")
                       + (" and the direct light alone (Fig. 9.9 left: what the bounces add)" if direct else ""),
                       self.scene, kcta=kcta, direct=direct)
        if "direct_only" in variants and not direct:
            self.notes.append("direct_only: the scene's transfer is direct only already")
        if "near_lossless" in variants:
            lobes = self.s["transfer"].get("srbf", 642)
            self._transfer("near_lossless", f"the transfer at lobe rank {lobes} and vertex rank 256 (about "
                           "lossless in both modes): what the SRBF projection and vertex interpolation alone cost",
                           self.scene, {"--ranks": f"{lobes},256"})
        if "no_meso_visibility" in variants:
            self._transfer("no_meso_visibility", "baseline: macro transfer without meso-scale visibility (shadow "
                           "rays ignore the VOTF's holes)", self.scene, flags=["--no-meso-visibility"],
                           skip="" if self.has_votf else "no material has a VOTF: the same as the scene's transfer")
        for method, assets in self.material_variants.items():
            if assets:  # the scene's own material (no replaced assets) is the main transfer's
                self._transfer(f"material_{method}", f"BRT with the {method} material (Fig. 9.8)",
                               self.material_scene(method), rows_of=self.variant_rows.get(method))

    def material_scene(self, method):
        """The scene file rendering with `method`'s materials (the scene itself for its own)."""
        assets = self.material_variants[method]
        if not assets:
            return self.scene
        return self.generated.add(self.path(f"scene_material_{method}.json"), scenes.variant(self.scene, assets))

    # -- renders --------------------------------------------------------------------------
    def _render(self, role, why, scene_file, args, spp, reference=True, kind="render", cost=1e-6,
                references=("ground_truth", "ground_truth_2"), versus=None):
        """A render step; `versus`: the role of the render a baseline is measured against (its
        distance from it in units of the ground truths' noise)."""
        out = self.path("renders", f"{role}.exr")
        w, h = self.facts["camera"]["resolution"]
        argv = ["brt-render", "-q", scene_file, "-o", out, "--spp", str(spp)] + args
        inputs = [a for a in args if a.endswith(".brt")]
        if reference:  # two ground truths: errors with their noise taken out
            for gt in references:
                argv += ["--reference", self.renders[gt]]
                inputs.append(self.renders[gt])
        if versus:
            argv += ["--versus", self.renders[versus]]
            inputs.append(self.renders[versus])
        self.add(f"render.{role}", kind, why, argv, [out, out[:-4] + ".json"], inputs,
                 estimate=1 + self._load_seconds(args, scene_file) + w * h * spp * cost, scene=scene_file)
        self.renders[role] = out

    def _load_seconds(self, args, scene_file):
        """What a render spends before its first sample (fitted to the table run's renders):
        the ground truth's explicit geometry (building it and its BVH, about 1 us a
        triangle), bi-scale path tracing's set-up per material, BRT's reading its transfers,
        and the plugin's set-up of an uncompressed material (3.1-3.6 s for the 81 x 81 sponge)."""
        raw = self.material_variants.get("raw")
        return (3.5 * len(raw) if raw and scene_file == self.material_scene("raw") else 0.0) + self._load(args)

    def _load(self, args):
        mode = _option(args, "--mode", "")
        if mode == "ground-truth":
            return 1.05e-6 * facts_of.ground_truth_triangles(self.facts)
        if mode == "path":
            return 4.0 * len(self.materials)
        if mode == "brt":
            assets = [_option(args, key, "") for key in ("--transfer", "--indirect-transfer")]
            return 0.4 + 7.4e-9 * sum(self.transfer_bytes.get(a, 0) for a in assets if a)
        return 0.0

    def brt_args(self, variant, lighting=None, sharp=True):
        """brt-render's options for BRT with a transfer variant: its sharp lights traced, their
        bounce light from its transfer of the bounces alone."""
        args = ["--mode", "brt", "--transfer", self.transfers[variant], "--lighting", lighting or self.lighting]
        if sharp and self.s["sharp_lights"] > 0:
            args += ["--sharp-lights", str(self.s["sharp_lights"])]
            if variant in self.indirect:
                args += ["--indirect-transfer", self.indirect[variant]]
        return args

    def _render_steps(self):
        s = self.s
        # Two, at seeds no other render uses (the noise-free error needs references independent
        # of each other and of what they measure).
        self._render("ground_truth", "the explicit-geometry ground truth every error is measured against",
                     self.scene, ["--mode", "ground-truth", "--seed", "1001"], s["ground_truth_spp"], reference=False,
                     cost=7.5e-7)
        self._render("ground_truth_2", "a second ground truth at another seed: takes its noise out of every error",
                     self.scene, ["--mode", "ground-truth", "--seed", "1002"], s["ground_truth_spp"],
                     reference=False, cost=7.5e-7)
        for spp in s["path_tracer_spp"]:
            self._render(f"path_tracer_{spp}spp", "the path tracer's error against time (another seed)", self.scene,
                         ["--mode", "ground-truth", "--seed", "1"], spp, cost=7.5e-7)
        for method in self.material_variants:
            scene_file = self.material_scene(method)
            self._render(f"bi_scale_path_{method}", f"bi-scale path tracing with the {method} material: the "
                         "error of the material itself", scene_file, ["--mode", "path", "--seed", "1"],
                         s["bi_scale_path_spp"], cost=5e-7)
        fps_scene = (self.generated.add(self.path("scene_fps.json"),
                                        scenes.variant(self.scene, resolution=s["fps_resolution"]))
                     if s["fps_resolution"] else self.scene)
        for variant, transfer in self.transfers.items():
            scene_file = self.material_scene(variant[9:]) if variant.startswith("material_") else self.scene
            brt = self.brt_args(variant)
            why = f"BRT with the {variant} transfer"
            self._render(f"brt_{variant}", why + " (error)", scene_file, brt, s["brt_spp"], cost=2e-7,
                         versus="brt_cta" if variant == "no_meso_visibility" else None)
            self._render(f"brt_{variant}_1spp", why + " at 1 spp (error and time of one frame)", scene_file, brt, 1,
                         cost=2e-7)
            frames = ["--frames", str(s["fps_frames"]), "--orbit", "360"]
            fps_file = fps_scene if scene_file == self.scene else scene_file
            self._render(f"fps_{variant}", why + ": frames per second over a camera orbit", fps_file, brt + frames, 1,
                         reference=False, cost=2e-7 * s["fps_frames"])
            if variant == "cta":
                self._render("fps_cta_aa", "BRT frames per second with visibility anti-aliasing", fps_file,
                             brt + frames + ["--visibility-aa"], 1, reference=False, cost=3e-7 * s["fps_frames"])
                if "no_votf" in s["variants"]:
                    self._render("brt_no_votf", "baseline: BRT without the VOTF (no holes, no silhouettes)",
                                 self.scene, brt + ["--no-votf"], s["brt_spp"], cost=2e-7, versus="brt_cta")
                self._render("brt_cta_aa", "BRT with visibility anti-aliasing (error)",
                             self.scene, brt + ["--visibility-aa"], s["brt_spp"], cost=3e-7)
                if s["sharp_lights"] > 0:
                    self._render("brt_no_sharp_lights", "baseline: BRT with all the light through the transfer "
                                 "(no traced sharp lights)", self.scene, self.brt_args("cta", sharp=False),
                                 s["brt_spp"], cost=2e-7, versus="brt_cta")

    # -- more environments: the same scene and transfer under other lighting ---------------
    def _environment_steps(self):
        if "cta" not in self.transfers:
            return
        for e in self.s["environments"]:
            name = e["name"]
            if "sky" in e:
                env = self.path(f"env_{name}.exr")
                self.add(f"env.{name}", "sky", f"the environment '{name}' (brt-compress sky)",
                         ["brt-compress", "-q", "sky", "-o", env] + list(e["sky"]), [env], estimate=5)
            else:
                env = e["map"]
            scene_file = self.generated.add(self.path(f"scene_env_{name}.json"),
                                            scenes.variant(self.scene, environment=env))
            lighting = self._light(env, f"lighting_{name}.brt", f"the SRBF lighting of environment '{name}'",
                                   f"light.{name}")
            gts = (environment_role(name, "ground_truth"), environment_role(name, "ground_truth_2"))
            for gt, seed in zip(gts, ("1001", "1002")):
                self._render(gt, f"a ground truth under '{name}' (two seeds: errors without their noise)", scene_file,
                             ["--mode", "ground-truth", "--seed", seed],
                             e.get("ground_truth_spp", self.s["ground_truth_spp"]),
                             reference=False, cost=7.5e-7)
            self._render(environment_role(name, "bi_scale_path"), f"bi-scale path tracing under '{name}'", scene_file,
                         ["--mode", "path", "--seed", "1"], self.s["bi_scale_path_spp"], cost=5e-7, references=gts)
            self._render(environment_role(name, "brt"), f"BRT under '{name}'", scene_file, self.brt_args("cta", lighting),
                         self.s["brt_spp"], cost=2e-7, references=gts)
            if self.s["sharp_lights"] > 0:
                self._render(environment_role(name, "brt_no_sharp_lights"), f"BRT under '{name}' without traced sharp lights",
                             scene_file, self.brt_args("cta", lighting, sharp=False), self.s["brt_spp"], cost=2e-7,
                             references=gts, versus=environment_role(name, "brt"))
            self.environments.append(name)


def environment_role(environment, role):
    """A render's role under a further environment: apart from the scene's own roles and the
    material variants' (an environment may be named "cta" or "2")."""
    return f"env.{environment}.{role}"


def _light_rows(dataset, method, options, scene_rows):
    """The light basis rows a material variant will have, for its transfer's estimate (the
    transfer's stages scale with them): raw keeps every light direction, N-SVD its light
    rank, CTA and K-CTA a light rank per view cluster (`scene_rows` when the dataset's
    manifest cannot be read)."""
    try:
        with open(os.path.join(dataset, "manifest.json")) as f:
            manifest = json.load(f)
        lights, views = len(manifest["lights"]), len(manifest["views"])
    except (OSError, ValueError, KeyError, TypeError):
        return scene_rows
    rank = int(_option(options, "--btf-ranks", "16").split(",")[0]) or lights
    if method == "raw":
        return lights
    if method == "nsvd":
        return min(rank, lights)
    return min(rank, lights) * min(int(_option(options, "--clusters", "8")), views)


def _option(args, name, default):
    return args[args.index(name) + 1] if name in args else default


def _without(args, names):
    """args without the options in `names` and their values."""
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a in names:
            skip = True
            continue
        out.append(a)
    return out
