"""Scene files as the pipeline handles them: their assets' recipes, and copies with other
materials or cameras (paths made absolute so a copy can live anywhere). What a scene is
(its inputs, objects, materials) comes from the tool that loads it: facts.py."""

import copy
import json
import os


def load(path):
    """A JSON file; a missing, malformed or non-UTF-8 one is a ValueError naming it."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror}")
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not UTF-8 text (byte {e.start})")
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not JSON: {e}")


def _rebase(scene, folder):
    """Every path key of the scene made absolute against `folder` (the scene's own)."""
    s = copy.deepcopy(scene)

    def fix(d, key):
        if isinstance(d, dict) and isinstance(d.get(key), str):
            d[key] = os.path.normpath(os.path.join(folder, d[key]))

    fix(s.get("environment"), "map")
    for m in s.get("materials", {}).values():
        fix(m, "asset")
    for o in s.get("objects", []):
        fix(o, "mesh")
        fix(o.get("meso"), "tile")
        fix(o.get("displacement"), "height")
    for key in ("transfer", "lighting"):
        fix(s.get("brt"), key)
    return s


def variant(scene_path, materials=None, resolution=None, environment=None):
    """The text of a copy of the scene with bi_scale material assets replaced (`materials`:
    name -> asset path) and optionally another camera resolution or environment map, its
    paths absolute so that the copy can live anywhere (steps.Generated writes it when a run
    needs it)."""
    s = _rebase(load(scene_path), os.path.dirname(os.path.abspath(scene_path)))
    for name, asset in (materials or {}).items():
        s["materials"][name]["asset"] = os.path.abspath(asset)
    if resolution:
        s["camera"]["resolution"] = list(resolution)
    if environment:
        s["environment"] = {**{k: v for k, v in s.get("environment", {}).items() if k != "color"},
                            "map": os.path.abspath(environment)}
    return json.dumps(s, indent=1, sort_keys=True)


def referenced_assets(scene, brt=False):
    """The scene's relative paths under assets/ (what the recipes build), sorted; with `brt`
    then its "brt" key's transfer and lighting (which `brt-report assets` builds after the
    rest, which a transfer reads, and a report, making its own, does not)."""
    def walk(x, found):
        if isinstance(x, dict):
            for v in x.values():
                walk(v, found)
        elif isinstance(x, list):
            for v in x:
                walk(v, found)
        elif isinstance(x, str) and x.startswith("assets/"):
            found.add(x)
        return found

    rest = sorted(walk({k: v for k, v in scene.items() if k != "brt"}, set()))
    return rest + (sorted(walk(scene.get("brt", {}), set()) - set(rest)) if brt else [])


def recipes(scene_path):
    """recipes.json beside the scene: asset path -> list of brt-compress argument lists."""
    path = os.path.join(os.path.dirname(os.path.abspath(scene_path)), "recipes.json")
    if not os.path.exists(path):
        return {}
    r = load(path)
    if isinstance(r, dict):
        r.pop("_comment", None)
    if not isinstance(r, dict) or not all(isinstance(v, list) and all(isinstance(c, list) for c in v)
                                          for v in r.values()):
        raise ValueError(f"{path}: expected an object mapping asset paths to lists of argument lists")
    return r
