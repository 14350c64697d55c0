"""Every command shown in README.md and docs/*.md runs, and every link between the pages resolves.

Each shell or Python block of the pages is preceded by a marker line:

    <!-- run -->                              the block runs as shown
    <!-- run: COMMAND -->                     a shortened variant (one shell line) runs instead,
                                              where the block would take minutes: it runs every
                                              program the block runs, with fewer runs or trials
    <!-- run (requires TOOL)[: COMMAND] -->   as above where TOOL is on PATH (or is a file); skipped,
                                              and reported as skipped, elsewhere; a Python block
                                              whose TOOL is a Python runs in that Python
    *Not run by the tests: REASON.*           a visible line: the block does not run, and the
                                              reader sees why

A block without one of them fails: a command a reader sees is one the tests run, or says that it is
not. Python blocks run in the project's .venv (which has the harness installed), shell blocks under
bash -euo pipefail, both from the repository's root, after scripts/build. The run prints how many
blocks run as shown, shortened, need a missing tool, or are not run."""

import re
import shutil
import subprocess
import sys

import pytest
from conftest import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
MARKER = re.compile(r"^<!-- run(?: \(requires (?P<tool>[^)]+)\))?(?:: (?P<command>.*))? -->$")
NOT_RUN = re.compile(r"^\*Not run by the tests: (?P<reason>.+)\*$")
FENCE = re.compile(r"^```(\w*)")


def blocks():
    """(page, line, language, marker match or None, text) of every fenced block."""
    found = []
    for page in PAGES:
        lines = page.read_text().split("\n")
        i = 0
        while i < len(lines):
            m = FENCE.match(lines[i])
            if not m:
                i += 1
                continue
            end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
            previous = next((lines[k] for k in range(i - 1, -1, -1) if lines[k].strip()), "")
            marker = MARKER.match(previous) or NOT_RUN.match(previous)
            found.append((page, i + 1, m.group(1), marker, "\n".join(lines[i + 1 : end])))
            i = end + 1
    return found


RUNNABLE = [b for b in blocks() if b[2] in ("sh", "bash", "python")]
TO_RUN = [b for b in RUNNABLE if b[3] is not None and b[3].re is MARKER]


def kind(marker):
    """How a block is treated: as shown, shortened, not run, or (without a marker) unmarked."""
    if marker is None:
        return "unmarked"
    if marker.re is NOT_RUN:
        return "not run"
    return "shortened" if marker.group("command") else "as shown"


def tally():
    """How many blocks of the pages are run as shown, shortened, need a tool this machine lacks,
    or are not run: the docs tests print it at the end of a run."""
    counts = {"as shown": 0, "shortened": 0, "not run": 0, "unmarked": 0, "skipped (tool missing)": 0}
    for _, _, _, marker, _ in RUNNABLE:
        counts[kind(marker)] += 1
        if marker is not None and marker.re is MARKER and marker.group("tool") and not available(marker.group("tool")):
            counts["skipped (tool missing)"] += 1
    return counts


def available(tool):
    return shutil.which(tool) is not None or (ROOT / tool).is_file()


def programs(text):
    """The programs a shell block runs: the first word of each command line."""
    found = []
    for line in text.split("\n"):
        line = line.split("#")[0].strip()
        if line:
            found.append(line.split()[0])
    return found


def test_every_shell_and_python_block_is_marked():
    unmarked = [f"{page.relative_to(ROOT)}:{line}" for page, line, _, marker, _ in RUNNABLE if marker is None]
    assert not unmarked, f"blocks without a <!-- run --> marker or a 'Not run by the tests' line: {unmarked}"
    assert len(RUNNABLE) >= 20, "the pages show their commands"
    assert len(TO_RUN) >= 0.7 * len(RUNNABLE), tally()


def test_a_shortened_variant_runs_the_programs_of_its_block():
    """A variant is the block's own commands made short, not a stand-in such as --help or bash -n."""
    stand_ins = []
    for page, line, language, marker, text in TO_RUN:
        command = marker.group("command")
        if command is None or language == "python":
            continue
        # The variant's words, with a program named through a variable (R=prog; $R ...) as itself.
        words = {w.split("=", 1)[-1] for w in re.split(r"[\s;&|()]+", command)}
        missing = [p for p in programs(text) if p not in words]
        if missing:
            stand_ins.append(f"{page.relative_to(ROOT)}:{line}: its variant does not run {missing}")
    assert not stand_ins, stand_ins


@pytest.mark.parametrize(
    "page, line, language, marker, text",
    TO_RUN,
    ids=[f"{b[0].relative_to(ROOT)}:{b[1]}" for b in TO_RUN],
)
def test_every_shown_command_runs(page, line, language, marker, text, tmp_path):
    tool, command = marker.group("tool"), marker.group("command")
    if tool and not available(tool):
        pytest.skip(f"{tool} is not installed here")
    if command is None and language == "python":
        script = tmp_path / "block.py"
        script.write_text(text + "\n")
        python = str(ROOT / tool) if tool and tool.endswith("/python") else sys.executable
        args = [python, str(script)]
    else:
        args = ["bash", "-euo", "pipefail", "-c", command if command is not None else text]
    done = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=600)
    where = f"{page.relative_to(ROOT)}:{line}"
    assert done.returncode == 0, f"{where} failed ({done.returncode}):\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(page):
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    return {slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.+)$", text, flags=re.M)}


LINK = re.compile(r"\]\(([^)\s]+)\)")


def test_links_between_the_pages_resolve():
    broken = []
    checked = 0
    for page in PAGES:
        text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
        for target in LINK.findall(text):
            if re.match(r"^[a-z]+:", target):
                continue  # a web address
            path, _, anchor = target.partition("#")
            resolved = (page.parent / path).resolve() if path else page
            checked += 1
            if not resolved.exists():
                broken.append(f"{page.relative_to(ROOT)}: {target} (no such file)")
            elif anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
                broken.append(f"{page.relative_to(ROOT)}: {target} (no such heading)")
    assert not broken, "\n".join(broken)
    assert checked >= 20


def test_the_readme_is_a_front_door():
    readme = (ROOT / "README.md").read_text()
    lines = readme.split("\n")
    assert len(lines) <= 200, f"README.md has {len(lines)} lines"
    first_screen = "\n".join(lines[:60])
    for needed in ("scripts/benchmark", "scripts/test", "Table I"):
        assert needed in readme
    for needed in ("scripts/benchmark", "scripts/test", "simulate_fmu", "Headline"):
        assert needed in first_screen, f"{needed} is not on the README's first screen"
    linked = set(LINK.findall(readme))
    pages = {f"docs/{p.name}" for p in PAGES if p.parent.name == "docs"}
    assert pages <= linked, f"pages the README's map leaves out: {sorted(pages - linked)}"


def paragraphs(page):
    """The prose paragraphs of a page (no code blocks, tables, headings or generated blocks)."""
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    text = re.sub(r"<!-- (\w[\w-]*):begin.*?<!-- \1:end -->", "", text, flags=re.S)
    found = []
    for block in re.split(r"\n\s*\n", text):
        lines = [ln for ln in block.split("\n") if ln.strip() and not ln.lstrip().startswith(("|", "#", "<!--", "!["))]
        prose = " ".join(" ".join(lines).split())
        if len(prose) >= 160:
            found.append(prose)
    return found


def test_no_page_repeats_another():
    seen, repeated = {}, []
    for page in PAGES:
        for p in paragraphs(page):
            if p in seen and seen[p] != page:
                repeated.append(f"{seen[p].relative_to(ROOT)} and {page.relative_to(ROOT)}: {p[:80]}…")
            seen.setdefault(p, page)
    assert not repeated, "\n".join(repeated)
    assert len(seen) > 100


RATE = re.compile(r"\d+ % \[\d+, \d+\]")


def readme_table(heading_cell):
    """The rows (cells) of the README table whose header row starts with `heading_cell`."""
    lines = (ROOT / "README.md").read_text().split("\n")
    start = next(i for i, ln in enumerate(lines) if ln.startswith(f"| {heading_cell}"))
    rows = []
    for ln in lines[start + 2 :]:
        if not ln.startswith("|"):
            break
        rows.append([c.strip() for c in ln.strip("|").split("|")])
    return rows


def test_the_readme_figures_are_the_generated_ones():
    """README's results tables quote the measured output of `scripts/benchmark` in
    docs/benchmark.md and the learners block of docs/REPRODUCTION.md (`scripts/learners --doc`): a
    figure typed by hand, or left stale by a new run, fails here."""
    measured = {}
    for line in (ROOT / "docs" / "benchmark.md").read_text().split("\n"):
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("| ADHDP") and len(cells) == 6 and cells[0] in ("ADHDP", "ADHDP(λ)"):
            measured.setdefault(cells[0], cells)  # the first table: Table I under the defaults
    table1 = readme_table("algorithm")
    for name, key in (("ADHDP", "ADHDP"), ("ADHDP(λ = 0.85)", "ADHDP(λ)")):
        rate, ci, trials = measured[key][1], measured[key][2], measured[key][3]
        lo, hi = re.findall(r"\d+", ci)
        row = next(r for r in table1 if r[0] == name)
        assert row[1] == f"{rate.split(' (')[0]} [{lo}, {hi}]", (row, measured[key])
        assert row[2] == trials, (row, measured[key])
    study = (ROOT / "docs" / "REPRODUCTION.md").read_text()
    block = study[study.index("<!-- learners:begin") : study.index("<!-- learners:end")]
    generated = {r.split("|")[1].strip(): r for r in block.split("\n") if r.startswith("| ")}
    learners = readme_table("learner")
    assert len(learners) >= 4
    # README's short labels, and the start of the generated row each one quotes.
    quoted = {
        "ADHDP(λ = 0.85)": "ADHDP(λ = 0.85)",
        "HDP(λ = 0.85), with a model network": "HDP(λ = 0.85)",
        "`model_lqr`": "model_lqr",
        "cross-entropy method, through Gymnasium": "cross-entropy method",
        "DQN (stable-baselines3), through Gymnasium, 20 runs": "DQN",
    }
    for row in learners:
        prefix = quoted[row[0]]
        source = generated.get(prefix) or next(v for k, v in generated.items() if k.startswith(prefix))
        assert RATE.findall(" ".join(row[1:])) == RATE.findall(source), (row, source)
