"""brt-report end to end on a tiny scene: the plan comes before any work, a second run
reuses every step, a changed setting reruns only what depends on it, the report's files
are written with the numbers of the renders, and index.html loads every image in
headless Chromium."""

import csv
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402
from brt_report import facts as facts_of  # noqa: E402


def config(folder, scene, **settings):
    entry = {"scene": scene, "ground_truth_spp": 16, "path_tracer_spp": [1, 4], "bi_scale_path_spp": 4,
             "brt_spp": 4, "fps_frames": 4, "lighting": {"set": 42, "free": 4},
             "transfer": {"srbf": 162, "ranks": [16, 4]}, "variants": ["kcta", "direct_only", "no_votf"],
             "spec": {"clusters": "100"},
             "environments": [{"name": "low_sun", "sky": ["--size", "64", "32", "--sun-elevation", "10",
                                                          "--sun-radius", "3"]}]}
    entry.update(settings)
    path = os.path.join(folder, "config.json")
    with open(path, "w") as f:
        json.dump({"title": "tiny", "scenes": [entry]}, f)
    return path


def ran_steps(output):
    return re.findall(r"^== (\S+):", output, re.MULTILINE)


class ReportPipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = support.temp_dir()
        cls.dir = cls.tmp.name
        cls.scene = support.tiny_scene(cls.dir)
        cls.config = config(cls.dir, cls.scene)
        cls.out = os.path.join(cls.dir, "report")
        cls.code, cls.first = support.run([support.REPORT, "run", cls.config, "-o", cls.out])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_plan_is_printed_before_any_step_runs(self):
        self.assertEqual(self.code, 0, self.first)
        plan = self.first.index("plan: ")
        self.assertLess(plan, self.first.index("== "))
        self.assertIn("estimated time:", self.first[:self.first.index("== ")])
        # every planned step says why it is needed
        self.assertEqual(self.first[:self.first.index("== ")].count("why: "),
                         int(re.search(r"plan: (\d+) steps", self.first)[1]))

    def test_second_run_reuses_everything_and_a_changed_setting_reruns_only_its_steps(self):
        self.assertEqual(self.code, 0, self.first)
        code, again = support.run([support.REPORT, "run", self.config, "-o", self.out])
        self.assertEqual(code, 0, again)
        self.assertEqual(ran_steps(again), [], again)
        self.assertNotIn(": run, about", again)
        # More BRT samples: only the BRT error renders run again, no transfer, no ground truth.
        changed = config(self.dir, self.scene, brt_spp=8)
        code, third = support.run([support.REPORT, "run", changed, "-o", self.out])
        self.assertEqual(code, 0, third)
        steps = ran_steps(third)
        self.assertTrue(steps, third)
        self.assertTrue(all(re.search(r"\.render\.(env\.[^.]+\.)?brt", s) for s in steps), steps)
        self.assertNotIn("tiny.render.ground_truth", steps)
        config(self.dir, self.scene)  # back, for the other tests

    def test_a_rebuilt_renderer_or_plugin_reruns_the_renders_only(self):
        # The same version string, other bytes: a copy of brt-render whose plugin has one
        # byte more (as a rebuild would change it). Planned only (--dry-run).
        self.assertEqual(self.code, 0, self.first)
        with support.temp_dir() as copy:
            render = os.path.join(copy, "brt-render")
            shutil.copy(support.TOOLS["brt-render"], render)
            plugin = os.path.join(os.path.dirname(support.TOOLS["brt-render"]), "brt_shading.so")
            shutil.copy(plugin, os.path.join(copy, "brt_shading.so"))
            code, plan = support.run([support.REPORT, "run", self.config, "-o", self.out, "--dry-run"],
                                     env={"BRT_RENDER": render})
            self.assertEqual(code, 0, plan)
            self.assertNotIn(": run, about", plan)  # the same bytes: all reused
            with open(os.path.join(copy, "brt_shading.so"), "ab") as f:
                f.write(b"\0")
            code, plan = support.run([support.REPORT, "run", self.config, "-o", self.out, "--dry-run"],
                                     env={"BRT_RENDER": render})
            self.assertEqual(code, 0, plan)
            planned = re.findall(r"\] (\S+): (run|reuse)", plan)
            self.assertTrue(planned, plan)
            for step, status in planned:
                self.assertEqual(status, "run" if ".render." in step else "reuse", (step, plan))

    def test_the_plan_estimates_the_ground_truths_geometry(self):
        # Its load time grows with the explicit geometry: the estimate from scene-facts (uv
        # area, tile size, the tile's triangles) against what the ground truth built.
        facts = json.loads(support.compress("scene-facts", self.scene, "--json"))
        plane = facts["objects"][0]
        self.assertAlmostEqual(plane["uv_area"], 4.0, places=5)  # a 2 x 2 plane, uvs in world lengths
        with open(os.path.join(self.out, "work", "tiny", "renders", "ground_truth.json")) as f:
            built = json.load(f)["bi_scale_objects"]
        self.assertEqual(len(built), 1)
        self.assertEqual(facts["materials"]["m"]["tile_triangles"], built[0]["tile_triangles"])
        # Within the plan's 1.5x (here 1.3x: the tiny tile's 86k triangles are not the
        # table's, which the cut count was fitted to).
        ratio = facts_of.ground_truth_triangles(facts) / built[0]["triangles"]
        self.assertLess(max(ratio, 1 / ratio), 1.5, (ratio, built))

    def test_table_and_decomposition_carry_the_renders_numbers(self):
        self.assertEqual(self.code, 0, self.first)
        with open(os.path.join(self.out, "table.csv")) as f:
            rows = {r[0]: r[1:] for r in csv.reader(f)}
        self.assertEqual(rows["row"], ["tiny"])
        with open(os.path.join(self.out, "work", "tiny", "renders", "brt_cta_1spp.json")) as f:
            brt1 = json.load(f)["error"]
        # The table's errors are noise-free: against both ground truths (two seeds).
        self.assertEqual(rows["error vs GT: BRT, 1 spp"], [f"{brt1['noise_free']['relative']:.4f}"])
        self.assertLess(brt1["noise_free"]["relative"], brt1["relative"])
        self.assertEqual(rows["the ground truth's own noise (relative)"][0] != "", True)
        with open(os.path.join(self.out, "work", "tiny", "renders", "bi_scale_path_scene.json")) as f:
            path = json.load(f)["error"]["noise_free"]["relative"]
        self.assertEqual(rows["error vs GT: bi-scale path tracing"], [f"{path:.4f}"])
        self.assertEqual(rows["SRBFs"], ["162"])
        self.assertIn("16,4 (", rows["ranks (lobes, vertices)"][0])
        self.assertGreater(float(rows["FPS without AA"][0]), 0)
        self.assertGreater(float(rows["raw transfer size (MB)"][0]), float(rows["compressed size (MB)"][0]))
        # A published figure the config gives sits beside ours.
        self.assertTrue(rows["clusters"][0].endswith(" (spec: 100)"), rows["clusters"])
        # K-CTA beside CTA, from the one transfer step that made both: never a larger error per
        # object, and its time is CTA's rounds and its own.
        cta = [float(e) for e in rows["transfer compression error"][0].split(" / ")]
        kcta = [float(e) for e in rows["K-CTA transfer compression error"][0].split(" / ")]
        self.assertEqual(len(kcta), len(cta))
        for k, c in zip(kcta, cta):
            self.assertLessEqual(k, c)
        seconds = {}
        for method in ("cta", "kcta"):
            with open(os.path.join(self.out, "work", "tiny", f"transfer_{method}.brt.json")) as f:
                seconds[method] = json.load(f)["seconds"]["compression"]
        self.assertGreaterEqual(seconds["kcta"], seconds["cta"])  # equal where every object has one cluster
        self.assertEqual(rows["K-CTA compression time (s)"][0], f"{seconds['kcta']:.3g}" if seconds["kcta"] < 100
                         else f"{seconds['kcta']:.0f}")
        with open(os.path.join(self.out, "work", "tiny", "renders", "brt_kcta.json")) as f:
            # (at 4 or 8 spp: the order of the tests decides whether the changed setting ran)
            kcta_error = [row for row in rows if row.startswith("error vs GT: BRT with K-CTA, ")]
            self.assertEqual(len(kcta_error), 1, list(rows))
            self.assertEqual(rows[kcta_error[0]], [f"{json.load(f)['error']['noise_free']['relative']:.4f}"])
        with open(os.path.join(self.out, "decomposition.md")) as f:
            dec = f.read()
        for row in ("ground truth", "bi-scale path tracing", "BRT, SRBF + CTA transfer", "BRT, SRBF + K-CTA transfer",
                    "BRT, direct light only", "baseline: BRT without the VOTF"):
            self.assertIn(row, dec)
        with open(os.path.join(self.out, "table.md")) as f:
            self.assertIn("| vertices |", f.read())
        # Sharp lights are traced in BRT by default (a baseline without them), and the scene is
        # rendered again under the further environment, against that environment's own two
        # ground truths.
        self.assertIn("baseline: BRT without traced sharp lights", dec)
        with open(os.path.join(self.out, "work", "tiny", "renders", "env.low_sun.brt.json")) as f:
            low = json.load(f)
        self.assertIn("--sharp-lights", low["command_line"])
        self.assertIn("env.low_sun.ground_truth.exr", low["command_line"])
        self.assertIn("env.low_sun.ground_truth_2.exr", low["command_line"])
        self.assertIn(f"| low_sun | {low['error']['noise_free']['reference_noise']:.4f} |", dec)
        self.assertIn(f"| {low['error']['noise_free']['relative']:.4f}", dec)
        # Per region: the ground truths' own noise, and each baseline's distance from BRT's
        # render in units of it (brt-render --versus), from the renders' JSON.
        regions = {}
        for role in ("brt_cta", "brt_no_votf"):
            with open(os.path.join(self.out, "work", "tiny", "renders", role + ".json")) as f:
                regions[role] = json.load(f)
        versus = regions["brt_no_votf"]["versus"]
        self.assertTrue(versus["file"].endswith("brt_cta.exr"), versus)
        regions = {role: j["error"]["regions"] for role, j in regions.items()}
        names = sorted(regions["brt_cta"])
        self.assertIn("plane", names)
        noise = [regions["brt_cta"][n]["noise_free"]["reference_noise"] for n in names]
        self.assertIn("| the ground truths' own noise | " + " | ".join(f"{x:.4f}" for x in noise) + " |", dec)
        line = [l for l in dec.splitlines() if l.startswith("| baseline: BRT without the VOTF |")][-1]
        self.assertIn(f"[{versus['regions']['plane']['in_reference_noise']:.1f}× noise from BRT]", line)

    def test_index_loads_every_image_in_headless_chromium(self):
        self.assertEqual(self.code, 0, self.first)
        index = os.path.join(self.out, "index.html")
        with open(index) as f:
            page = f.read()
        images = re.findall(r"<img src='([^']+)'", page)
        self.assertIn("error_vs_time.png", images)
        self.assertTrue(any("decomposition" in i for i in images), images)
        self.assertTrue(any("bounces" in i for i in images), images)
        self.assertEqual(chromium_image_check(index), f"images: all {len(images)} loaded")
        # The check sees a missing image (so a pass above means something).
        copy = os.path.join(self.dir, "broken")
        shutil.copytree(self.out, copy, ignore=shutil.ignore_patterns("work", ".steps"))
        os.remove(os.path.join(copy, "error_vs_time.png"))
        self.assertIn(f"1 of {len(images)} failed to load: error_vs_time.png",
                      chromium_image_check(os.path.join(copy, "index.html")))


class InterruptedTransfer(unittest.TestCase):
    def test_the_next_run_continues_an_interrupted_transfer_from_its_checkpoint(self):
        with support.temp_dir() as d:
            scene = support.tiny_scene(d)
            cfg = config(d, scene, variants=[])
            out = os.path.join(d, "report")
            env = {**os.environ, "BRT_TEST_INTERRUPT_AFTER_CHUNKS": "1", "BRT_COMPRESS": support.TOOLS["brt-compress"],
                   "BRT_RENDER": support.TOOLS["brt-render"]}
            first = subprocess.run([support.REPORT, "run", cfg, "-o", out], capture_output=True, text=True, env=env)
            self.assertNotEqual(first.returncode, 0)
            self.assertIn("step tiny.transfer.cta failed", first.stderr)
            checkpoint = os.path.join(out, "work", "tiny", "transfer_cta.brt.checkpoint")
            self.assertTrue(os.path.isdir(checkpoint))
            self.assertFalse(os.path.exists(os.path.join(out, "index.html")))
            code, again = support.run([support.REPORT, "run", cfg, "-o", out])
            self.assertEqual(code, 0, again)
            self.assertIn(f"(continuing the interrupted run in {checkpoint})", again)
            self.assertFalse(os.path.exists(checkpoint))  # a completed run removes it


class MpiLauncher(unittest.TestCase):
    def test_the_transfer_runs_through_the_launcher_and_is_reused_without_it(self):
        with support.temp_dir() as d:
            scene = support.tiny_scene(d)
            cfg = config(d, scene, variants=[], path_tracer_spp=[1], environments=[])
            with open(cfg) as f:
                launched = {**json.load(f), "launcher": ["mpirun", "--allow-run-as-root", "--oversubscribe", "--mca",
                                                    "btl_vader_single_copy_mechanism", "none", "-np", "2"]}
            launched_cfg = os.path.join(d, "launched.json")
            with open(launched_cfg, "w") as f:
                json.dump(launched, f)
            out = os.path.join(d, "report")
            code, log = support.run([support.REPORT, "run", launched_cfg, "-o", out])
            self.assertEqual(code, 0, log)
            self.assertIn("through: mpirun --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none "
                          "-np 2 brt-compress-mpi", log)
            with open(os.path.join(out, "work", "tiny", "transfer_cta.brt.json")) as f:
                self.assertEqual(json.load(f)["processes"], 2)
            # The asset is the one-process asset: without the launcher nothing runs again.
            code, again = support.run([support.REPORT, "run", cfg, "-o", out, "--dry-run"])
            self.assertEqual(code, 0, again)
            self.assertNotIn(": run, about", again)


class AssetEstimates(unittest.TestCase):
    def test_the_direction_counts_behind_the_estimates_are_brt_compress_own(self):
        # A dataset's estimate grows with its light directions and a material's with its
        # lights x views: counted from the set's name, against what meso simulates.
        from brt_report.pipeline import _directions
        with support.temp_dir() as folder:
            for spec in ("bonn81", "bonn162", "icosa:1+horizon", "icosa-both:2", "icosa:3", "bonn81+horizon"):
                out = support.compress("meso", "--procedural", "sponge", "--voxel", "0.0625", "--lights", spec,
                                       "--views", "icosa:0", "--res", "1", "--spp", "1", "--bounces", "0",
                                       "-o", os.path.join(folder, f"d{spec}"))
                simulated = int(re.search(r"(\d+) lights x", out).group(1))
                self.assertLess(abs(_directions(spec) / simulated - 1), 0.1, (spec, simulated))


class UnbuiltAssets(unittest.TestCase):
    def test_the_plan_says_assets_are_not_built_yet_and_names_an_unreadable_one(self):
        # Before its assets exist a scene's facts cannot be read: the plan says why in its
        # own words. An asset that is there but unreadable is an error, named as such.
        marker = "planned once its assets are built"
        with support.temp_dir() as d:
            cfg = config(d, support.tiny_scene(d))
            code, plan = support.run([support.REPORT, "run", cfg, "-o", os.path.join(d, "report"), "--dry-run"])
            self.assertEqual(code, 0, plan)
            self.assertIn(f"{marker} (they are not built yet)", plan)
            os.makedirs(os.path.join(d, "assets"))
            with open(os.path.join(d, "assets", "tiny.brt"), "wb") as f:
                f.write(b"not a brt asset")
            code, plan = support.run([support.REPORT, "run", cfg, "-o", os.path.join(d, "report"), "--dry-run"])
            self.assertEqual(code, 0, plan)
            line = next(line for line in plan.splitlines() if marker in line)
            self.assertNotIn("not built yet", line)
            self.assertIn("tiny.brt", line)


class StabilitySuite(unittest.TestCase):
    def test_every_stiff_and_extreme_case_stays_within_its_bound(self):
        with support.temp_dir() as d:
            cfg = os.path.join(d, "stability.json")
            with open(cfg, "w") as f:
                json.dump({"title": "stability", "stability": True}, f)
            out = os.path.join(d, "report")
            code, log = support.run([support.REPORT, "run", cfg, "-o", out])
            with open(os.path.join(out, "stability.md")) as f:
                rows = [line for line in f.read().splitlines()[2:] if line.startswith("|")]
            print("\n".join(rows))
            self.assertEqual(code, 0, log[-3000:])
            self.assertEqual(len(rows), 13)  # the finiteness row and twelve cases
            self.assertFalse([r for r in rows if r.endswith("| FAIL |")])
            self.assertIn("all finite", rows[0])
            with open(os.path.join(out, "index.html")) as f:
                self.assertIn("Stability: stiff and extreme cases", f.read())


class ReportConfig(unittest.TestCase):
    def test_unknown_keys_and_missing_scenes_are_refused_naming_them(self):
        with support.temp_dir() as d:
            bad = os.path.join(d, "bad.json")
            for content, expected in (({"scenes": [], "colour": 1}, "unknown key(s) colour"),
                                      ({"scenes": [{"scene": "nope.json"}]}, "scenes[0].scene: "),
                                      ({"scenes": [{"scene": "nope.json", "spp": 3}]}, "unknown key(s) spp"),
                                      ({"scenes": [{"scene": bad, "lighting": 5}]},
                                       "scenes[0].lighting: expected an object, got 5"),
                                      ({"scenes": [{"scene": bad, "brt_spp": "16"}]},
                                       "scenes[0].brt_spp: expected a whole number, got \"16\""),
                                      ({"scenes": [], "stability": "no"}, "stability: expected true or false, got \"no\""),
                                      ({"scenes": [{"scene": bad, "lighting": {"sett": 642}}]},
                                       "scenes[0].lighting: unknown key(s) sett (expected some of free, set)"),
                                      ({"scenes": [{"scene": bad, "transfer": {"ranks": [64, "12"]}}]},
                                       "scenes[0].transfer.ranks[1]: expected a whole number, got \"12\""),
                                      ({"scenes": [{"scene": bad, "variants": ["kcta", "typo"]}]},
                                       "scenes[0].variants[1]: expected one of"),
                                      ({"scenes": [{"scene": bad, "path_tracer_spp": [0]}]},
                                       "scenes[0].path_tracer_spp[0]: expected a value at least 1, got 0")):
                with open(bad, "w") as f:
                    json.dump(content, f)
                code, out = support.run([support.REPORT, "run", bad, "-o", os.path.join(d, "out")])
                self.assertNotEqual(code, 0)
                self.assertIn(f"{bad}: ", out)
                self.assertIn(expected, out)
                self.assertFalse(os.path.exists(os.path.join(d, "out", "index.html")))


class ReportHardening(unittest.TestCase):
    """The report never destroys a user's file, never reuses what it cannot vouch for, and
    refuses what would: each case below failed before (README "brt-report")."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = support.temp_dir()
        d = cls.dir = cls.tmp.name
        cls.scene = support.tiny_scene(d, objects=[
            {"name": "plane", "mesh": "assets/plane.obj", "material": "m",
             "displacement": {"height": "bumps.exr", "scale": 0.02, "subdivisions": 1}}])
        code, out = support.run(["oiiotool", "--pattern", "constant:color=0.5", "8x8", "1", "-d", "float", "-o",
                                 os.path.join(d, "bumps.exr")])
        assert code == 0, out
        cls.config = config(d, cls.scene, variants=[], path_tracer_spp=[1])
        cls.out = os.path.join(d, "report")
        cls.code, cls.first = support.run([support.REPORT, "run", cls.config, "-o", cls.out])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def plan(self):
        code, out = support.run([support.REPORT, "run", self.config, "-o", self.out, "--dry-run"])
        self.assertEqual(code, 0, out)
        return dict(re.findall(r"\] (\S+): (run|reuse)", out))

    def test_a_step_reruns_when_a_file_its_scene_reads_changes_or_an_output_is_swapped(self):
        self.assertEqual(self.code, 0, self.first)
        self.assertEqual(set(self.plan().values()), {"reuse"})
        # The displacement's height image is read by the scene (not named in it by an assets/ path).
        bumps = os.path.join(self.dir, "bumps.exr")
        saved = bumps + ".saved"
        shutil.copy(bumps, saved)
        code, out = support.run(["oiiotool", "--pattern", "constant:color=0.6", "8x8", "1", "-d", "float", "-o",
                                 bumps])
        self.assertEqual(code, 0, out)
        planned = self.plan()
        shutil.move(saved, bumps)
        self.assertEqual(planned["tiny.transfer.cta"], "run", planned)
        self.assertEqual(planned["tiny.render.ground_truth"], "run", planned)
        self.assertEqual(planned["tiny.light"], "reuse", planned)  # the map is the same
        # An output replaced by other bytes is not reused: its step runs again.
        self.assertEqual(set(self.plan().values()), {"reuse"})
        ground_truth = os.path.join(self.out, "work", "tiny", "renders", "ground_truth.exr")
        first_1spp = os.path.join(self.out, "work", "tiny", "renders", "path_tracer_1spp.exr")
        saved = ground_truth + ".saved"
        shutil.copy(ground_truth, saved)
        shutil.copy(first_1spp, ground_truth)
        planned = self.plan()
        shutil.move(saved, ground_truth)
        self.assertEqual(planned["tiny.render.ground_truth"], "run", planned)
        self.assertEqual(set(self.plan().values()), {"reuse"})

    def test_a_new_view_or_environment_reruns_the_renders_but_not_the_transfer(self):
        """A transfer reads the objects and materials (scene-facts' "transfer" part), not the
        camera or the environment: relighting and new views need no new precompute."""
        self.assertEqual(self.code, 0, self.first)
        with open(self.scene) as f:
            original = f.read()
        scene = json.loads(original)
        try:
            scene["camera"]["eye"] = [0.2, 1.5, 2.0]
            with open(self.scene, "w") as f:
                json.dump(scene, f)
            planned = self.plan()
            self.assertEqual(planned["tiny.transfer.cta"], "reuse", planned)
            self.assertEqual(planned["tiny.light"], "reuse", planned)
            self.assertEqual(planned["tiny.render.ground_truth"], "run", planned)
            sky = os.path.join(self.dir, "other_sky.exr")
            support.compress("sky", "-o", sky, "--size", "64", "32", "--sun-elevation", "50")
            scene["environment"]["map"] = sky
            with open(self.scene, "w") as f:
                json.dump(scene, f)
            planned = self.plan()
            self.assertEqual(planned["tiny.transfer.cta"], "reuse", planned)
            self.assertEqual(planned["tiny.light"], "run", planned)
            scene["objects"][0]["transform"] = {"translate": [0, 0.01, 0]}
            with open(self.scene, "w") as f:
                json.dump(scene, f)
            self.assertEqual(self.plan()["tiny.transfer.cta"], "run")  # what it does read
        finally:
            with open(self.scene, "w") as f:
                f.write(original)
        self.assertEqual(set(self.plan().values()), {"reuse"})

    def test_a_dry_run_writes_nothing(self):
        self.assertEqual(self.code, 0, self.first)
        fresh = os.path.join(self.dir, "fresh")
        code, out = support.run([support.REPORT, "run", self.config, "-o", fresh, "--dry-run"])
        self.assertEqual(code, 0, out)
        self.assertFalse(os.path.exists(fresh), out)
        stability = os.path.join(self.dir, "stability.json")
        with open(stability, "w") as f:
            json.dump({"stability": True}, f)
        code, out = support.run([support.REPORT, "run", stability, "-o", fresh, "--dry-run"])
        self.assertEqual(code, 0, out)
        self.assertFalse(os.path.exists(fresh), out)
        before = sorted((root, sorted(files)) for root, _, files in os.walk(self.out))
        self.plan()
        self.assertEqual(sorted((root, sorted(files)) for root, _, files in os.walk(self.out)), before)

    def test_paths_outside_the_report_folder_are_refused_naming_the_key(self):
        for name in ("../../x", "/tmp/elsewhere", ".hidden", "a/b"):
            cfg = config(self.dir, self.scene, name=name)
            code, out = support.run([support.REPORT, "run", cfg, "-o", os.path.join(self.dir, "r2"), "--dry-run"])
            self.assertNotEqual(code, 0, out)
            self.assertIn("scenes[0].name: expected the scene's name in the report", out)
        config(self.dir, self.scene, variants=[], path_tracer_spp=[1])
        # A recipe whose output lies outside the scene's assets/ folder.
        with support.temp_dir() as d:
            scene = support.tiny_scene(d)
            with open(os.path.join(d, "recipes.json")) as f:
                recipes = json.load(f)
            recipes["assets/plane.obj"] = [["mesh", "--procedural", "plane", "-o", "../plane.obj"]]
            with open(os.path.join(d, "recipes.json"), "w") as f:
                json.dump(recipes, f)
            code, out = support.run([support.REPORT, "run", config(d, scene), "-o", os.path.join(d, "r")])
            self.assertNotEqual(code, 0, out)
            self.assertIn("lies outside the report folder and the scenes' assets/ folders", out)
            self.assertFalse(os.path.exists(os.path.join(os.path.dirname(d), "plane.obj")))

    def test_a_recipe_whose_output_is_its_own_input_fails_and_keeps_the_input(self):
        with support.temp_dir() as d:
            scene = support.tiny_scene(d)
            os.makedirs(os.path.join(d, "assets"))
            support.compress("mesh", "--procedural", "plane", "--size", "2", "--quads", "6", "-o",
                             os.path.join(d, "assets", "plane.obj"))
            with open(os.path.join(d, "recipes.json")) as f:
                recipes = json.load(f)
            recipes["assets/plane.obj"] = [["mesh", "assets/plane.obj", "-o", "assets/plane.obj"]]
            with open(os.path.join(d, "recipes.json"), "w") as f:
                json.dump(recipes, f)
            with open(os.path.join(d, "assets", "plane.obj")) as f:
                before = f.read()
            code, out = support.run([support.REPORT, "assets", scene])
            self.assertNotEqual(code, 0, out)
            self.assertIn("is also an input", out)
            with open(os.path.join(d, "assets", "plane.obj")) as f:
                self.assertEqual(f.read(), before)

    def test_a_second_run_on_the_same_folder_is_refused_naming_the_first(self):
        self.assertEqual(self.code, 0, self.first)
        import fcntl
        with open(os.path.join(self.out, ".lock"), "a+") as held:
            fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
            held.seek(0)
            held.truncate()
            held.write("process 4242")
            held.flush()
            code, out = support.run([support.REPORT, "run", self.config, "-o", self.out])
        self.assertNotEqual(code, 0, out)
        self.assertIn("another brt-report run is using this report folder (process 4242)", out)

    def test_force_starts_the_transfer_afresh(self):
        with support.temp_dir() as d:
            scene = support.tiny_scene(d)
            cfg = config(d, scene, variants=[])
            out = os.path.join(d, "report")
            code, first = support.run([support.REPORT, "run", cfg, "-o", out],
                                      env={"BRT_TEST_INTERRUPT_AFTER_CHUNKS": "1"})
            self.assertNotEqual(code, 0, first)
            self.assertTrue(os.path.isdir(os.path.join(out, "work", "tiny", "transfer_cta.brt.checkpoint")))
            code, again = support.run([support.REPORT, "run", cfg, "-o", out, "--force"])
            self.assertEqual(code, 0, again)
            self.assertIn("--force: removed the interrupted run's checkpoint", again)
            self.assertNotIn("continuing the interrupted run", again)


def chromium_image_check(index):
    """The text of index.html's image check after the page loaded in headless Chromium."""
    chromium = shutil.which("chromium")
    assert chromium, "chromium is not installed (Debian chromium; scripts/install-deps.sh installs it)"
    p = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                        "--virtual-time-budget=10000", "--dump-dom", "file://" + os.path.abspath(index)],
                       capture_output=True, text=True, timeout=120)
    m = re.search(r'<p id="image-check">([^<]*)</p>', p.stdout)
    assert m, p.stdout[-2000:] + p.stderr[-2000:]
    return m[1]



class RegionsScene(unittest.TestCase):
    def test_an_object_with_two_bi_scale_materials_is_reported_per_material(self):
        """A plane split by `mesh --regions` into two bi-scale materials (scene `regions`):
        the report builds both materials' raw/N-SVD/K-CTA variants, its table counts each
        region's vertices, and every BRT render is judged in both regions."""
        with support.temp_dir() as d:
            scene = support.tiny_scene(d, objects=[{"name": "plane", "mesh": "assets/halves.obj",
                                                    "regions": {"left": "m", "right": "dim"}}])
            with open(os.path.join(d, "recipes.json")) as f:
                recipes = json.load(f)
            recipes["assets/halves.obj"] = [["mesh", "--procedural", "plane", "--size", "2", "--quads", "6",
                                             "--regions", "x", "0", "left", "right", "-o", "assets/halves.obj"]]
            recipes["assets/dim.brt"] = [[*support.TINY_MATERIAL[0][:-1], "assets/dim_dataset", "--albedo", "0.3"],
                                         ["material", "assets/dim_dataset", "--clusters", "2", "--btf-ranks",
                                          "4,4,4,4,3", "--votf-ranks", "4,4,4", "-o", "assets/dim.brt"]]
            with open(os.path.join(d, "recipes.json"), "w") as f:
                json.dump(recipes, f)
            with open(scene) as f:
                s = json.load(f)
            s["materials"]["dim"] = {"type": "bi_scale", "asset": "assets/dim.brt", "tile_size": 0.25}
            with open(scene, "w") as f:
                json.dump(s, f)
            cfg = config(d, scene, variants=["materials"], environments=[])
            out = os.path.join(d, "report")
            code, log = support.run([support.REPORT, "run", cfg, "-o", out])
            self.assertEqual(code, 0, log)
            work = os.path.join(out, "work", "tiny")
            for material in ("m", "dim"):
                for method in ("raw", "nsvd", "kcta"):
                    self.assertTrue(os.path.exists(os.path.join(work, f"material_{material}_{method}.brt")),
                                    (material, method))
            with open(os.path.join(out, "table.md")) as f:
                table = f.read()
            self.assertIn("28 (plane.dim) + 28 (plane.m)", table)  # 7 rows x 4 grid columns each: x = 0 in both
            with open(os.path.join(work, "renders", "brt_cta.json")) as f:
                regions = json.load(f)["error"]["regions"]
            for name in ("plane.m", "plane.dim"):
                self.assertGreater(regions[name]["pixels"], 100, name)
                self.assertLess(regions[name]["noise_free"]["relative"], 0.5, name)

if __name__ == "__main__":
    unittest.main()
