"""Scene files as the pipeline sees them: their assets' recipes, copies with changed
materials or cameras (paths made absolute so a copy can live anywhere), and the facts the
plan's skip rules read (lone convex objects, direct-only integrators)."""

import copy
import json
import os

import numpy

from .steps import write_text


def load(path):
    """A JSON file; a missing or malformed one is a ValueError naming it."""
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror}")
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


def write_variant(scene_path, out_path, materials=None, resolution=None):
    """A copy of the scene at `out_path` with bi_scale material assets replaced
    (`materials`: name -> asset path) and optionally another camera resolution."""
    s = _rebase(load(scene_path), os.path.dirname(os.path.abspath(scene_path)))
    for name, asset in (materials or {}).items():
        s["materials"][name]["asset"] = os.path.abspath(asset)
    if resolution:
        s["camera"]["resolution"] = list(resolution)
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    text = json.dumps(s, indent=1, sort_keys=True)
    try:
        with open(out_path) as f:
            if f.read() == text:  # unchanged: keep its time stamp, its hash is the same anyway
                return out_path
    except OSError:
        pass
    write_text(out_path, text)
    return out_path


def scene_inputs(scene_file):
    """A scene file and the files it names (their hashes key the steps reading them)."""
    data = load(scene_file)
    folder = os.path.dirname(os.path.abspath(scene_file))
    files = [scene_file]
    files += [os.path.join(folder, m["asset"]) for m in bi_scale_materials(data).values()]
    files += [os.path.join(folder, o["mesh"]) for o in data.get("objects", []) if "mesh" in o]
    env = data.get("environment", {}).get("map")
    return files + ([os.path.join(folder, env)] if env else [])


def bi_scale_materials(scene):
    return {name: m for name, m in scene.get("materials", {}).items() if m.get("type") == "bi_scale"}


def referenced_assets(scene):
    """The scene's relative paths under assets/ (what the recipes build)."""
    found = set()

    def walk(x):
        if isinstance(x, dict):
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
        elif isinstance(x, str) and x.startswith("assets/"):
            found.add(x)

    walk(scene)
    return sorted(found)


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


def integrator_depth(scene):
    return scene.get("integrator", {}).get("max_depth", 8)


# -- convexity --------------------------------------------------------------------------
def read_obj(path):
    """Positions and triangles (fans of polygons) of an OBJ file."""
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                ids = [int(p.split("/")[0]) for p in parts[1:]]
                ids = [i - 1 if i > 0 else len(vertices) + i for i in ids]
                faces += [[ids[0], ids[k], ids[k + 1]] for k in range(1, len(ids) - 1)]
    return numpy.array(vertices, dtype=float), numpy.array(faces, dtype=numpy.int64)


def is_closed_convex(vertices, faces, tolerance=1e-9):
    """Whether a triangle mesh is closed (every edge shared by exactly two triangles, once
    corners at the same position are welded) and
    convex at every edge: each triangle's neighbour across an edge lies on or below its
    plane. A closed, connected surface convex at every edge bounds a convex body, so a ray
    leaving it above the tangent plane never meets it again."""
    if len(faces) < 4:
        return False
    # Weld corners at the same position (uv seams split vertices, not the surface).
    vertices, weld = numpy.unique(vertices, axis=0, return_inverse=True)
    faces = weld.reshape(-1)[faces]
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    normals = numpy.cross(b - a, c - a)
    lengths = numpy.linalg.norm(normals, axis=1)
    if numpy.any(lengths <= 0):
        return False
    normals /= lengths[:, None]
    edges = {}
    for f, tri in enumerate(faces):
        for k in range(3):
            e = (min(tri[k], tri[(k + 1) % 3]), max(tri[k], tri[(k + 1) % 3]))
            edges.setdefault(e, []).append((f, tri[(k + 2) % 3]))
    if any(len(v) != 2 for v in edges.values()):
        return False
    scale = float(numpy.ptp(vertices, axis=0).max())
    limit = tolerance * scale
    for (f, opposite_f), (g, opposite_g) in edges.values():
        if (numpy.dot(normals[f], vertices[opposite_g] - a[f]) > limit
                or numpy.dot(normals[g], vertices[opposite_f] - a[g]) > limit):
            return False
    return True


def lone_convex_object(scene, folder):
    """The name of the scene's only object when it is a closed convex mesh, else None."""
    objects = scene.get("objects", [])
    if len(objects) != 1 or "mesh" not in objects[0] or not objects[0]["mesh"].endswith(".obj"):
        return None
    path = os.path.join(folder, objects[0]["mesh"])
    if not os.path.exists(path):
        return None
    vertices, faces = read_obj(path)
    return objects[0].get("name", "object") if is_closed_convex(vertices, faces) else None
