"""What a scene is, from the tool that loads it (`brt-compress scene-facts --json`): every
file it reads, its objects (sizes, whether one is a lone convex body as built) and
materials (a VOTF, grey light weights, light from below). The plan's skip rules and the
steps' keys are read from these; the report keeps no scene knowledge of its own.

Facts are cached in the report folder (.facts/), one file per scene text, with the content
hash of every file they list: an entry is valid while those files are unchanged, so the
tool runs once per scene and change. A dry run asks the tool too (it only reads) but
writes no cache."""

import hashlib
import json
import math
import os
import subprocess

from .steps import write_text


class Facts:
    """`folder`: where the cache lives (None: no cache); `write`: False in a dry run."""

    def __init__(self, compress, folder, hashes, write=True):
        self.compress = compress
        self.folder = folder
        self.hashes = hashes
        self.write = write
        self._known = {}    # entry name -> facts, checked this run
        self.failed = {}    # scene path -> why its facts could not be read (assets not built?)

    def _entry(self, path, text):
        return hashlib.sha256((os.path.abspath(path) + "\0" + text).encode()).hexdigest()

    def of(self, path):
        """The facts of the scene at `path` (planned or on disk), or None when it cannot be
        loaded yet (a file it names is not built)."""
        path = os.path.abspath(path)
        text = self.hashes.generated.text.get(path)
        if text is None:
            try:
                with open(path) as f:
                    text = f.read()
            except OSError as e:
                self.failed[path] = f"cannot read: {e.strerror}"
                return None
        name = self._entry(path, text)
        cached = self._known.get(name) or self._cached(name)
        if cached is not None and self._still_valid(cached):
            self._known[name] = cached
            return cached["facts"]
        if path in self.failed:
            return None
        p = subprocess.run([self.compress, "-q", "scene-facts", "-", "--as", path, "--json"], input=text,
                           capture_output=True, text=True)
        if p.returncode != 0:
            self.failed[path] = p.stderr.strip()
            return None
        facts = json.loads(p.stdout)
        entry = {"facts": facts, "hashes": {i["path"]: self.hashes.of(i["path"]) for i in facts["inputs"]
                                            if os.path.abspath(i["path"]) != path}}
        if self.write and self.folder:
            os.makedirs(self.folder, exist_ok=True)
            write_text(os.path.join(self.folder, name + ".json"), json.dumps(entry))
        self._known[name] = entry
        return facts

    def forget_failures(self):
        """After a step ran: what it built may be what a scene was missing."""
        self.failed.clear()

    def _cached(self, name):
        if not self.folder:
            return None
        try:
            with open(os.path.join(self.folder, name + ".json")) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None

    def _still_valid(self, entry):
        for path, h in entry["hashes"].items():
            if not self.hashes.exists(path) or self.hashes.of(path) != h:
                return False
        return True


def lone_convex_object(facts):
    """The name of the scene's only object when what the transfer's skip needs holds, else
    None. Every property the skip relies on is checked (tests/report/test_skips.py has one
    case per property): one object; a mesh (not instanced tiles); its surface as built
    (transform and displacement applied) closed and convex, so nothing above a vertex's
    tangent plane can block it and no bounce can reach it; and no light through it: a
    material lit from below whose VOTF has holes would pass light through the body's far
    side, which --unoccluded does not gather."""
    objects = facts["objects"]
    if len(objects) != 1 or objects[0]["kind"] != "mesh" or not objects[0]["closed_convex"]:
        return None
    material = facts["materials"].get(objects[0]["material"] or "", {})
    if material.get("lit_from_below") and material.get("votf"):
        return None
    return objects[0]["name"]


def ground_truth_triangles(facts):
    """The triangles of the scene's explicit-geometry ground truth, estimated: a bi_scale
    object is covered by uv_area / tile_size^2 tiles of its material's tile_triangles, and
    the macro triangles' edges cut them: the more macro triangles a tile spans, the more
    edges cross each tile triangle (their length per tile grows with the square root of
    their number). Fitted to the table's six bi_scale objects: within 15 % of what the
    ground truth built (1.3 to 2.1 times the uncut count). Other objects are their own."""
    total = 0.0
    for o in facts["objects"]:
        m = facts["materials"].get(o["material"] or "", {})
        if m.get("type") == "bi_scale" and m.get("tile_triangles") and o.get("uv_area"):
            tiles = o["uv_area"] / m["tile_size"] ** 2
            total += tiles * m["tile_triangles"] * (1 + 0.06 * math.sqrt(o["triangles"] / tiles))
        else:
            total += o["triangles"]
    return total


def bi_scale_materials(facts):
    return {name: m for name, m in facts["materials"].items() if m["type"] == "bi_scale"}


def used_materials(facts):
    """The materials objects use (by name)."""
    return {o["material"] for o in facts["objects"] if o["material"]}
