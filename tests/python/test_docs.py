"""The snippets of README.md, docs/guide.md and docs/campaigns.md, run as a
reader runs them.

Every fenced code block of the three files is found here, in the Markdown
itself, so the docs and this test cannot drift apart. Each block is run or
checked as its language says, from a fresh directory that stands for the
repository root (`target/snippets/`, with `tools`, `tests` and `target`
linked to the real ones, so files a snippet writes stay out of the work
tree):

* `python`: run in its own interpreter (`PYTHONPATH=tools/python`, as
  docs/campaigns.md says for `rtoc_campaign`);
* `sh`: each command line run by bash (comment lines are not commands);
* `rust`: compiled and run by rustdoc against the workspace's crates that
  it `use`s (built with `cargo build --release`), as a doctest is;
* `toml`: a campaign file, read and checked by `rtoc_campaign.load_config`
  against the FMUs (what `cargo xtask campaign FILE --check` does);
* `json`: parsed (and written where `file=` says);
* `xml`: a system structure (SSD): packed with the FMUs it names into an
  SSP archive, read by fmpy's SSP reader (which validates it against the SSP
  1.0 schema), and simulated by fmpy's SSP master with the system input
  `target_position` at 1 m: the plant must end within the controller's
  default tolerance of it;
* `text`: not code (a layout), unless marked `output`;
* any other language (`modelica`) must be marked `skip`.

How blocks combine is marked in the Markdown by an HTML comment on the line
just before the block's opening fence (invisible on a rendered page):

    <!-- snippet: KEY=VALUE KEY ... -->

with values quoted ("...") where they hold spaces. The keys:

* `name=ID`: names the block, for the keys below.
* `after=ID`: this block follows block ID. A Python block after a Python
  block is run as one program, ID's code first; `after=ID:definitions`
  takes only ID's imports and top-level `def` and `class` statements (the
  guide's "the imports and class Slave of the master in 'In fmpy'"). Any
  other block ID has run (once per session) before this one.
* `fragment into=ID before="LINE"`: a part of block ID, not a program of
  its own: it is inserted into ID's program before the first line that
  reads LINE (leading and trailing spaces aside), and that program is run.
* `output`: on a `text` block: what the block before it prints (compared
  line by line, runs of spaces as one; when the program is another block's
  and then this one's, its last lines). On a Python block, `output=inline`:
  what it prints is the first `code` span of the paragraph after the block
  ("It prints `...`"); `output=ID`: it prints what block ID is documented
  to print.
* `file=PATH`: the block is the file PATH: a file of the repository must
  equal it, whole-line comments aside; any other PATH is written (in the
  fresh directory) for the blocks after it.
* `lines=N,M`: of a shell block, only these command lines run (1 = the
  first); `why="..."` says why the others do not.
* `fresh=PATH`: PATH (under target/) is removed before the block runs, so a
  command that resumes runs as on a fresh clone.
* `table=PATH`: on a Markdown table (the comment just before its first
  row): every row of the table is a row of the generated file PATH.
* `skip="REASON"`: not run; the reason is reported.
"""

import ast
import json
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import zipfile
from dataclasses import dataclass

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = ROOT / "target"
DOCS = ["README.md", "docs/guide.md", "docs/campaigns.md"]
# the fresh "repository root" the snippets run in
SCRATCH = TARGET / "snippets"
MARK = re.compile(r"^<!--\s*snippet:(.*?)-->\s*$")
FENCE = re.compile(r"^```(\w*)\s*$")
KEYS = {"name", "after", "fragment", "into", "before", "output", "file", "lines", "why",
        "fresh", "table", "skip"}
RUNS_AS_IS = {"python", "sh", "rust", "toml", "json", "xml"}
TIMEOUT = 900  # s, for one command (the example campaign takes about half a minute)


@dataclass
class Block:
    doc: str
    line: int  # of the opening fence (or of a table's first row)
    lang: str  # "table" for a marked Markdown table
    code: str
    marks: dict
    after_text: str = ""  # the paragraph after the block
    output: list | None = None  # the lines of a following `output` block
    is_output: bool = False

    @property
    def id(self):
        name = self.marks.get("name")
        return f"{self.doc}:{self.line}" + (f"-{name}" if name else "")


def normalised(text):
    return [" ".join(line.split()) for line in text.splitlines() if line.strip()]


def parse_marks(text):
    marks = {}
    for word in shlex.split(text):
        key, eq, value = word.partition("=")
        if key not in KEYS:
            raise ValueError(f"unknown snippet key {key!r} (known: {', '.join(sorted(KEYS))})")
        marks[key] = value if eq else True
    return marks


def parse(doc):
    """The fenced blocks and marked tables of `doc`, in order."""
    lines = (ROOT / doc).read_text().splitlines()
    blocks, marks, i = [], {}, 0
    while i < len(lines):
        m, f = MARK.match(lines[i]), FENCE.match(lines[i])
        if m:
            marks = parse_marks(m.group(1))
            i += 1
            if "table" in marks:
                start = i
                while i < len(lines) and lines[i].startswith("|"):
                    i += 1
                assert i > start, f"{doc}:{start + 1}: a `table` mark not followed by a table"
                blocks.append(Block(doc, start + 1, "table", "\n".join(lines[start:i]), marks))
                marks = {}
            continue
        if f:
            start, lang = i, f.group(1)
            i += 1
            while i < len(lines) and lines[i].rstrip() != "```":
                i += 1
            assert i < len(lines), f"{doc}:{start + 1}: unclosed code block"
            block = Block(doc, start + 1, lang, "\n".join(lines[start + 1:i]) + "\n", marks)
            j = i + 1
            while j < len(lines) and not lines[j].strip():
                j += 1
            para = []
            while j < len(lines) and lines[j].strip() and not FENCE.match(lines[j]):
                para.append(lines[j])
                j += 1
            block.after_text = " ".join(para)
            if marks.get("output") is True:
                assert lang == "text", f"{doc}:{start + 1}: a bare `output` mark is for text blocks"
                block.is_output = True
                runnable = [b for b in blocks if b.lang == "python"]
                assert runnable, f"{doc}:{start + 1}: an `output` block with no Python block before it"
                runnable[-1].output = normalised(block.code)
            blocks.append(block)
            marks = {}
        else:
            assert not marks, f"{doc}:{i + 1}: a snippet mark not followed by a block"
        i += 1
    return blocks


BLOCKS = [b for doc in DOCS for b in parse(doc)]
NAMED = {b.marks["name"]: b for b in BLOCKS if "name" in b.marks}
TESTED = [b for b in BLOCKS if not b.is_output and (b.lang != "text" or b.marks)]


def ref(block, key):
    """The block named by `block`'s `key` (and what follows a colon)."""
    name, _, what = block.marks[key].partition(":")
    assert name in NAMED, f"{block.id}: {key}={name}: no block has that name"
    return NAMED[name], what


# --- the fresh directory ---------------------------------------------------


@pytest.fixture(scope="session")
def scratch():
    shutil.rmtree(SCRATCH, ignore_errors=True)  # symlinks inside are unlinked, not followed
    SCRATCH.mkdir(parents=True)
    for name in ("tools", "tests"):
        (SCRATCH / name).symlink_to(ROOT / name)
    (SCRATCH / "target").symlink_to(TARGET)
    return SCRATCH


RAN = {}  # block id -> None (it ran) or the failure's message


def ensure_ran(block, scratch):
    """Runs `block` once per session; fails as it failed."""
    if block.id not in RAN:
        try:
            RUNNERS[block.lang](block, scratch)
            RAN[block.id] = None
        except BaseException as e:  # noqa: BLE001 (the dependents report it)
            RAN[block.id] = f"{type(e).__name__}: {e}"
            raise
    elif RAN[block.id] is not None:
        pytest.fail(f"{block.id}, which this block follows, failed: {RAN[block.id]}")


def run(args, scratch, what, **kw):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, ["tools/python",
                                                                   os.environ.get("PYTHONPATH")])),
               MPLBACKEND="Agg")
    r = subprocess.run(args, cwd=scratch, env=env, capture_output=True, text=True,
                       timeout=TIMEOUT, **kw)
    if r.returncode != 0:
        pytest.fail(f"{what} failed ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-5000:]}")
    return r


# --- Python ----------------------------------------------------------------


def definitions(program):
    """The imports and top-level def and class statements of `program`."""
    tree, lines = ast.parse(program), program.splitlines()
    keep = (ast.Import, ast.ImportFrom, ast.FunctionDef, ast.ClassDef)
    out = []
    for node in tree.body:
        if isinstance(node, keep):
            first = min([node.lineno] + [d.lineno for d in getattr(node, "decorator_list", [])])
            out.append("\n".join(lines[first - 1:node.end_lineno]))
    return "\n\n".join(out) + "\n"


def program(block, scratch):
    """(source, whether another block's whole program comes first)."""
    if "into" in block.marks:
        base, _ = ref(block, "into")
        source, _ = program(base, scratch)
        lines = source.splitlines(keepends=True)
        at = [i for i, line in enumerate(lines) if line.strip() == block.marks["before"].strip()]
        assert at, f"{block.id}: no line {block.marks['before']!r} in {base.id}"
        return "".join(lines[:at[0]] + [block.code] + lines[at[0]:]), True
    if "after" in block.marks:
        dep, what = ref(block, "after")
        if dep.lang == "python":
            source, _ = program(dep, scratch)
            if what == "definitions":
                return definitions(source) + "\n" + block.code, False
            assert not what, f"{block.id}: after={dep.marks['name']}:{what}: only :definitions"
            return source + "\n" + block.code, True
        ensure_ran(dep, scratch)
    return block.code, False


def expected(block):
    """What `block` is documented to print (lines), or None."""
    out = block.marks.get("output")
    if block.output is not None:
        return block.output
    if out == "inline":
        spans = re.findall(r"`([^`]+)`", block.after_text)
        assert spans, f"{block.id}: output=inline but no `code` after the block"
        return normalised(spans[0])
    if isinstance(out, str):
        other = NAMED.get(out)
        assert other, f"{block.id}: output={out}: no block has that name"
        return expected(other)
    return None


def run_python(block, scratch):
    source, continued = program(block, scratch)
    path = scratch / f"snippet_{block.doc.replace('/', '_').replace('.', '_')}_{block.line}.py"
    path.write_text(source)
    got = normalised(run([sys.executable, path.name], scratch, block.id).stdout)
    want = expected(block)
    if want is not None:
        seen = got[-len(want):] if continued else got
        assert seen == want, f"{block.id} printed\n" + "\n".join(got) + "\nwhere the docs say\n" \
            + "\n".join(want)


# --- shell -----------------------------------------------------------------


def run_sh(block, scratch):
    if "after" in block.marks:
        ensure_ran(ref(block, "after")[0], scratch)
    commands = [line for line in block.code.splitlines()
                if line.strip() and not line.strip().startswith("#")]
    if "lines" in block.marks:
        commands = [commands[int(n) - 1] for n in block.marks["lines"].split(",")]
    if "fresh" in block.marks:
        path = (TARGET / pathlib.Path(block.marks["fresh"]).relative_to("target")).resolve()
        assert path.is_relative_to(TARGET.resolve()), f"{block.id}: fresh= must be under target/"
        shutil.rmtree(path, ignore_errors=True)
    for command in commands:
        assert "xtask test" not in command, f"{block.id}: would run this suite inside itself"
        run(["bash", "-euo", "pipefail", "-c", command], scratch, f"{block.id}: {command.strip()}")


# --- Rust ------------------------------------------------------------------


def cargo():
    return os.environ.get("CARGO", shutil.which("cargo") or "cargo")


def run_rust(block, scratch):
    crates = sorted(set(re.findall(r"\buse (\w+)::", block.code)) - {"std", "core", "alloc"})
    packages = [a for c in crates for a in ("-p", c.replace("_", "-"))]
    r = subprocess.run([cargo(), "build", "--release", "--lib", "--message-format=json", *packages],
                       cwd=ROOT, capture_output=True, text=True, timeout=TIMEOUT)
    assert r.returncode == 0, r.stderr[-5000:]
    externs, edition = [], "2021"
    for line in r.stdout.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] in crates:
            rlib = next(f for f in msg["filenames"] if f.endswith(".rlib"))
            externs += ["--extern", f"{msg['target']['name']}={rlib}"]
            edition = msg["target"]["edition"]
    assert len(externs) == 2 * len(crates), f"{block.id}: not all of {crates} were built"
    rustdoc = pathlib.Path(cargo()).with_name("rustdoc")
    md = scratch / f"snippet_{block.line}.md"
    md.write_text(f"```rust\n{block.code}```\n")
    run([str(rustdoc) if rustdoc.exists() else "rustdoc", "--test", md.name, "--edition", edition,
         "-L", f"dependency={TARGET / 'release' / 'deps'}", *externs], scratch, block.id)


# --- data ------------------------------------------------------------------


def uncommented(text):
    return [line for line in text.splitlines() if not line.strip().startswith("#")]


def as_file(block, scratch):
    """Compares the block with the repository's file, or writes it."""
    if "file" not in block.marks:
        return
    path = ROOT / block.marks["file"]
    if path.is_file():
        assert uncommented(block.code) == uncommented(path.read_text()), \
            f"{block.id} differs from {block.marks['file']}"
    else:
        (scratch / block.marks["file"]).write_text(block.code)


def run_toml(block, scratch):
    sys.path.insert(0, str(ROOT / "tools" / "python"))
    from rtoc_campaign import load_config

    as_file(block, scratch)
    campaign = load_config(block.code, fmu_dir=TARGET / "fmu")
    assert len(campaign.plan) > 0


def run_json(block, scratch):
    json.loads(block.code)
    as_file(block, scratch)


def run_xml(block, scratch):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    archive = scratch / f"snippet_{block.line}.ssp"
    sources = re.findall(r'source="(resources/[^"]+\.fmu)"', block.code)
    assert sources, f"{block.id}: no component sources"
    with zipfile.ZipFile(archive, "w") as z:
        z.writestr("SystemStructure.ssd", block.code)
        for s in sources:
            z.write(TARGET / "fmu" / pathlib.Path(s).name, s)
    ssd = read_ssd(str(archive))  # validates against the SSP 1.0 schema
    assert {e.name for e in ssd.system.elements} == {"controller", "plant"}
    result = simulate_ssp(str(archive), stop_time=5.0, step_size=1e-3,
                          input={"target_position": lambda t: 1.0})
    assert abs(result["plant.position"][-1] - 1.0) <= 1e-3  # position_tolerance's start value
    assert abs(result["plant.velocity"][-1]) <= 1e-3


def run_table(block, scratch):
    if "after" in block.marks:
        ensure_ran(ref(block, "after")[0], scratch)
    path = scratch / block.marks["table"]
    assert path.is_file(), f"{block.id}: {block.marks['table']} not written"
    made = set(normalised(path.read_text()))
    missing = [row for row in normalised(block.code) if row not in made]
    assert not missing, f"{block.id}: rows not in {block.marks['table']}:\n" + "\n".join(missing)


RUNNERS = {"python": run_python, "sh": run_sh, "rust": run_rust, "toml": run_toml,
           "json": run_json, "xml": run_xml, "table": run_table, "text": lambda b, s: None}


# --- the tests -------------------------------------------------------------


def test_every_block_is_run_checked_or_skipped_with_a_reason():
    assert len(NAMED) == len([b for b in BLOCKS if "name" in b.marks]), "a name used twice"
    for b in BLOCKS:
        if "skip" in b.marks:
            assert isinstance(b.marks["skip"], str) and b.marks["skip"].strip(), \
                f"{b.id}: `skip` needs a reason"
        elif b.lang not in RUNS_AS_IS | {"text", "table"}:
            pytest.fail(f"{b.id}: no way to run a {b.lang or 'plain'} block: mark it skip=\"why\"")
        for key in ("after", "into", "output"):
            if isinstance(b.marks.get(key), str) and b.marks[key] != "inline":
                ref(b, key)
        assert ("into" in b.marks) == ("fragment" in b.marks) == ("before" in b.marks), \
            f"{b.id}: a fragment needs into= and before="
        assert "lines" not in b.marks or "why" in b.marks, f"{b.id}: `lines` needs a `why`"


@pytest.mark.parametrize("block", TESTED, ids=lambda b: f"{b.id}-{b.lang}")
def test_snippet(block, scratch):
    if "skip" in block.marks:
        pytest.skip(block.marks["skip"])
    ensure_ran(block, scratch)


INLINE = re.compile(r"`((?:fmpy|rtoc_campaign)(?:\.\w+)+|simulate_fmu)(\([^`]*\))?`")


def inline_references():
    """`fmpy.x.y`, `rtoc_campaign.f(...)` and `simulate_fmu("...")` written in
    the text (outside code blocks)."""
    found = []
    for doc in DOCS:
        text, inside = [], False
        for line in (ROOT / doc).read_text().splitlines():
            if FENCE.match(line):
                inside = not inside
            elif not inside:
                text.append(line)
        found += [(doc, name, args) for name, args in INLINE.findall("\n".join(text))]
    return found


@pytest.mark.parametrize("doc, name, args", inline_references(),
                         ids=[f"{d}-{n}" for d, n, _ in inline_references()])
def test_inline_names_exist_and_literal_calls_run(doc, name, args, scratch):
    """A name the text gives exists (`fmpy.validation.validate_fmu`, not
    `fmpy.validate_fmu`); a call with literal arguments runs as written."""
    dotted = name if "." in name else f"fmpy.{name}"  # bare simulate_fmu is fmpy's
    call = ""
    if args:
        try:
            ast.literal_eval(f"({args[1:-1]},)")
            call = f"print(repr(obj{args})[:200])"
        except (ValueError, SyntaxError):
            pass  # placeholders (FILE, OUT): the name only
    head, *rest = dotted.split(".")
    script = (f"import importlib\nobj = importlib.import_module({head!r})\npath = {head!r}\n"
              f"for part in {rest!r}:\n"
              "    path += '.' + part\n"
              "    if not hasattr(obj, part):\n"
              "        importlib.import_module(path)\n"
              "    obj = getattr(obj, part)\n"
              f"{call}\n")
    run([sys.executable, "-c", script], scratch, f"{doc}: `{name}{args}`")
