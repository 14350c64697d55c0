"""The release's merge (scripts/release-merge, fmu-pack merge) on this machine's build and two
stand-ins for the Windows and macOS builds: dist/ with its libraries moved to those platforms'
folders and names (bytes marked, so that each platform's library is told apart). The merged FMUs
hold the three platforms' libraries under FMI 2.0's and FMI 3.0's folder names, the same model
description and resources, still validate and simulate in fmpy as this platform's FMU does, and
the merged SSPs hold the merged FMUs."""

import shutil
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from conftest import DIST, ROOT
from fmpy.validation import validate_fmu

# This machine's folder and suffix per standard, and the stand-ins' (folder, suffix, mark).
HERE = {"2.0": ("linux64", ".so"), "3.0": ("x86_64-linux", ".so")}
OTHERS = {
    "windows": {"2.0": ("win64", ".dll"), "3.0": ("x86_64-windows", ".dll")},
    "macos": {"2.0": ("darwin64", ".dylib"), "3.0": ("aarch64-darwin", ".dylib")},
}


def fmi_version(z):
    return "3.0" if b'fmiVersion="3.0"' in z.read("modelDescription.xml") else "2.0"


def stand_in(dist, out, platform):
    """dist/'s FMUs with the libraries as `platform`'s build would place them."""
    out.mkdir()
    for fmu in sorted(dist.glob("*.fmu")):
        with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out / fmu.name, "w", zipfile.ZIP_DEFLATED) as dst:
            version = fmi_version(src)
            folder, suffix = HERE[version]
            new_folder, new_suffix = OTHERS[platform][version]
            for info in src.infolist():
                data = src.read(info)
                if info.filename.startswith(f"binaries/{folder}/"):
                    stem = info.filename.rsplit("/", 1)[1].removesuffix(suffix)
                    dst.writestr(f"binaries/{new_folder}/{stem}{new_suffix}", platform.encode() + data)
                else:
                    dst.writestr(info, data)
    return out


@pytest.fixture(scope="module")
def release(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("release")
    linux = tmp / "linux"
    shutil.copytree(DIST, linux, ignore=shutil.ignore_patterns("wheels"))
    dists = [linux] + [stand_in(DIST, tmp / p, p) for p in OTHERS]
    out = tmp / "out"
    proc = subprocess.run([ROOT / "scripts" / "release-merge", out, *dists], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out, tmp


def test_merged_fmus_hold_every_platform(release):
    out, _ = release
    fmus = sorted(DIST.glob("*.fmu"))
    assert sorted(p.name for p in out.glob("*.fmu")) == [p.name for p in fmus]
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as mine, zipfile.ZipFile(out / fmu.name) as merged:
            version = fmi_version(mine)
            folder, suffix = HERE[version]
            binaries = sorted(n for n in merged.namelist() if n.startswith("binaries/"))
            ours = [n for n in mine.namelist() if n.startswith("binaries/")]
            assert len(ours) == 1, ours
            stem = ours[0].rsplit("/", 1)[1].removesuffix(suffix)
            want = [f"binaries/{folder}/{stem}{suffix}"]
            want += [f"binaries/{o[version][0]}/{stem}{o[version][1]}" for o in OTHERS.values()]
            assert binaries == sorted(want), fmu.name
            assert merged.read(ours[0]) == mine.read(ours[0])
            for platform, o in OTHERS.items():
                assert merged.read(f"binaries/{o[version][0]}/{stem}{o[version][1]}") == platform.encode() + mine.read(
                    ours[0]
                )
            rest = [n for n in mine.namelist() if not n.startswith("binaries/")]
            assert [n for n in merged.namelist() if not n.startswith("binaries/")] == rest
            assert all(merged.read(n) == mine.read(n) for n in rest)
        assert validate_fmu(str(out / fmu.name)) == [], fmu.name


def test_the_merged_plant_simulates_as_this_platforms(release):
    out, _ = release
    for name in ("Pendubot.fmu", "Pendubot-fmi3.fmu"):
        a = fmpy.simulate_fmu(str(DIST / name), stop_time=0.5, output_interval=0.01)
        b = fmpy.simulate_fmu(str(out / name), stop_time=0.5, output_interval=0.01)
        assert np.array_equal(a["q1"], b["q1"]) and np.array_equal(a["q2"], b["q2"])


def test_merged_ssps_hold_the_merged_fmus(release):
    out, _ = release
    ssps = sorted(DIST.glob("*.ssp"))
    assert sorted(p.name for p in out.glob("*.ssp")) == [p.name for p in ssps]
    for ssp in ssps:
        with zipfile.ZipFile(out / ssp.name) as merged, zipfile.ZipFile(ssp) as mine:
            held = [n for n in merged.namelist() if n.endswith(".fmu")]
            assert held == [n for n in mine.namelist() if n.endswith(".fmu")] and len(held) == 2
            for n in held:
                assert merged.read(n) == (out / n.rsplit("/", 1)[1]).read_bytes(), (ssp.name, n)
            assert merged.read("SystemStructure.ssd") == mine.read("SystemStructure.ssd")


def test_a_platform_that_misses_an_fmu_or_disagrees_is_refused(release):
    _, tmp = release
    short = tmp / "short"
    shutil.copytree(tmp / "windows", short)
    (short / "CartPole.fmu").unlink()
    proc = subprocess.run([ROOT / "scripts" / "release-merge", tmp / "o1", tmp / "linux", short], capture_output=True)
    assert proc.returncode != 0 and b"holds" in proc.stderr
    twice = subprocess.run(
        [
            ROOT / "target" / "release" / "fmu-pack",
            "merge",
            tmp / "o2.fmu",
            DIST / "Pendubot.fmu",
            DIST / "Pendubot.fmu",
        ],
        capture_output=True,
        text=True,
    )
    assert twice.returncode == 1 and "binaries/linux64 is in both" in twice.stderr
    other = subprocess.run(
        [
            ROOT / "target" / "release" / "fmu-pack",
            "merge",
            tmp / "o3.fmu",
            DIST / "Pendubot.fmu",
            tmp / "macos" / "CartPole.fmu",
        ],
        capture_output=True,
        text=True,
    )
    assert other.returncode == 1 and "modelDescription.xml differs between" in other.stderr


def test_publishing_uploads_the_merged_release(release):
    out, _ = release
    listed = subprocess.run(
        [ROOT / "scripts" / "release-publish", "--dry-run", "v0", out], check=True, capture_output=True, text=True
    ).stdout.split()
    want = sorted(str(p) for p in [*out.glob("*.fmu"), *out.glob("*.ssp"), *out.glob("wheels/*.whl")])
    assert sorted(listed) == want and len(want) >= 13
