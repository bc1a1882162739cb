"""Seeded mutation fuzzing of brt-report's config reader: every mutated config is either
accepted or refused with a ValueError naming the file (the message the user sees); any
other exception (a traceback) fails. Mutations: bytes of the text (flips, deletions,
duplications, truncation) and values of the parsed config (another type, a boundary
number, a deleted or unknown key, a deeper nesting).

  config_fuzz.py [--iterations N] [--seed S]
"""

import argparse
import copy
import json
import os
import random
import sys
import tempfile

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "report"))

SEED = {"title": "fuzz", "stability": False,
        "scenes": [{"scene": "scene.json", "name": "s", "lighting": {"set": 42, "free": 4}, "ground_truth_spp": 16,
                    "path_tracer_spp": [1, 4], "bi_scale_path_spp": 4, "brt_spp": 4, "fps_frames": 4,
                    "fps_resolution": [32, 32], "transfer": {"srbf": 162, "ranks": [16, 4]},
                    "variants": ["kcta", "direct_only"]}]}
VALUES = [None, True, False, 0, -1, 1, 2 ** 31, 2 ** 64, 1e308, -1e-308, 0.5, float("nan"), "", "x", "../..",
          "/etc/passwd", [], [1], [1, 2, 3], {}, {"k": 1}, ["kcta", "kcta"], "\u00e9\u0000"]


def load_report():
    """brt-report's command module (report/brt_report/cli.py), whose load_config reads configs."""
    from brt_report import cli
    return cli


def paths(value, prefix=()):
    """Every (path, value) inside a parsed JSON value."""
    yield prefix, value
    if isinstance(value, dict):
        for k, v in value.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from paths(v, prefix + (i,))


def mutate_value(config, rng):
    c = copy.deepcopy(config)
    for _ in range(rng.randint(1, 3)):
        places = list(paths(c))
        path, _ = rng.choice(places)
        if not path:
            continue
        parent = c
        for p in path[:-1]:
            parent = parent[p]
        key = path[-1]
        action = rng.randrange(4)
        if action == 0:
            parent[key] = copy.deepcopy(rng.choice(VALUES))
        elif action == 1 and isinstance(parent, dict):
            del parent[key]
        elif action == 2 and isinstance(parent, dict):
            parent[rng.choice(["colour", "spp", "scene2", "sett"])] = 1
        else:
            parent[key] = [parent[key]] if rng.random() < 0.5 else {"x": parent[key]}
    return json.dumps(c, allow_nan=True)


def mutate_text(text, rng):
    b = bytearray(text.encode())
    for _ in range(rng.randint(1, 6)):
        if not b:
            break
        at = rng.randrange(len(b))
        kind = rng.randrange(4)
        if kind == 0:
            b[at] ^= 1 << rng.randrange(8)
        elif kind == 1:
            del b[at:at + rng.randint(1, 16)]
        elif kind == 2:
            b[at:at] = b[at:at + rng.randint(1, 16)]
        else:
            del b[at:]
    return bytes(b)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--iterations", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    report = load_report()
    rng = random.Random(args.seed)
    accepted = refused = failed = 0
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "scene.json"), "w") as f:
            f.write("{}")
        path = os.path.join(d, "config.json")
        seed_text = json.dumps(SEED)
        for i in range(args.iterations):
            data = seed_text.encode() if i == 0 else (
                mutate_text(seed_text, rng) if i % 2 else mutate_value(SEED, rng).encode())
            with open(path, "wb") as f:
                f.write(data)
            try:
                config = report.load_config(path)
                for k, entry in enumerate(config.get("scenes", [])):
                    report.pipeline.scene_settings(entry, d, f"{path}: scenes[{k}]")
                accepted += 1
            except ValueError as e:
                if not str(e).startswith(path):
                    failed += 1
                    print(f"input {i}: refused without naming the file: {e}", file=sys.stderr)
                else:
                    refused += 1
            except Exception as e:  # noqa: BLE001 (anything else is what this looks for)
                failed += 1
                kept = os.path.join(SOURCE, f"config_fuzz_failure_{i}.json")
                with open(kept, "wb") as f:
                    f.write(data)
                print(f"input {i} escaped as {type(e).__name__}: {e} (kept as {kept})", file=sys.stderr)
    print(f"config    {args.iterations} inputs: {accepted} read, {refused} refused with a message, {failed} failed")
    sys.exit(1 if failed or accepted == 0 or refused == 0 else 0)


if __name__ == "__main__":
    main()
