"""The pipeline's skip rules (README "brt-report", "What a scene does not need"): for
each, the result with the skip stays within tolerance of the full pipeline's, and the
times of both are printed (measured, not asserted)."""

import json
import os
import re
import subprocess
import sys
import time
import unittest

import numpy

sys.path.insert(0, os.path.dirname(__file__))
import support  # noqa: E402
from brt_report import scenes  # noqa: E402
from brt_report.stability import _relative  # noqa: E402


def timed(fn, *args):
    start = time.monotonic()
    fn(*args)
    return time.monotonic() - start


def icosphere(path, levels=2, dent=0.0):
    """A closed unit icosphere OBJ (vertex 0 pushed inwards by `dent`)."""
    t = (1 + 5 ** 0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
         [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
         [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
         [8, 6, 7], [9, 8, 1]]
    v = [list(numpy.array(x) / numpy.linalg.norm(x)) for x in v]
    for _ in range(levels):
        mid, faces = {}, []

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                m = numpy.array(v[a]) + numpy.array(v[b])
                v.append(list(m / numpy.linalg.norm(m)))
                mid[key] = len(v) - 1
            return mid[key]

        for a, b, c in f:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            faces += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        f = faces
    v[0] = list(numpy.array(v[0]) * (1 - dent))
    with open(path, "w") as out:
        out.writelines(f"v {x} {y} {z}\n" for x, y, z in v)
        out.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)
    return path


def corner(folder, material, name, max_depth=3):
    """The tiny plane as a floor and as a wall standing on its far edge, their fronts facing
    each other (and the camera): rays of each meet the other, light bounces between them."""
    objects = [{"name": "floor", "mesh": "assets/plane.obj", "material": "m"},
               {"name": "wall", "mesh": "assets/plane.obj", "material": "m",
                "transform": {"rotate": [90, 0, 0], "translate": [0, 1, -1]}}]
    path = support.tiny_scene(folder, name, max_depth=max_depth, objects=objects)
    data = scenes.load(path)
    data["materials"]["m"]["asset"] = material
    with open(path, "w") as f:
        json.dump(data, f)
    return path


def build(folder, scene):
    code, out = support.run([support.REPORT, "assets", scene])
    assert code == 0, out


def transfer_and_render(scene, tag, *args):
    """Transfer (timed) and a BRT render; returns (seconds, image)."""
    folder = os.path.dirname(scene)
    t = os.path.join(folder, f"{tag}.brt")
    light = os.path.join(folder, "light.brt")
    if not os.path.exists(light):
        support.compress("light", os.path.join(support.SOURCE, "scenes", "env", "sky.exr"), "-o", light,
                         "--set", "42", "--free", "0")
    seconds = timed(support.compress, "transfer", scene, "-o", t, "--srbf", "162", "--directions", "4096",
                    "--bounce-directions", "2048", "--ranks", "162,64", *args)
    image = os.path.join(folder, f"{tag}.exr")
    support.render(scene, "--mode", "brt", "--transfer", t, "--lighting", light, "--spp", "16", "-o", image)
    return seconds, image


def plan_of(folder, scene, **settings):
    cfg = os.path.join(folder, "plan.json")
    with open(cfg, "w") as f:
        json.dump({"scenes": [{"scene": scene, "variants": [], **settings}]}, f)
    code, out = support.run([support.REPORT, "run", cfg, "-o", os.path.join(folder, "r"), "--dry-run"])
    assert code == 0, out
    return out


class SolidMaterials(unittest.TestCase):
    """A material with complete coverage stores no VOTF; its surfaces get no occlusion test
    in the renderer or the transfer."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = support.temp_dir()
        d = cls.dir = cls.tmp.name
        support.tiny_scene(d)
        build(d, os.path.join(d, "tiny.json"))  # the plane mesh
        height = os.path.join(d, "height.exr")
        code, out = support.run(["oiiotool", "--pattern", "fill:topleft=0:topright=1:bottomleft=1:bottomright=0",
                                 "16x16", "1", "-d", "float", "-o", height])
        assert code == 0, out
        support.compress("meso", height, "--lights", "icosa:1", "--views", "icosa:1", "--res", "16", "--spp", "2",
                         "--bounces", "1", "-o", os.path.join(d, "solid_dataset"))
        cls.skipped = os.path.join(d, "solid.brt")
        cls.kept = os.path.join(d, "solid_votf.brt")
        for out, extra in ((cls.skipped, []), (cls.kept, ["--keep-votf"])):
            support.compress("material", os.path.join(d, "solid_dataset"), "-o", out, "--clusters", "2",
                             "--btf-ranks", "4,4,4,4,3", *extra)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_votf_of_a_complete_coverage_material_is_left_out_and_changes_nothing(self):
        self.assertIn("VOTF: none (coverage is complete", support.compress("info", self.skipped))
        self.assertIn("VOTF:\nmethod", support.compress("info", self.kept))
        times, images = {}, {}
        for tag, material in (("skipped", self.skipped), ("kept", self.kept)):
            scene = corner(self.dir, material, f"scene_path_{tag}.json")
            images[tag] = os.path.join(self.dir, f"path_{tag}.exr")
            times[tag] = support.render(scene, "--mode", "path", "--spp", "128", "-o", images[tag])["render_seconds"]
        print(f"bi-scale path tracing: {times['kept']:.3f} s with the VOTF, {times['skipped']:.3f} s without "
              f"({times['kept'] / times['skipped']:.2f}x)")
        self.assertLess(_relative(images["skipped"], images["kept"]), 1e-6)

    def test_the_transfer_traces_no_occlusion_tests_on_a_material_without_votf(self):
        results = {}
        for tag, material in (("skipped", self.skipped), ("kept", self.kept)):
            scene = corner(self.dir, material, f"scene_transfer_{tag}.json")
            results[tag] = transfer_and_render(scene, f"transfer_{tag}")
        (ts, skipped), (tk, kept) = results["skipped"], results["kept"]
        print(f"transfer: {tk:.2f} s with occlusion tests, {ts:.2f} s without ({tk / ts:.2f}x)")
        self.assertLess(_relative(skipped, kept), 1e-4)


def facts(scene):
    """What brt-compress scene-facts says of a scene (the report plans from it)."""
    return json.loads(support.compress("scene-facts", scene, "--json"))


class LoneConvexObject(unittest.TestCase):
    def test_convexity_is_that_of_the_surface_as_built(self):
        """Closed, convex at every edge, connected, of positive area: after the object's
        transform and displacement (a displaced ball is not convex: skipping its bounces
        made it 20 % too bright), with uv seams not opening it."""
        with support.temp_dir() as d:
            ball = icosphere(os.path.join(d, "ball.obj"))
            icosphere(os.path.join(d, "dented.obj"), dent=0.2)
            with open(ball) as f:
                lines = f.read().splitlines()
            faces = [line for line in lines if line.startswith("f ")]
            with open(os.path.join(d, "open.obj"), "w") as f:  # a triangle removed: a hole
                f.write("\n".join([line for line in lines if line.startswith("v ")] + faces[1:]) + "\n")
            vertices = [line for line in lines if line.startswith("v ")]
            shifted = [f"v {float(x) + 3} {y} {z}" for _, x, y, z in (v.split() for v in vertices)]
            n = len(vertices)
            moved = [f"f {' '.join(str(int(i) + n) for i in face.split()[1:])}" for face in faces]
            with open(os.path.join(d, "two.obj"), "w") as f:  # two balls in one mesh: rays of one meet the other
                f.write("\n".join(vertices + shifted + faces + moved) + "\n")
            support.compress("mesh", ball, "-o", os.path.join(d, "charted.obj"))
            code, out = support.run(["oiiotool", "--pattern", "noise:type=uniform:min=0:max=1", "32x32", "1", "-d",
                                     "float", "-o", os.path.join(d, "bumps.exr")])
            self.assertEqual(code, 0, out)
            cases = {"ball.obj": ({}, True), "dented.obj": ({}, False), "open.obj": ({}, False),
                     "two.obj": ({}, False), "charted.obj": ({}, True),
                     "squashed": ({"mesh": "charted.obj", "transform": {"scale": [1, 0.3, 2]}}, True),
                     "displaced": ({"mesh": "charted.obj", "displacement": {"height": "bumps.exr", "scale": 0.2,
                                                                             "subdivisions": 2}}, False)}
            for name, (extra, convex) in cases.items():
                obj = {"name": "o", "mesh": name, "material": "white", **extra}
                scene = os.path.join(d, f"{name}.json")
                with open(scene, "w") as f:
                    json.dump({"camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]},
                               "materials": {"white": {"type": "lambert"}}, "objects": [obj]}, f)
                self.assertEqual(facts(scene)["objects"][0]["closed_convex"], convex, name)

    def test_no_macro_visibility_and_no_bounces_for_a_lone_convex_object(self):
        with support.temp_dir() as d:
            icosphere(os.path.join(d, "ball_in.obj"), levels=3)
            support.compress("mesh", os.path.join(d, "ball_in.obj"), "-o", os.path.join(d, "ball.obj"))
            scene = support.tiny_scene(d, "ball.json", objects=[{"name": "ball", "mesh": "ball.obj",
                                                                 "material": "m", "transform": {"scale": 0.6}}])
            build(d, scene)
            plan = plan_of(d, scene)
            self.assertIn("'ball' is a lone convex object", plan)
            cta = next(line for line in plan.splitlines() if "transfer.cta:" in line)
            self.assertIn("run", cta)
            t_full, full = transfer_and_render(scene, "full")
            t_skip, skipped = transfer_and_render(scene, "skipped", "--unoccluded", "--bounces", "0")
            print(f"transfer of a lone convex ball: {t_full:.2f} s traced with 2 bounces, {t_skip:.2f} s "
                  f"unoccluded and direct only ({t_full / t_skip:.2f}x)")
            self.assertLess(_relative(skipped, full), 0.01)
            # a ball on a floor is not alone: nothing is skipped
            scene2 = support.tiny_scene(d, "ball_floor.json", objects=[
                {"name": "ball", "mesh": "ball.obj", "material": "m", "transform": {"scale": 0.6}},
                {"name": "floor", "mesh": "assets/plane.obj", "material": "m"}])
            self.assertNotIn("lone convex", plan_of(d, scene2))
            # a material lit from below with holes passes light through the ball's far side,
            # which --unoccluded would not gather: not skipped either
            support.compress("meso", "--procedural", "roughhole", "--lights", "bonn162", "--views", "bonn162",
                             "--res", "8", "--spp", "1", "--bounces", "0", "-o", os.path.join(d, "through_ds"))
            support.compress("material", os.path.join(d, "through_ds"), "--clusters", "2", "--btf-ranks",
                             "4,4,4,4,3", "--votf-ranks", "4,4,4", "-o", os.path.join(d, "through.brt"))
            through = support.tiny_scene(d, "through.json", objects=[{"name": "ball", "mesh": "ball.obj",
                                                                      "material": "m", "transform": {"scale": 0.6}}])
            data = scenes.load(through)
            data["materials"]["m"]["asset"] = "through.brt"
            with open(through, "w") as f:
                json.dump(data, f)
            material = facts(through)["materials"]["m"]
            self.assertTrue(material["lit_from_below"] and material["votf"], material)
            self.assertNotIn("lone convex", plan_of(d, through))


class DirectOnlyScene(unittest.TestCase):
    def test_a_direct_only_scene_gets_no_bounces(self):
        """The skipped transfer is as close to the direct-only path tracing as the full one
        is to path tracing with bounces; and the bounces it leaves out are what path
        tracing adds beyond max_depth 2 (so keeping them would brighten the image wrongly)."""
        with support.temp_dir() as d:
            support.tiny_scene(d)
            scene = corner(d, "assets/tiny.brt", "scene_direct.json", max_depth=2)
            full_scene = corner(d, "assets/tiny.brt", "scene_bounces.json", max_depth=5)
            build(d, scene)
            plan = plan_of(d, scene)
            self.assertIn("integrator.max_depth 2: direct light only", plan)
            self.assertNotIn("direct light only", plan_of(d, full_scene))
            paths = {}
            for tag, s in (("direct", scene), ("bounces", full_scene)):
                paths[tag] = os.path.join(d, f"path_{tag}.exr")
                support.render(s, "--mode", "path", "--spp", "256", "-o", paths[tag])
            t_full, full = transfer_and_render(scene, "full", "--bounces", "2")
            t_skip, skipped = transfer_and_render(scene, "skipped", "--bounces", "0")
            e_full, e_skip = _relative(full, paths["bounces"]), _relative(skipped, paths["direct"])
            gain_brt = _mean(full) / _mean(skipped) - 1
            gain_path = _mean(paths["bounces"]) / _mean(paths["direct"]) - 1
            print(f"direct-only scene: transfer {t_full:.2f} s with 2 bounces, {t_skip:.2f} s without "
                  f"({t_full / t_skip:.2f}x); BRT without bounces vs path tracing at max_depth 2: {e_skip:.4f}; "
                  f"with bounces vs max_depth 5: {e_full:.4f}; the bounces add {gain_brt:.3f} (BRT) and "
                  f"{gain_path:.3f} (path tracing) of the mean")
            self.assertLess(e_skip, e_full + 0.02)
            self.assertGreater(gain_path, 0.05)
            self.assertLess(abs(gain_brt - gain_path), 0.25 * gain_path)


def _mean(image):
    out = subprocess.run(["oiiotool", image, "--printstats"], capture_output=True, text=True, check=True).stdout
    return sum(float(x) for x in re.search(r"Stats Avg: ([^\n(]*)", out)[1].split())


class GreyScene(unittest.TestCase):
    def test_a_grey_scene_computes_its_bounces_in_one_channel(self):
        with support.temp_dir() as d:
            support.tiny_scene(d)
            grey = corner(d, "assets/tiny.brt", "scene_grey.json")
            build(d, grey)
            # The same scene with a far, small Lambert plate that is not quite grey.
            data = scenes.load(grey)
            data["materials"]["tinted"] = {"type": "lambert", "albedo": [0.5, 0.5, 0.5001]}
            data["objects"].append({"name": "far", "mesh": "assets/plane.obj", "material": "tinted",
                                    "transform": {"scale": 0.01, "translate": [0, -50, 0]}})
            coloured = os.path.join(d, "scene_coloured.json")
            with open(coloured, "w") as f:
                json.dump(data, f)
            outs = {}
            for tag, scene in (("grey", grey), ("coloured", coloured)):
                t = os.path.join(d, f"{tag}.brt")
                outs[tag] = support.compress("transfer", scene, "-o", t, "--srbf", "162", "--directions", "4096",
                                             "--bounce-directions", "2048", "--ranks", "16,8")
            self.assertIn("grey scene", outs["grey"])
            self.assertNotIn("grey scene", outs["coloured"])
            self.assertIn("colour: grey", support.compress("info", os.path.join(d, "assets", "tiny.brt")))
            self.assertIn("every material is grey", plan_of(d, grey))
            self.assertNotIn("every material is grey", plan_of(d, coloured))
            seconds = {tag: float(re.search(r"2 bounces ([\d.]+) s", out)[1]) for tag, out in outs.items()}
            print(f"bounce orders: {seconds['coloured']:.2f} s in three channels, {seconds['grey']:.2f} s in one "
                  f"({seconds['coloured'] / max(seconds['grey'], 1e-3):.2f}x)")
            _, grey_image = transfer_and_render(grey, "grey_brt")
            _, coloured_image = transfer_and_render(coloured, "coloured_brt")
            self.assertLess(_relative(grey_image, coloured_image), 1e-3)


if __name__ == "__main__":
    unittest.main()
