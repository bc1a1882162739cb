"""The README's code blocks, checked against the programs they describe.

- Every ```sh block runs, in order, in one scratch copy of the checkout (scenes/ without
  its built assets, scripts/, report/, and build/ linked to the build tree), with bash
  -euo pipefail; it must exit 0, and every file it names after -o must then exist (but
  for a --dry-run).
  brt-view lines run under xvfb-run with a script that quits after the first frame.
- A `<!-- readme-test ... -->` comment right before a block adapts it, one directive a line:
    given DEST = SRC       copy the checkout's SRC to DEST first (a user's own file)
    tiny OLD => NEW        run with OLD replaced by NEW (a smaller size); OLD must occur
    not run: REASON        do not run it; every program it starts must still exist
    lines of PATH: A => B  each line of the block (comments dropped, A read as B) is in PATH
- Every untyped block that starts with one of the programs is a synopsis: its options are
  exactly those of the program's (and subcommand's) --help, neither more nor fewer.
- Every "[measured at A–B](#where-the-figures-come-from)" tag names commits of this repository.

  test_readme.py [-v] [ShellBlocks|Synopses|FigureTags]   (BRT_SOURCE_DIR, BRT_BUILD_DIR: the trees)
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE = os.environ.get("BRT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("BRT_BUILD_DIR", os.path.join(SOURCE, "build"))
README = os.path.join(SOURCE, "README.md")

# A synopsis' program, as the README writes it, and where it is in the build tree.
PROGRAMS = {"brt-compress": "compressor/brt-compress", "brt-compress-mpi": "compressor/brt-compress-mpi",
            "brt-render": "renderer/brt-render", "brt-view": "viewer/brt-view",
            "report/brt-report": None}
WITH_SUBCOMMANDS = {"brt-compress", "brt-compress-mpi", "report/brt-report"}
OPTION = re.compile(r"--[a-z][a-z0-9-]*")
SHORT = re.compile(r"(?<![\w-])-[a-zA-Z](?![\w-])")


class Block:
    def __init__(self, line, lang, text, marker):
        self.line, self.lang, self.text = line, lang, text
        self.given, self.tiny, self.not_run, self.lines_of = [], [], None, None
        for directive in marker:
            if m := re.fullmatch(r"given (\S+) = (\S+)", directive):
                self.given.append(m.groups())
            elif m := re.fullmatch(r"tiny (.+?) => (.*)", directive):
                self.tiny.append(m.groups())
            elif m := re.fullmatch(r"not run: (.+)", directive):
                self.not_run = m.group(1)
            elif m := re.fullmatch(r"lines of (\S+): (\S+) => (\S+)", directive):
                self.lines_of = m.groups()
            else:
                raise ValueError(f"README.md:{line}: unknown readme-test directive '{directive}'")

    def where(self):
        return f"README.md:{self.line}"


def read_blocks():
    """The README's fenced blocks with the readme-test marker just before each."""
    with open(README, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks, i = [], 0
    while i < len(lines):
        m = re.fullmatch(r"```(\w*)", lines[i])
        if not m:
            i += 1
            continue
        end = lines.index("```", i + 1)
        marker, j = [], i - 1
        if j >= 0 and lines[j].strip() == "-->":
            start = j
            while not lines[start].startswith("<!-- readme-test"):
                start -= 1
            first = lines[start][len("<!-- readme-test"):].strip(" :")
            marker = [d.strip() for d in ([first] if first else []) + lines[start + 1:j] if d.strip()]
        elif j >= 0 and (m2 := re.fullmatch(r"<!-- readme-test: (.*) -->", lines[j])):
            marker = [m2.group(1).strip()]
        blocks.append(Block(i + 1, m.group(1), "\n".join(lines[i + 1:end]), marker))
        i = end + 1
    return blocks


def commands(text):
    """The commands of a shell block: its lines joined at backslashes, heredoc bodies
    dropped, each split at && ; and |, as (first word, whole command)."""
    joined = re.sub(r"\\\n\s*", " ", text)
    out, heredoc = [], None
    for line in joined.split("\n"):
        if heredoc:
            heredoc = None if line.strip() == heredoc else heredoc
            continue
        if m := re.search(r"<<'?(\w+)'?", line):
            heredoc = m.group(1)
        code = line.split(" #")[0]
        for part in re.split(r"&&|;|\|", code):
            words = [w for w in part.split() if not re.fullmatch(r"\w+=\S*", w)]
            if words and words[0] in ("bash", "xvfb-run"):
                words = words[1:]
            if words:
                out.append((words[0], part.strip()))
    return out


def prepared(block):
    text = block.text
    for old, new in block.tiny:
        if old not in text:
            raise AssertionError(f"{block.where()}: tiny '{old}' does not occur in the block")
        text = text.replace(old, new)
    # brt-view: a window under Xvfb that quits after its first frame.
    return re.sub(r"^(build/viewer/brt-view[^#\n]*?)(\s+#.*)?$",
                  r"xvfb-run -a \1 --script readme_quit.txt\2", text, flags=re.M)


class ShellBlocks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="brt_readme_")
        shutil.copytree(os.path.join(SOURCE, "scenes"), os.path.join(cls.work, "scenes"),
                        ignore=lambda d, names: ["assets"] if os.path.samefile(d, os.path.join(SOURCE, "scenes")) else [])
        for folder in ("scripts", "report"):
            shutil.copytree(os.path.join(SOURCE, folder), os.path.join(cls.work, folder))
        os.symlink(os.path.abspath(BUILD), os.path.join(cls.work, "build"))
        os.makedirs(os.path.join(cls.work, "home"))
        with open(os.path.join(cls.work, "readme_quit.txt"), "w") as f:
            f.write("quit\n")
        cls.env = {k: v for k, v in os.environ.items() if k not in ("BRT_COMPRESS", "BRT_RENDER")}
        cls.env["HOME"] = os.path.join(cls.work, "home")
        # The README's python3 is Debian's, whose packages install-deps.sh installs (not a
        # pyenv or conda interpreter that may come first on a developer's PATH).
        cls.env["PATH"] = "/usr/bin:" + cls.env.get("PATH", "")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work)

    def exists(self, program):
        if "/" in program:
            return os.path.exists(os.path.join(self.work, program))
        return shutil.which(program) is not None

    def test_every_shell_block_runs_as_written(self):
        blocks = [b for b in read_blocks() if b.lang == "sh"]
        self.assertGreater(len(blocks), 5)
        for block in blocks:
            with self.subTest(block=block.where()):
                if block.not_run:
                    print(f"{block.where()}: not run ({block.not_run})", file=sys.stderr)
                    for program, command in commands(block.text):
                        self.assertTrue(self.exists(program), f"{block.where()}: '{program}' ({command}) does not exist")
                    continue
                for dest, src in block.given:
                    shutil.copy(os.path.join(SOURCE, src), os.path.join(self.work, dest))
                text = prepared(block)
                start = time.monotonic()
                run = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=self.work, env=self.env,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=1800)
                print(f"{block.where()}: ran in {time.monotonic() - start:.0f} s", file=sys.stderr, flush=True)
                self.assertEqual(run.returncode, 0, f"{block.where()} failed:\n{text}\n--- output:\n{run.stdout[-6000:]}")
                for _, command in commands(text):
                    if "--dry-run" in command:
                        continue  # a plan only: it writes nothing
                    for output in re.findall(r"(?:^|\s)-o\s+(\S+)", command):
                        path = os.path.join(self.env["HOME"], output[2:]) if output.startswith("~/") else os.path.join(self.work, output)
                        self.assertTrue(os.path.exists(path), f"{block.where()}: -o {output} was not written")


def help_options(program, subcommand):
    if program == "report/brt-report":
        argv = ["/usr/bin/python3", os.path.join(SOURCE, "report", "brt-report")]
    else:
        argv = [os.path.join(BUILD, PROGRAMS[program])]
    argv += ([subcommand] if subcommand else []) + ["--help"]
    out = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60).stdout
    options, short = set(), {}
    for line in out.split("\n"):
        # CLI11: "  -o,--output TEXT"; argparse: "  -o DIR, --output DIR"
        if m := re.match(r"\s+(?:(-\w)(?: \S+)?,\s?)?(--[a-z][a-z0-9-]*)", line):
            options.add(m.group(2))
            if m.group(1):
                short[m.group(1)] = m.group(2)
    return options - {"--help"}, short, out


class Synopses(unittest.TestCase):
    def test_every_synopsis_lists_exactly_the_programs_options(self):
        checked = 0
        for block in read_blocks():
            if block.lang or block.not_run:
                continue
            synopsis, shorts, key = {}, {}, None
            for line in block.text.split("\n"):
                words = line.split()
                if words and not line[0].isspace():  # a command starts; indented lines continue it
                    key = None
                    if words[0] in PROGRAMS:
                        sub = words[1] if (words[0] in WITH_SUBCOMMANDS and len(words) > 1
                                           and re.fullmatch(r"[a-z][a-z-]*", words[1])) else None
                        key = (words[0], sub)
                        synopsis.setdefault(key, set())
                        shorts.setdefault(key, set())
                if key:
                    synopsis[key] |= set(OPTION.findall(line))
                    shorts[key] |= set(SHORT.findall(line))
            for (program, sub), options in synopsis.items():
                with self.subTest(synopsis=f"{block.where()} {program} {sub or ''}"):
                    documented, short, out = help_options(program, sub)
                    options = options | {short[s] for s in shorts[(program, sub)] if s in short}
                    self.assertTrue(documented, f"{program} {sub} --help lists no options:\n{out}")
                    self.assertEqual(sorted(options - documented), [],
                                     f"{block.where()}: in the synopsis of {program} {sub or ''} but not in its --help")
                    self.assertEqual(sorted(documented - options), [],
                                     f"{block.where()}: in {program} {sub or ''} --help but not in its synopsis")
                    checked += 1
        self.assertGreater(checked, 10)

    def test_blocks_said_to_be_another_files_lines_are(self):
        blocks = [b for b in read_blocks() if b.lines_of]
        self.assertTrue(blocks)
        for block in blocks:
            path, old, new = block.lines_of
            with open(os.path.join(SOURCE, path), encoding="utf-8") as f:
                body = f.read()
            for line in block.text.split("\n"):
                code = line.split("#")[0].strip().replace(old, new)
                if code:
                    self.assertIn(code, body, f"{block.where()}: '{code}' is not in {path}")


class FigureTags(unittest.TestCase):
    TAG = re.compile(r"\[measured at ([0-9a-f]{7,})(?:–([0-9a-f]{7,}))?\]\(#where-the-figures-come-from\)")

    def test_every_figure_tag_names_a_commit_of_this_repository(self):
        with open(README, encoding="utf-8") as f:
            text = f.read()
        self.assertIn("\n## Where the figures come from\n", text)
        self.assertNotIn("[measured at", self.TAG.sub("", text), "a measured-at tag not in the form [measured at A(–B)](#where-the-figures-come-from)")
        commits = {c for pair in self.TAG.findall(text) for c in pair if c}
        self.assertGreater(len(commits), 10)
        if not os.path.isdir(os.path.join(SOURCE, ".git")):
            print(f"{SOURCE} is not a git checkout: the tags' commits cannot be looked up", file=sys.stderr)
            return
        for commit in sorted(commits):
            found = subprocess.run(["git", "-C", SOURCE, "cat-file", "-e", commit + "^{commit}"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            self.assertEqual(found.returncode, 0, f"README.md: [measured at {commit}]: no such commit")


if __name__ == "__main__":
    unittest.main()
