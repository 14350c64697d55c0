"""One version for every artifact: the cargo workspace's (Cargo.toml, [workspace.package]) is the
one every crate, every model description (`version` and `generationTool`), every SSP, the weights
files the project writes and ships, the native runner, the Python package and the CHANGELOG's
newest entry carry (the wheel's is checked in test_wheel.py)."""

import json
import re
import subprocess
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import pendubot_adhdp
from conftest import DIST, ROOT

with open(ROOT / "Cargo.toml", "rb") as f:
    VERSION = tomllib.load(f)["workspace"]["package"]["version"]
WRITER = f"pendubot-adhdp {VERSION}"


def test_every_crate_takes_the_workspace_version():
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--no-deps", "--format-version", "1", "--offline"],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )
    assert {p["name"]: p["version"] for p in meta["packages"]} == {p["name"]: VERSION for p in meta["packages"]}


def model_description_versions(archive):
    root = ET.fromstring(archive.read("modelDescription.xml"))
    return root.get("version"), root.get("generationTool")


def test_every_fmu_and_ssp_carries_the_version():
    fmus = sorted(DIST.glob("*.fmu"))
    assert len(fmus) == 10, fmus
    for path in fmus:
        with zipfile.ZipFile(path) as z:
            version, tool = model_description_versions(z)
            assert version == VERSION, (path.name, version)
            assert tool.endswith(f" {VERSION}"), (path.name, tool)
            for name in z.namelist():
                if re.fullmatch(r"resources/pretrained-\w+\.json", name):
                    assert json.loads(z.read(name))["writer"] == WRITER, (path.name, name)
    for path in sorted(DIST.glob("*.ssp")):
        with zipfile.ZipFile(path) as z:
            tool = ET.fromstring(z.read("SystemStructure.ssd")).get("generationTool")
            assert tool.endswith(f" {VERSION}"), (path.name, tool)
            for name in (n for n in z.namelist() if n.endswith(".fmu")):
                with zipfile.ZipFile(z.open(name)) as inner:
                    assert model_description_versions(inner)[0] == VERSION, (path.name, name)
    for md in sorted((ROOT / "modelDescription").rglob("*.xml")):
        root = ET.parse(md).getroot()
        assert root.get("version") == VERSION and root.get("generationTool").endswith(f" {VERSION}"), md


def test_weights_files_name_their_writer(tmp_path):
    for shipped in sorted((ROOT / "controller-fmu" / "resources").glob("pretrained-*.json")):
        assert json.loads(shipped.read_text())["writer"] == WRITER, shipped.name
    runner = ROOT / "target" / "release" / "adhdp-run"
    out = tmp_path / "exact.json"
    subprocess.run([runner, "exact-lqr", "--set", "algorithm=model_lqr", "--out", out], check=True, capture_output=True)
    assert json.loads(out.read_text())["writer"] == WRITER
    assert subprocess.run([runner, "--version"], check=True, capture_output=True, text=True).stdout.split() == [
        "adhdp-run",
        VERSION,
    ]


def test_the_package_and_the_changelog_name_the_version():
    assert pendubot_adhdp.__version__ == VERSION
    newest = re.search(r"^## \[([^\]]+)\]", (ROOT / "CHANGELOG.md").read_text(), re.M).group(1)
    assert newest == VERSION
