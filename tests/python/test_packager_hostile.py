"""The packager against files and FMUs a careless or hostile user gives it: every FMU it writes
loads in fmpy's validation and in libxml2, both standards; values reach the FMU as written; what
no FMU can carry is refused by field with nothing written; and any edit of a packaged FMU's
interface.toml that changes behaviour is refused at instantiation, by a message that says so."""

import subprocess
import zipfile

import pytest
from conftest import DIST, ROOT, RUNNER, packaged_fmu_problems
from fmpy import read_model_description
from pendubot_adhdp.handle import Fmu, FmuError

PENDUBOT = (ROOT / "interfaces" / "pendubot.toml").read_text()

# Interface files at the edges of what is accepted: XML's own characters and text beyond ASCII
# in descriptions, names of the longest length taken, the largest Int32 values, a failure box.
EDGES = {
    "Quoted": PENDUBOT.replace(
        'description = "Torque on joint 1"',
        "description = '''Torque <on> \"joint\" 1 & 'so on', 扭矩 ≤ 0.5 N·m'''",
    ).replace('unit = "N.m"', 'unit = "N·m <peak>"'),
    "L" * 64: PENDUBOT.replace('name = "q1"', f'name = "{"q" * 64}"'),
    "Extremes": PENDUBOT.replace("seed = 0", "seed = 2147483647\nlqr_every = 2147483647")
    .replace("sample_period = 0.01", "sample_period = 1e-6")
    .replace("min = -0.5\nmax = 0.5", "min = -1e6\nmax = 1e6"),
    "Boxed": PENDUBOT.replace('source = "reward"\ninput = "r"', 'source = "box"'),
}


def package(interface, out, *extra):
    return subprocess.run(
        [RUNNER, "package", interface, "--from", DIST, "--out", out, *extra], capture_output=True, text=True
    )


@pytest.fixture(scope="module")
def packaged(tmp_path_factory):
    """Every FMU packaged from the shipped interfaces, the test plants' and the edge files above."""
    out = tmp_path_factory.mktemp("hostile-packaged")
    files = sorted((ROOT / "interfaces").glob("*.toml")) + sorted((ROOT / "tests/python/plants").glob("*.toml"))
    for name, text in EDGES.items():
        path = out / f"{name[:16]}.toml"
        path.write_text(text.replace('name = "Pendubot"', f'name = "{name}"', 1))
        files.append(path)
    fmus = []
    for file in files:
        done = package(file, out)
        assert done.returncode == 0, f"{file}: {done.stderr}"
        fmus += [line.removeprefix("wrote ") for line in done.stdout.splitlines()]
    assert len(fmus) == 2 * len(files)
    return fmus


def test_every_packaged_fmu_passes_fmpys_validation_and_libxml2(packaged):
    for path in packaged:
        assert packaged_fmu_problems(path) == [], path


def test_values_reach_the_fmu_as_written(packaged):
    md = read_model_description(next(p for p in packaged if p.endswith("/QuotedController.fmu")))
    tau = next(v for v in md.modelVariables if v.name == "tau")
    assert tau.description.startswith("Torque <on> \"joint\" 1 & 'so on', 扭矩 ≤ 0.5 N·m (bang-bang"), tau.description
    assert tau.unit == "N·m <peak>"
    path = next(p for p in packaged if p.endswith("/ExtremesController.fmu"))
    md = read_model_description(path)
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["seed"].start == "2147483647" and by_name["lqr_every"].start == "2147483647"
    assert float(md.defaultExperiment.stepSize) == 1e-6
    with Fmu(path) as fmu:
        inst = fmu.instance("extremes")
        try:
            assert inst.get("seed") == 2147483647 and inst.get("lqr_every") == 2147483647
        finally:
            inst.close()


@pytest.mark.parametrize(
    "edit, message",
    [
        (('name = "q1"', 'name = "time"'), "states[0]: name 'time' is FMI 3.0's independent variable"),
        (('name = "tau"', 'name = "time"'), "actuators[0]: name 'time'"),
        (('input = "r"', 'input = "time"'), "failure.input: name 'time'"),
        (("Torque on joint 1", "Torque\\u0001"), "actuators[0] (tau).description holds U+0001"),
        (("Torque on joint 1", "Torque\\uFFFE"), "holds U+FFFE"),
        (("Torque on joint 1", "Torque\\u0000"), "holds U+0000"),
        (("Torque on joint 1", "x" * 50_000_000), "an interface file has at most 1048576 bytes"),
        (("seed = 0", "seed = 2147483648"), "learner.options.seed: 2147483648 is beyond the range of the FMU's Int32"),
        (("seed = 0", "lqr_every = 4294967301"), "learner.options.lqr_every: 4294967301 is beyond the range"),
        (('source = "reward"\ninput = "r"', 'source = "box"\ninput = "r"'), "unknown field `input`"),
        (('source = "reward"\ninput = "r"', 'source = "box"\ncolour = 1'), "unknown field `colour`"),
        (("scale = 0.6981317007977318", "scale = 5e-324"), "states[0] (q1).scale = 5e-324 is outside 1e-6 … 1e6"),
        (("min = -0.5\nmax = 0.5", "min = -1e308\nmax = 1e308"), "the larger magnitude must be within 1e-6 … 1e6"),
        (("sample_period = 0.01", "sample_period = 1e-12"), "plant.sample_period = 1e-12 is outside"),
        (("sample_period = 0.01", "sample_period = 1e9"), "plant.sample_period = 1000000000 is outside"),
        (('name = "Pendubot"', f'name = "{"P" * 300}"'), "plant.name has 300 characters; at most 64"),
    ],
)
def test_what_no_fmu_can_carry_is_refused_by_field_and_nothing_is_written(tmp_path, edit, message):
    before, after = edit
    assert before in PENDUBOT
    interface = tmp_path / "hostile.toml"
    interface.write_text(PENDUBOT.replace(before, after, 1))
    out = tmp_path / "out"
    done = package(interface, out)
    assert done.returncode != 0
    assert message in done.stderr, done.stderr
    assert not out.exists(), list(out.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hostile.toml"]


def edited(source, target, change):
    """A copy of the packaged FMU `source` with its resources/interface.toml changed by `change`
    (text -> text, or None to delete it)."""
    with zipfile.ZipFile(source) as src, zipfile.ZipFile(target, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "resources/interface.toml":
                data = change(data.decode())
                if data is None:
                    continue
                data = data.encode()
            dst.writestr(item, data)
    return target


BOXED = PENDUBOT.replace('source = "reward"\ninput = "r"', 'source = "box"')


@pytest.mark.parametrize(
    "interface, before, after",
    [
        (PENDUBOT, "scale = 4.1887902047863905 # 240 deg/s", "scale = 4.2"),
        (BOXED, "failure_bound = 0.20943951023931956", "failure_bound = 0.3"),
        (PENDUBOT, "seed = 0", "seed = 1"),
        (PENDUBOT, "max = 0.5", "max = 0.6"),
        (PENDUBOT, 'kind = "bang_bang"', 'kind = "continuous"'),
        (PENDUBOT, "sample_period = 0.01", "sample_period = 0.02"),
        (PENDUBOT, "[learner.options]\nseed = 0", "[learner.options]\nseed = 0\nlqr_r = 2.0"),
    ],
)
@pytest.mark.parametrize("version", [2, 3])
def test_an_edit_of_the_packaged_interface_is_refused_at_instantiation(tmp_path, interface, before, after, version):
    assert before in interface
    file = tmp_path / "rig.toml"
    file.write_text(interface.replace('name = "Pendubot"', 'name = "Rig"', 1))
    assert package(file, tmp_path).returncode == 0
    source = tmp_path / ("RigController.fmu" if version == 2 else "RigController-fmi3.fmu")
    changed = edited(source, tmp_path / "Edited.fmu", lambda t: t.replace(before, after, 1))
    with Fmu(changed) as fmu, pytest.raises(FmuError, match="edited after packaging"):
        fmu.instance("controller", capture_log=True)
    # A comment is no behaviour: the same FMU with a comment added instantiates.
    with Fmu(edited(source, tmp_path / "Noted.fmu", lambda t: t + "\n# calibrated 2026-12-24\n")) as fmu:
        fmu.instance("controller", capture_log=True).close()


def test_a_packaged_fmu_without_its_interface_says_the_file_is_missing(tmp_path):
    file = tmp_path / "rig.toml"
    file.write_text(PENDUBOT.replace('name = "Pendubot"', 'name = "Rig"', 1))
    assert package(file, tmp_path).returncode == 0
    bare = edited(tmp_path / "RigController.fmu", tmp_path / "Bare.fmu", lambda t: None)
    with Fmu(bare) as fmu, pytest.raises(FmuError, match=r"resources/interface.toml is missing"):
        fmu.instance("controller", capture_log=True)
