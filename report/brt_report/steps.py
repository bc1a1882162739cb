"""Steps of the pipeline: one tool invocation each, planned before any runs, reused when
what it reads and its settings have not changed.

A step's key is a SHA-256 over the tool (the content of its executable and of the plugins
it can load: a rebuilt tool reruns its steps even with the same version string), its
command line (paths relative to the report) and the content hashes of every file it reads:
its own inputs, and for a step that reads a scene, every file that scene reads as the
scene's loader lists it (`brt-compress scene-facts`, facts.py). After a step ran, a stamp
beside its first output (`.steps/<output name>.json` in that folder, so a scene's assets
are reused by every report that needs them) records the key, the content hash of each
output, the seconds it took and what the tool printed; a later run reuses the step only
when the key matches and every output still has the content the stamp recorded (a swapped
output reruns its step).

Nothing is removed before a tool has succeeded: tools replace their output files
atomically, and a folder output (a dataset) is moved aside while its tool runs and put
back if it fails.
"""

import dataclasses
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time


@dataclasses.dataclass
class Step:
    id: str                  # unique in a run, a file name: "bunny_small.transfer.cta"
    kind: str                # meso, material, mesh, light, transfer, render, ...
    why: str                 # what it is needed for (printed in the plan)
    argv: list               # the command, argv[0] a tool name (brt-compress, brt-render)
    outputs: list            # files or folders it writes
    inputs: list = dataclasses.field(default_factory=list)  # files or folders it reads
    cwd: str = "."
    estimate: float = 0.0    # seconds (rough: see Runner.estimate)
    skip: str = ""           # non-empty: left out of this run, and why
    checkpoint: str = ""     # a folder an interrupted run leaves (transfer): continue it, --resume
    scene: str = ""          # a scene file the step reads: every file it reads is an input too
    # "all" of the scene, or only what a "transfer" reads of it (its objects and materials and
    # their files: not the camera, environment or lights, which a relit or new view keeps)
    scene_reads: str = "all"
    # A transfer run through an MPI launcher (the config's "launcher": brt-compress-mpi on
    # its processes). Not part of the key: the asset is the same on any number of processes.
    launcher: list = dataclasses.field(default_factory=list)


class StepFailed(RuntimeError):
    pass


# brt-compress commands that write their facts beside their output as OUTPUT.json.
SIDECAR_COMMANDS = {"light", "material", "transfer", "mesh"}


def with_sidecar(argv, outputs):
    """`outputs` and, for a command that writes one, its output's sidecar (the facts the
    report reads)."""
    command = next((a for a in argv[1:] if not a.startswith("-")), "")
    if argv[0] == "brt-compress" and command in SIDECAR_COMMANDS:
        return list(outputs) + [outputs[0] + ".json"]
    return list(outputs)


class Generated:
    """Files the plan writes itself (variant scenes, the stability suite's inputs): known by
    their content while planning, written only when a run needs them, so a dry run writes
    nothing and still keys the steps that read them."""

    def __init__(self):
        self.text = {}

    def add(self, path, text):
        path = os.path.abspath(path)
        if self.text.get(path, text) != text:
            raise ValueError(f"{path}: planned twice with different contents")
        self.text[path] = text
        return path

    def write(self, path):
        """Writes `path` if it is planned and differs from what is on disk."""
        path = os.path.abspath(path)
        if path not in self.text:
            return
        try:
            with open(path) as f:
                if f.read() == self.text[path]:
                    return
        except OSError:
            pass
        os.makedirs(os.path.dirname(path), exist_ok=True)
        write_text(path, self.text[path])


class Hashes:
    """Content hashes of files and folders (memoised by size and modification time) and of
    planned files (by their planned content)."""

    def __init__(self, generated):
        self.generated = generated
        self._memo = {}

    def exists(self, path):
        return os.path.abspath(path) in self.generated.text or os.path.exists(path)

    def of(self, path):
        planned = self.generated.text.get(os.path.abspath(path))
        if planned is not None:
            return hashlib.sha256(planned.encode()).hexdigest()
        st = os.stat(path)
        memo = (os.path.abspath(path), st.st_size, st.st_mtime_ns)
        if memo in self._memo:
            return self._memo[memo]
        h = hashlib.sha256()
        if os.path.isdir(path):
            for root, dirs, files in os.walk(path):
                dirs.sort()
                for name in sorted(files):
                    full = os.path.join(root, name)
                    h.update(os.path.relpath(full, path).encode())
                    h.update(self.of(full).encode())
        else:
            with open(path, "rb") as f:
                for block in iter(lambda: f.read(1 << 20), b""):
                    h.update(block)
        self._memo[memo] = h.hexdigest()
        return self._memo[memo]


class Runner:
    """Plans and runs steps in order; `tools` maps a tool name to its executable; `facts`
    gives the files a scene reads (facts.Facts); outputs must lie inside `roots`."""

    def __init__(self, tools, facts, hashes, force=False, roots=(), log=sys.stdout, progress=None):
        self.tools = tools
        self.facts = facts
        self.hashes = hashes
        self.force = force
        self.roots = [os.path.realpath(r) for r in roots]
        self.log = log
        # Steps are written quiet (-q); on a terminal they run without it, their progress
        # lines going straight to it (the key keeps the step's own command line).
        self.progress = sys.stderr.isatty() if progress is None else progress
        self._versions = {name: self._identity(exe) for name, exe in tools.items()}

    def _identity(self, exe):
        """The tool as a step depends on it: the content of its executable (its version is
        in it) and of the shared objects beside it or in ../lib/brt (brt-render's plugins)."""
        path = os.path.realpath(shutil.which(exe) or exe)
        here = os.path.dirname(path)
        plugins = sorted(os.path.join(d, f) for d in (here, os.path.join(here, "..", "lib", "brt"))
                         if os.path.isdir(d) for f in os.listdir(d) if f.endswith(".so"))
        return " ".join(self.hashes.of(f) for f in [path] + plugins)

    # -- what a step reads -------------------------------------------------------------
    def reads(self, step):
        """Every file the step reads, or None while its scene's facts are not known (its
        assets are not built yet)."""
        files = list(step.inputs)
        if step.scene:
            facts = self.facts.of(step.scene)
            if facts is None:
                return None
            files += facts["transfer"]["inputs"] if step.scene_reads == "transfer" else [i["path"] for i in facts["inputs"]]
        return list(dict.fromkeys(os.path.abspath(f) for f in files))

    def check_roots(self, steps):
        """Every output inside the report folder or a scene's assets/ folder: a config key or
        recipe that names a path elsewhere is refused before anything runs."""
        for step in steps:
            for out in step.outputs:
                real = os.path.realpath(out)
                if not any(real == r or real.startswith(r + os.sep) for r in self.roots):
                    raise ValueError(f"step {step.id}: its output {out} lies outside the report folder and the "
                                     f"scenes' assets/ folders ({', '.join(self.roots)}); refusing to write there")

    # -- keys and stamps -------------------------------------------------------------
    def key(self, step):
        """The step's key, or None while what it reads is not known or not built."""
        files = self.reads(step)
        if files is None or not all(self.hashes.exists(f) for f in files):
            return None
        here = os.path.dirname(stamp_path(step))

        def rel(path):  # relative to the stamp's folder: a moved tree keeps its keys
            return os.path.relpath(os.path.abspath(path), here)

        parts = {"tool": self._versions[step.argv[0]],
                 "argv": [rel(a) if os.path.isabs(a) else a for a in step.argv],
                 "cwd": rel(step.cwd),
                 "inputs": {rel(p): self.hashes.of(p) for p in files}}
        if step.scene and step.scene_reads == "transfer":  # the scene file itself is not an input
            parts["scene"] = _relative_paths(self.facts.of(step.scene)["transfer"]["description"], rel)
        return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()

    def output_hashes(self, step):
        here = os.path.dirname(stamp_path(step))
        return {os.path.relpath(os.path.abspath(o), here): self.hashes.of(o) for o in step.outputs}

    def status(self, step):
        """'skip', 'reuse' or 'run' (inputs not built yet count as changed)."""
        if step.skip:
            return "skip"
        if self.force or not all(os.path.exists(p) for p in step.outputs):
            return "run"
        s = read_stamp(step)
        key = self.key(step)
        if not s or key is None or s.get("key") != key:
            return "run"
        return "reuse" if s.get("outputs") == self.output_hashes(step) else "run"

    def estimate(self, step):
        """The last run's time of this step if there was one, else the step's own guess."""
        s = read_stamp(step)
        return s["seconds"] if s and "seconds" in s else step.estimate

    # -- the plan ----------------------------------------------------------------------
    def plan(self, steps):
        """Each step's status; a step reading what an earlier step rebuilds runs too."""
        statuses, rebuilt = {}, set()
        for step in steps:
            status = self.status(step)
            if status == "reuse" and any(p in rebuilt for p in (self.reads(step) or [])):
                status = "run"
            if status == "run":
                rebuilt.update(os.path.abspath(p) for p in step.outputs)
            statuses[step.id] = status
        return statuses

    def print_plan(self, steps, title="plan"):
        total = 0.0
        statuses = self.plan(steps)
        print(f"{title}: {len(steps)} steps", file=self.log)
        for i, step in enumerate(steps, 1):
            status = statuses[step.id]
            seconds = self.estimate(step) if status == "run" else 0.0
            total += seconds
            detail = {"run": f"run, about {_duration(seconds)}", "reuse": "reuse (inputs and settings unchanged)",
                      "skip": f"skip: {step.skip}"}[status]
            through = f"\n       through: {' '.join(step.launcher)} brt-compress-mpi" if step.launcher else ""
            print(f"  {i:3d}. [{step.kind}] {step.id}: {detail}\n       why: {step.why}{through}", file=self.log)
        print(f"estimated time: {_duration(total)} (steps not run before: the step's own rough "
              "estimate; others: their last run)", file=self.log)
        self.log.flush()

    # -- running -----------------------------------------------------------------------
    def run(self, step):
        """Runs (or reuses) a step; returns its stamp (key, output hashes, seconds, stdout)."""
        for path in step.inputs + ([step.scene] if step.scene else []):
            self.hashes.generated.write(path)
        status = self.status(step)
        if status == "skip":
            return None
        if status == "reuse":
            return read_stamp(step)
        args = [a for a in step.argv[1:] if a != "-q"] if self.progress else step.argv[1:]
        if step.checkpoint and os.path.isdir(step.checkpoint):
            if self.force:  # --force starts afresh: an old checkpoint is not continued
                shutil.rmtree(step.checkpoint)
                print(f"   (--force: removed the interrupted run's checkpoint {step.checkpoint})", file=self.log)
            else:
                args.append("--resume")  # the tool refuses a checkpoint made with other settings
                print(f"   (continuing the interrupted run in {step.checkpoint})", file=self.log)
        key = self.key(step)
        print(f"== {step.id}: {' '.join(step.argv)}", file=self.log)
        self.log.flush()
        for out in step.outputs:
            os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        aside = _move_folders_aside(step.outputs)  # a dataset's tool writes a new folder
        start = time.monotonic()
        tool = step.launcher + [self.tools["brt-compress-mpi"]] if step.launcher else [self.tools[step.argv[0]]]
        p = subprocess.run(tool + args, cwd=step.cwd, stdout=subprocess.PIPE,
                           stderr=None if self.progress else subprocess.PIPE, text=True)
        seconds = time.monotonic() - start
        self.log.write(p.stdout)
        missing = [o for o in step.outputs if not os.path.exists(o)]
        if p.returncode != 0 or missing:
            _put_back(aside)
            self.log.write(p.stderr or "")
            raise StepFailed(f"step {step.id} failed (exit {p.returncode}): {' '.join(step.argv)}" if p.returncode
                             else f"step {step.id} did not write {', '.join(missing)}")
        for moved in aside.values():
            shutil.rmtree(moved, ignore_errors=True)
        self.facts.forget_failures()  # what the step built may be what a scene was missing
        stamp = {"key": key if key is not None else self.key(step), "outputs": self.output_hashes(step),
                 "seconds": seconds, "stdout": p.stdout, "argv": step.argv}
        os.makedirs(os.path.dirname(stamp_path(step)), exist_ok=True)
        write_text(stamp_path(step), json.dumps(stamp, indent=1))
        print(f"   ({seconds:.1f} s)", file=self.log)
        return stamp


def _relative_paths(value, rel):
    """A JSON value with every absolute path in it made relative (a moved tree keeps its keys)."""
    if isinstance(value, dict):
        return {k: _relative_paths(v, rel) for k, v in value.items()}
    if isinstance(value, list):
        return [_relative_paths(v, rel) for v in value]
    return rel(value) if isinstance(value, str) and os.path.isabs(value) else value


def _move_folders_aside(outputs):
    """Existing folder outputs renamed to a name beside them; returns {output: moved}."""
    aside = {}
    for out in outputs:
        if os.path.isdir(out):
            moved = f"{out}.previous-{os.getpid()}"
            os.replace(out, moved)
            aside[out] = moved
    return aside


def _put_back(aside):
    for out, moved in aside.items():
        if os.path.isdir(out):
            shutil.rmtree(out)
        os.replace(moved, out)


def stamp_path(step):
    """`.steps/OUTPUT.json` beside the step's first output."""
    first = os.path.abspath(step.outputs[0])
    return os.path.join(os.path.dirname(first), ".steps", os.path.basename(first) + ".json")


def read_stamp(step):
    """The stamp of a step's last run, or None."""
    try:
        with open(stamp_path(step)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def write_text(path, text):
    """Writes a file whole or not at all (a temporary renamed over it)."""
    temporary = f"{path}.tmp{os.getpid()}"
    with open(temporary, "w") as f:
        f.write(text)
    os.replace(temporary, path)


def _duration(seconds):
    if seconds < 10:
        return f"{seconds:.1f} s"
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
