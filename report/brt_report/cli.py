"""brt-report: the planned pipeline from scene files to the error-against-run-time report.

  brt-report run CONFIG.json -o REPORT_DIR [--dry-run] [--force]
  brt-report assets [SCENE.json ...]

README "brt-report" documents the config, the steps, the skip rules and the outputs.
"""

import argparse
import fcntl
import json
import os
import shutil
import sys
import traceback
from concurrent.futures import ThreadPoolExecutor

from brt_report import figures, page, pipeline, results, scenes, stability
from brt_report.facts import Facts
from brt_report.steps import Generated, Hashes, Runner, StepFailed

# Where brt-report runs from: report/ of a source tree (report/brt-report), bin/ of an
# installed prefix (cmake --install), or an environment's bin/ (pip install ./report).
_here = os.path.dirname(os.path.abspath(sys.argv[0]))
# The config's schema travels with the package (cmake --install and pip both carry it).
SCHEMA_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "report-config.schema.json")


def find_tools(render=True, mpi=False):
    """brt-compress and brt-render (and with `mpi` brt-compress-mpi): $BRT_COMPRESS /
    $BRT_RENDER / $BRT_COMPRESS_MPI, else beside this script (installed), else the source
    tree's build/ (brt-compress-mpi: also beside the brt-compress found), else on the PATH;
    and oiiotool."""
    tools = {}
    wanted = [("brt-compress", "BRT_COMPRESS", "compressor")] + ([("brt-render", "BRT_RENDER", "renderer")] if render else [])
    for name, env, build in wanted + ([("brt-compress-mpi", "BRT_COMPRESS_MPI", "compressor")] if mpi else []):
        candidates = [os.environ.get(env), os.path.join(_here, name), os.path.join(_here, "..", "build", build, name),
                      shutil.which(name)]
        if name == "brt-compress-mpi":
            candidates.insert(1, os.path.join(os.path.dirname(tools["brt-compress"]), name))
        found = next((c for c in candidates if c and os.access(c, os.X_OK) and not os.path.isdir(c)), None)
        if not found:
            sys.exit(f"brt-report: {name} not found (set {env}, or build with bash scripts/build.sh"
                     + ("; it is built where Open MPI is installed: the config's launcher needs it)"
                        if name == "brt-compress-mpi" else ")"))
        tools[name] = os.path.abspath(found)
    oiiotool = shutil.which("oiiotool")
    if not oiiotool:
        sys.exit("brt-report: oiiotool not found (Debian openimageio-tools)")
    tools["oiiotool"] = oiiotool
    return tools


def _key_path(path):
    """scenes[0].lighting.set from a JSON Schema error's path."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (("." if out else "") + str(part))
    return out


def _expected(error):
    """What a JSON Schema error says was expected, in the words the README uses."""
    names = {"integer": "a whole number", "number": "a number", "string": "a string", "boolean": "true or false",
             "object": "an object", "array": "a list"}
    v, got = error.validator, json.dumps(error.instance)
    if v == "type":
        return f"expected {names.get(error.validator_value, error.validator_value)}, got {got}"
    if v == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(allowed))
        return f"unknown key(s) {', '.join(unknown)} (expected some of {', '.join(allowed)})"
    if v == "required":
        return f"missing key(s): {', '.join(k for k in error.validator_value if k not in error.instance)}"
    if v == "enum":
        return f"expected one of {', '.join(json.dumps(x) for x in error.validator_value)}, got {got}"
    if v in ("minimum", "maximum"):
        return f"expected a value {'at least' if v == 'minimum' else 'at most'} {error.validator_value}, got {got}"
    if v in ("minItems", "maxItems"):
        return f"expected {'at least' if v == 'minItems' else 'at most'} {error.validator_value} items, got {got}"
    if v == "pattern":
        return f"expected {error.schema.get('description', 'a value matching ' + error.validator_value)}, got {got}"
    return error.message


def load_config(path):
    """The config, validated whole against report-config.schema.json before any
    work: a ValueError naming the file, the key and what was expected."""
    import jsonschema  # Debian python3-jsonschema
    config = scenes.load(path)
    with open(SCHEMA_FILE) as f:
        validator = jsonschema.Draft202012Validator(json.load(f))
    errors = sorted(validator.iter_errors(config), key=lambda e: (list(map(str, e.path)), e.validator))
    if errors:
        where = _key_path(errors[0].path)
        raise ValueError(f"{path}: {where + ': ' if where else ''}{_expected(errors[0])}")
    return config


def unique(steps):
    """Steps in order, one per set of outputs (two scenes sharing a mesh build it once)."""
    seen, out = set(), []
    for step in steps:
        key = tuple(os.path.abspath(o) for o in step.outputs)
        if key not in seen:
            seen.add(key)
            out.append(step)
    return out


class FolderLock:
    """One `run` per report folder at a time: two would share transfer checkpoints and
    stamps. The lock is the kernel's (flock), released however the process ends."""

    def __init__(self, folder):
        os.makedirs(folder, exist_ok=True)
        self.path = os.path.join(folder, ".lock")
        self.file = open(self.path, "a+")
        try:
            fcntl.flock(self.file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.file.seek(0)
            holder = self.file.read().strip() or "another process"
            raise ValueError(f"{folder}: another brt-report run is using this report folder ({holder}); wait for it "
                             "or give another -o")
        self.file.seek(0)
        self.file.truncate()
        self.file.write(f"process {os.getpid()}")
        self.file.flush()


def plan_all(config, args, out, facts, generated, tools):
    config_dir = os.path.dirname(os.path.abspath(args.config))
    plans = [pipeline.ScenePlan(pipeline.scene_settings(entry, config_dir, f"{args.config}: scenes[{i}]"), out, facts,
                                generated)
             for i, entry in enumerate(config.get("scenes", []))]
    suite = stability.Suite(out, tools, generated) if config.get("stability") else None
    steps = unique([s for p in plans for s in p.steps] + (suite.steps if suite else []))
    for s in steps:  # the transfers on the processes of an MPI job
        if s.kind == "transfer":
            s.launcher = list(config.get("launcher", []))
    return plans, suite, steps


def run_report(args):
    config = load_config(args.config)
    tools = find_tools(mpi=bool(config.get("launcher")))
    out = os.path.abspath(args.output)
    generated = Generated()
    hashes = Hashes(generated)
    facts = Facts(tools["brt-compress"], os.path.join(out, ".facts"), hashes, write=not args.dry_run)
    plans, suite, steps = plan_all(config, args, out, facts, generated, tools)
    roots = [out] + sorted({os.path.join(p.folder, "assets") for p in plans})
    runner = Runner(tools, facts, hashes, force=args.force, roots=roots)
    runner.check_roots(steps)
    for path in generated.text:
        if not any(os.path.realpath(path).startswith(os.path.realpath(r) + os.sep) for r in roots):
            raise ValueError(f"{path}: a planned file outside the report folder; refusing to write it")
    for p in plans:
        for note in p.notes:
            print(f"{p.name}: leaves out: {note}" if p.complete else f"{p.name}: {note}")
    runner.print_plan(steps)
    if args.dry_run:
        return
    lock = FolderLock(out)  # noqa: F841 (held until the process ends)
    done = set()
    while True:
        for step in steps:
            if step.id in done:
                continue
            print(f"[{len(done) + 1}/{len(steps)}] {step.id}", flush=True)
            runner.run(step)
            done.add(step.id)
        if all(p.complete for p in plans):
            break
        # The assets are built: the scenes' facts are known, the rest can be planned.
        plans, suite, steps = plan_all(config, args, out, facts, generated, tools)
        missing = [p for p in plans if not p.complete]
        if missing:
            raise ValueError(f"{missing[0].scene}: cannot be loaded after its assets were built: "
                             f"{facts.failed.get(os.path.abspath(missing[0].scene), '')}")
        runner.check_roots(steps)
        for p in plans:
            for note in p.notes:
                print(f"{p.name}: leaves out: {note}")
        runner.print_plan([s for s in steps if s.id not in done], title="the rest of the plan, from the built assets")
    scene_results = [results.SceneResults(p) for p in plans]
    table, _ = results.write_tables(scene_results, out)
    print("\nTable 9.4 (table.md):\n" + table)
    if scene_results:
        figures.error_vs_time(scene_results, os.path.join(out, "error_vs_time.png"))
    with ThreadPoolExecutor(os.cpu_count()) as pool:  # the scenes' grids side by side (oiiotool)
        grids = dict(zip([r.name for r in scene_results], pool.map(lambda r: figures.scene_grids(r, out), scene_results)))
    rows = suite.check() if suite else []
    if suite:
        suite.write(rows)
        failed = [r["case"] for r in rows if not r["ok"]]
        print(f"stability: {len(rows) - len(failed)} of {len(rows)} cases within their bounds"
              + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    index = page.write(out, scene_results, grids, rows, {p.name: p.notes for p in plans},
                       config.get("title", "brt report"), page.provenance(tools, _here))
    print(f"report: {index}")
    if suite and any(not r["ok"] for r in rows):
        sys.exit(1)


def build_assets(args):
    """The scenes' assets from their recipes, their "brt" keys' lighting and transfer included
    unless --no-brt (scripts/build-scenes.sh calls this)."""
    tools = find_tools(render=False)
    source_scenes = os.path.join(_here, "..", "scenes")
    if not args.scenes and not os.path.isdir(source_scenes):
        raise ValueError("name the scene files (the default, every scene of the source tree's scenes/, is not here)")
    paths = args.scenes or sorted(os.path.join(source_scenes, f) for f in os.listdir(source_scenes)
                                  if f.endswith(".json") and f != "recipes.json")
    steps = []
    for path in paths:
        if not os.path.isfile(path):
            raise ValueError(f"{path}: no such scene file")
        steps += pipeline.asset_steps(os.path.abspath(path), os.path.basename(path)[:-5], not args.no_brt)[0]
    hashes = Hashes(Generated())
    roots = sorted({os.path.join(os.path.dirname(os.path.abspath(p)), "assets") for p in paths})
    runner = Runner(tools, Facts(tools["brt-compress"], None, hashes), hashes, roots=roots)
    runner.check_roots(steps)
    for step in unique(steps):
        target = [o for o in step.outputs if not (o.endswith(".json") and o[:-5] in step.outputs)][-1]  # not a sidecar
        if runner.status(step) == "reuse":
            print(f"brt-report: {target} is up to date")
            continue
        print(f"brt-report: building {target}", flush=True)
        stamp = runner.run(step)
        print(f"brt-report: {target} built in {stamp['seconds']:.0f} s")


def main():
    parser = argparse.ArgumentParser(prog="brt-report", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="plan, run (reusing what has not changed) and write the report")
    r.add_argument("config", help="report config (JSON): scenes and variants, README 'brt-report'")
    r.add_argument("-o", "--output", required=True, help="report folder (index.html, table.md, ...)")
    r.add_argument("--dry-run", action="store_true",
                   help="print the plan and stop: runs none of its steps and writes nothing")
    r.add_argument("--force", action="store_true", help="run every step again, reusing nothing (no checkpoint either)")
    a = sub.add_parser("assets", help="build the assets scenes name under assets/ from recipes.json beside them")
    a.add_argument("scenes", nargs="*", help="scene files (default: every scene in scenes/)")
    a.add_argument("--no-brt", action="store_true",
                   help="leave out the lighting and transfer of the scenes' \"brt\" keys (minutes each)")
    args = parser.parse_args()
    try:
        (run_report if args.command == "run" else build_assets)(args)
    except (ValueError, StepFailed) as e:
        sys.exit(f"brt-report: error: {e}")
    except OSError as e:  # a file the report writes or reads (a full disk, a folder not writable)
        sys.exit(f"brt-report: error: {e.filename or ''}: {e.strerror}")
    except KeyboardInterrupt:
        sys.exit("brt-report: interrupted (finished steps are kept and reused by the next run; an interrupted "
                 "transfer continues from its checkpoint)")
    except Exception as e:  # noqa: BLE001 (a bug: say so in one line, with the trace for a report)
        traceback.print_exc()
        print(f"brt-report: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
