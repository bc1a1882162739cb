"""Shared by the report tests: a tiny bi-scale scene in a temporary folder (a plane with
an 8^2-texel rough plate with a hole, under the committed sky) and the tools."""

import json
import os
import subprocess
import sys
import tempfile

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
REPORT = os.path.join(SOURCE, "report", "brt-report")
sys.path.insert(0, os.path.join(SOURCE, "report"))
TOOLS = {"brt-compress": os.environ.get("BRT_COMPRESS", os.path.join(SOURCE, "build", "compressor", "brt-compress")),
         "brt-render": os.environ.get("BRT_RENDER", os.path.join(SOURCE, "build", "renderer", "brt-render"))}


def run(argv, cwd=None, env=None):
    """Runs a command (`env`: variables over the tools'); returns (exit code, stdout + stderr)."""
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True,
                       env={**os.environ, "BRT_COMPRESS": TOOLS["brt-compress"], "BRT_RENDER": TOOLS["brt-render"],
                            **(env or {})})
    return p.returncode, p.stdout + p.stderr


def compress(*args):
    code, out = run([TOOLS["brt-compress"], "-q"] + [str(a) for a in args])
    assert code == 0, out
    return out


def render(*args):
    code, out = run([TOOLS["brt-render"], "-q"] + [str(a) for a in args])
    assert code == 0, out
    with open(str(args[args.index("-o") + 1])[:-4] + ".json") as f:
        return json.load(f)


TINY_MATERIAL = [
    ["meso", "--procedural", "roughhole", "--lights", "icosa:1", "--views", "icosa:1", "--res", "8", "--spp", "2",
     "--bounces", "1", "-o", "assets/tiny_dataset"],
    ["material", "assets/tiny_dataset", "--clusters", "2", "--btf-ranks", "4,4,4,4,3", "--votf-ranks", "4,4,4",
     "-o", "assets/tiny.brt"]]


def tiny_scene(folder, name="tiny.json", max_depth=3, objects=None, resolution=(48, 48)):
    """Writes recipes.json and a scene (a plane, or `objects`) with the tiny material."""
    recipes = {"assets/tiny.brt": TINY_MATERIAL,
               "assets/plane.obj": [["mesh", "--procedural", "plane", "--size", "2", "--quads", "6",
                                     "-o", "assets/plane.obj"]]}
    with open(os.path.join(folder, "recipes.json"), "w") as f:
        json.dump(recipes, f)
    scene = {"camera": {"eye": [0, 1.5, 2.0], "look_at": [0, 0, 0], "fov": 45, "resolution": list(resolution)},
             "environment": {"map": os.path.join(SOURCE, "scenes", "env", "sky.exr")},
             "materials": {"m": {"type": "bi_scale", "asset": "assets/tiny.brt", "tile_size": 0.25}},
             "objects": objects or [{"name": "plane", "mesh": "assets/plane.obj", "material": "m"}],
             "integrator": {"max_depth": max_depth}}
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def temp_dir():
    return tempfile.TemporaryDirectory(prefix="brt-report-test-")
