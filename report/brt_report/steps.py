"""Steps of the pipeline: one tool invocation each, planned before any runs, reused when
its inputs and settings have not changed.

A step's key is a SHA-256 over the tool (its version, and the content of its executable
and of the plugins it can load: a rebuilt tool reruns its steps even with the same version
string), its command line (paths relative to the report) and the content hashes of every
input file. After a step ran, a stamp beside its first output (`.steps/<output name>.json`
in that folder, so a scene's assets are reused by every report that needs them) records
the key, the seconds it took and what the tool printed; a later run with the same key and
every output present reuses it.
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


class StepFailed(RuntimeError):
    pass


def _hash_path(path, cache):
    """Content hash of a file, or of a folder's files (names and contents, sorted)."""
    st = os.stat(path)
    memo = (path, st.st_size, st.st_mtime_ns)
    if memo in cache:
        return cache[memo]
    h = hashlib.sha256()
    if os.path.isdir(path):
        for root, dirs, files in os.walk(path):
            dirs.sort()
            for name in sorted(files):
                full = os.path.join(root, name)
                h.update(os.path.relpath(full, path).encode())
                h.update(_hash_path(full, cache).encode())
    else:
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    cache[memo] = h.hexdigest()
    return cache[memo]


class Runner:
    """Plans and runs steps in order; `tools` maps a tool name to its executable."""

    def __init__(self, tools, force=False, log=sys.stdout, progress=None):
        self.tools = tools
        self.force = force
        self.log = log
        # Steps are written quiet (-q); on a terminal they run without it, their progress
        # lines going straight to it (the key keeps the step's own command line).
        self.progress = sys.stderr.isatty() if progress is None else progress
        self._hashes = {}
        self._versions = {name: self._identity(exe) for name, exe in tools.items()}

    def _identity(self, exe):
        """The tool as a step depends on it: its --version, and the content of its executable
        and of the shared objects beside it or in ../lib/brt (brt-render's plugins)."""
        version = subprocess.run([exe, "--version"], capture_output=True, text=True, check=True).stdout.strip()
        path = os.path.realpath(shutil.which(exe) or exe)
        here = os.path.dirname(path)
        plugins = sorted(os.path.join(d, f) for d in (here, os.path.join(here, "..", "lib", "brt"))
                         if os.path.isdir(d) for f in os.listdir(d) if f.endswith(".so"))
        return " ".join([version] + [_hash_path(f, self._hashes) for f in [path] + plugins])

    # -- keys and stamps -------------------------------------------------------------
    def key(self, step):
        # Paths relative to the stamp's folder: a moved tree keeps its keys.
        here = os.path.dirname(stamp_path(step))

        def rel(path):
            return os.path.relpath(os.path.abspath(path), here)

        parts = {"tool": self._versions[step.argv[0]],
                 "argv": [rel(a) if os.path.isabs(a) else a for a in step.argv],
                 "cwd": rel(step.cwd),
                 "inputs": {rel(p): _hash_path(p, self._hashes) for p in step.inputs}}
        return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()

    def status(self, step):
        """'skip', 'reuse' or 'run' (inputs not built yet count as changed)."""
        if step.skip:
            return "skip"
        if self.force or not all(os.path.exists(p) for p in step.inputs + step.outputs):
            return "run"
        s = read_stamp(step)
        return "reuse" if s and s.get("key") == self.key(step) else "run"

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
            if status == "reuse" and any(os.path.abspath(p) in rebuilt for p in step.inputs):
                status = "run"
            if status == "run":
                rebuilt.update(os.path.abspath(p) for p in step.outputs)
            statuses[step.id] = status
        return statuses

    def print_plan(self, steps):
        total = 0.0
        statuses = self.plan(steps)
        print(f"plan: {len(steps)} steps", file=self.log)
        for i, step in enumerate(steps, 1):
            status = statuses[step.id]
            seconds = self.estimate(step) if status == "run" else 0.0
            total += seconds
            detail = {"run": f"run, about {_duration(seconds)}", "reuse": "reuse (inputs and settings unchanged)",
                      "skip": f"skip: {step.skip}"}[status]
            print(f"  {i:3d}. [{step.kind}] {step.id}: {detail}\n       why: {step.why}", file=self.log)
        print(f"estimated time: {_duration(total)} (steps not run before: the step's own rough "
              "estimate; others: their last run)", file=self.log)
        self.log.flush()

    # -- running -----------------------------------------------------------------------
    def run(self, step):
        """Runs (or reuses) a step; returns its stamp (key, seconds, stdout)."""
        status = self.status(step)
        if status == "skip":
            return None
        if status == "reuse":
            return read_stamp(step)
        for out in step.outputs:  # the tools refuse to overwrite
            if os.path.isdir(out):
                shutil.rmtree(out)
            elif os.path.exists(out):
                os.remove(out)
            os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        args = [a for a in step.argv[1:] if a != "-q"] if self.progress else step.argv[1:]
        if step.checkpoint and os.path.isdir(step.checkpoint):
            args.append("--resume")  # the tool refuses a checkpoint made with other settings
            print(f"   (continuing the interrupted run in {step.checkpoint})", file=self.log)
        print(f"== {step.id}: {' '.join(step.argv)}", file=self.log)
        self.log.flush()
        start = time.monotonic()
        p = subprocess.run([self.tools[step.argv[0]]] + args, cwd=step.cwd, stdout=subprocess.PIPE,
                           stderr=None if self.progress else subprocess.PIPE, text=True)
        seconds = time.monotonic() - start
        self.log.write(p.stdout)
        if p.returncode != 0:
            self.log.write(p.stderr or "")
            raise StepFailed(f"step {step.id} failed (exit {p.returncode}): {' '.join(step.argv)}")
        missing = [o for o in step.outputs if not os.path.exists(o)]
        if missing:
            raise StepFailed(f"step {step.id} did not write {', '.join(missing)}")
        stamp = {"key": self.key(step), "seconds": seconds, "stdout": p.stdout, "argv": step.argv}
        os.makedirs(os.path.dirname(stamp_path(step)), exist_ok=True)
        write_text(stamp_path(step), json.dumps(stamp, indent=1))
        print(f"   ({seconds:.1f} s)", file=self.log)
        return stamp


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
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def _duration(seconds):
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
