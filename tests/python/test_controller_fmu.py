"""ADHDPController.fmu through fmpy: validation, the coupled loop against the native runner,
persistence through the weights file and through serialized FMU state in a fresh process, and
refusal of corrupt weights files."""

import json
import subprocess
import sys
import zipfile

import pytest
from conftest import ROOT, RUNNER, fmu_file
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.params import choices


@pytest.fixture(scope="module")
def fmus():
    plant, ctrl = Fmu(fmu_file("Pendubot")), Fmu(fmu_file("ADHDPController"))
    yield plant, ctrl
    plant.close()
    ctrl.close()


def native_run(seed, *sets):
    args = [str(RUNNER), "run", "--seed", str(seed)] + [a for s in sets for a in ("--set", s)]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)


def test_validate_fmu_finds_no_problems():
    assert validate_fmu(fmu_file("ADHDPController")) == []


def test_packaged_model_description_is_the_checked_in_one():
    with zipfile.ZipFile(fmu_file("ADHDPController")) as z:
        packaged = z.read("modelDescription.xml").decode()
    assert packaged == (ROOT / "modelDescription" / "ADHDPController.xml").read_text()


ALGORITHMS = {"adhdp": 0, "hdp": 1, "model_lqr": 2}


def test_algorithm_codes_are_the_runners_names():
    ctrl = Fmu(fmu_file("ADHDPController"))
    assert choices(ctrl.vars["algorithm"]) == ALGORITHMS
    ctrl.close()


def test_every_choice_is_an_enumeration_with_the_runners_item_names():
    import re
    import subprocess

    ctrl = Fmu(fmu_file("ADHDPController"))
    enumerations = {v.name: v for v in ctrl.md.modelVariables if v.type == "Enumeration"}
    assert {"algorithm", "stop_rule", "trace_kind", "critic_rule", "lqr_explore"} <= set(enumerations)
    # No choice is left as an Integer with its codes in the description.
    for v in ctrl.md.modelVariables:
        assert not (v.type == "Integer" and re.search(r"\b0 = \w+", v.description or "")), v.name
    runner = ROOT / "target" / "release" / "adhdp-run"
    for name, v in enumerations.items():
        items = choices(v)
        assert list(items.values()) == list(range(len(items))), name
        assert v.declaredType.name and all(item.description for item in v.declaredType.items), name
        # The runner names the same items, in the same order, for the same option name.
        refused = subprocess.run(
            [str(runner), "options", "--set", f"{name}=no_such_item"], capture_output=True, text=True
        )
        listed = re.search(r"is not one of (.*)", refused.stderr)
        assert listed, (name, refused.stderr)
        assert listed.group(1).strip() == ", ".join(f"{code} = {item}" for item, code in items.items()), name
    ctrl.close()


@pytest.mark.parametrize("algorithm", ["hdp", "model_lqr"])
def test_every_algorithm_through_the_fmus_is_the_native_run(fmus, algorithm):
    plant, ctrl = fmus
    for seed in (0, 1, 2, 3):
        fmu_run = coupled_run(
            plant, ctrl, seed, ctrl_start={"algorithm": ALGORITHMS[algorithm]}, max_trials=5, success_steps=3000
        )
        native = native_run(seed, f"algorithm={algorithm}", "max_trials=5", "success_steps=3000")
        assert fmu_run["trial_lengths"] == native["trial_lengths"], f"{algorithm}, seed {seed}"


def test_model_lqr_learns_to_balance_and_shows_its_gain(fmus):
    plant, ctrl = fmus
    run = coupled_run(plant, ctrl, 4, ctrl_start={"algorithm": 2}, max_trials=10, keep_controller=True)
    inst = run["controller"]
    assert run["success"] and run["trials"] <= 3, run["trial_lengths"]
    gain = inst.slave.getReal([ctrl.vr(n) for n in ("gain_q1", "gain_dq1", "gain_q2", "gain_dq2")])
    assert all(k < 0 for k in gain), gain  # the LQR gain of the pendubot at upright has this sign pattern
    assert inst.get("designs") > 100 and inst.get("kept_gains") == 0
    assert 0 < inst.get("e_m") < 0.01, "the model predicts the next state"
    inst.close()


def test_weights_files_carry_the_algorithm_and_are_refused_by_another(fmus, tmp_path):
    plant, ctrl = fmus
    path = tmp_path / "model_lqr.json"
    coupled_run(plant, ctrl, 2, ctrl_start={"algorithm": 2, "weights_file": str(path)}, max_trials=3)
    saved = json.loads(path.read_text())
    assert saved["algorithm"] == "model_lqr" and saved["linear_model"]["design"]["k"]
    frozen = coupled_run(plant, ctrl, 9, {}, {"algorithm": 2, "weights_file": str(path), "learning": False}, 1)
    assert frozen["success"], "the saved model's LQR balances a fresh start"
    before = path.read_text()
    for other in ("adhdp", "hdp"):
        with pytest.raises(FMICallException):
            ctrl.instance("other", algorithm=ALGORITHMS[other], weights_file=str(path))
    assert path.read_text() == before, "a refused load does not touch the file"


def test_pretrained_weights_exist_only_where_training_succeeds(fmus):
    plant, ctrl = fmus
    with zipfile.ZipFile(fmu_file("ADHDPController")) as z:
        packed = {n for n in z.namelist() if n.startswith("resources/pretrained-")}
    assert packed == {"resources/pretrained-adhdp.json", "resources/pretrained-model_lqr.json"}
    with pytest.raises(FMICallException):
        ctrl.instance("no-hdp", algorithm=1, pretrained=True)
    held_out = range(2000, 2010)
    for learning in (False, True):
        ctrl_start = {"algorithm": 2, "pretrained": True, "learning": learning}
        runs = [coupled_run(plant, ctrl, s, {}, ctrl_start, max_trials=1, success_steps=6000) for s in held_out]
        assert sum(r["success"] for r in runs) >= 9, f"model_lqr pretrained, learning {learning}"


@pytest.mark.parametrize("lam", [0.0, 0.85])
def test_coupled_fmus_agree_with_the_native_runner(fmus, lam):
    plant, ctrl = fmus
    for seed in (0, 1, 2):
        fmu_run = coupled_run(plant, ctrl, seed, ctrl_start={"lambda": lam}, max_trials=6, success_steps=1500)
        native = native_run(seed, f"lambda={lam}", "max_trials=6", "success_steps=1500")
        assert fmu_run["trial_lengths"] == native["trial_lengths"], f"seed {seed}"
        assert fmu_run["success"] == native["success"]
        assert len(fmu_run["trial_lengths"]) >= 2


@pytest.mark.parametrize("lam", [0.0, 0.85])
def test_dependency_ordered_jacobi_master_plays_the_native_runs(fmus, lam):
    plant, ctrl = fmus
    for seed in (0, 1, 2, 3):
        runs = {
            m: coupled_run(plant, ctrl, seed, ctrl_start={"lambda": lam}, max_trials=8, success_steps=1500, master=m)[
                "trial_lengths"
            ]
            for m in ("gauss_seidel", "dependencies")
        }
        native = native_run(seed, f"lambda={lam}", "max_trials=8", "success_steps=1500")["trial_lengths"]
        assert runs["dependencies"] == runs["gauss_seidel"] == native, f"seed {seed}"


def test_a_master_blind_to_dependencies_delays_the_torque_and_changes_the_run(fmus):
    plant, ctrl = fmus
    jacobi = coupled_run(plant, ctrl, 0, max_trials=8, success_steps=1500, master="jacobi")["trial_lengths"]
    native = native_run(0, "max_trials=8", "success_steps=1500")["trial_lengths"]
    assert len(jacobi) == 8 and jacobi != native


def test_feedthrough_evaluates_once_per_point_and_reevaluates_on_new_inputs(fmus):
    """Reading twice changes nothing; inputs set again at the same point re-evaluate from the
    learner as it was there; fmi2DoStep after a read only advances time."""
    _, ctrl = fmus
    names = ("q1", "dq1", "q2", "dq2", "r")
    outs = [ctrl.vr(n) for n in ("u", "tau", "J", "e_c", "critic_cycles")]

    def play(points, reads):
        inst = ctrl.instance("feedthrough", seed=4)
        seen = []
        for xs in points:
            for x in xs:
                inst.slave.setReal([ctrl.vr(n) for n in names], list(x))
                if reads:
                    seen.append(tuple(inst.slave.getReal(outs[:4])) + tuple(inst.slave.getInteger(outs[4:])))
            if reads:
                assert tuple(inst.slave.getReal(outs[:4])) == seen[-1][:4], "a second read changed nothing"
            inst.step(0.01)
            seen.append(tuple(inst.slave.getReal(outs[:4])))
        inst.close()
        return seen

    a = (0.02, 0.1, -0.01, 0.3, 0.0)
    b = (-0.01, 0.2, 0.02, -0.1, 0.0)
    c = (0.03, -0.1, 0.0, 0.2, 0.0)
    plain = play([[a], [b], [c]], reads=False)
    read_first = play([[a], [b], [c]], reads=True)
    # Read before the step: the same outputs as the step computes, and the step adds nothing.
    assert [read_first[i][:4] for i in (0, 2, 4)] == plain == [read_first[i] for i in (1, 3, 5)]
    # Inputs set again at the second point: the outputs are those of the last inputs, trained once.
    iterated = play([[a], [c, b], [c]], reads=True)
    assert iterated[-1] == plain[-1] and iterated[2][:4] != iterated[3][:4]


def test_fmu_state_carries_the_evaluation_at_a_communication_point(fmus):
    """A state saved after an evaluation restores its outputs, and inputs set again after the
    restore re-evaluate from the learner as it was at that point, as in an instance that saw them
    first."""
    _, ctrl = fmus
    names = [ctrl.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")]
    outs = [ctrl.vr(n) for n in ("u", "J", "e_c")]
    first, a, b = [0.01, 0.0, -0.005, 0.0, 0.0], [0.02, 0.3, -0.01, 0.2, 0.0], [-0.02, -0.3, 0.015, -0.1, 0.0]

    def at_second_point(inst, x):
        inst.slave.setReal(names, x)
        return inst.slave.getReal(outs)

    def started():
        inst = ctrl.instance("state", seed=9)
        inst.slave.setReal(names, first)
        inst.step(0.01)
        return inst

    one = started()
    out_a = at_second_point(one, a)
    saved = one.slave.getFMUstate()
    out_b = at_second_point(one, b)
    other = started()
    assert at_second_point(other, b) == out_b, "re-evaluated from the learner at the point"
    one.slave.setFMUstate(saved)
    assert one.slave.getReal(outs) == out_a, "the restored outputs"
    assert at_second_point(one, b) == out_b
    one.slave.freeFMUstate(saved)
    one.close(terminate=False)
    other.close(terminate=False)


def test_the_pretrained_controller_balances_out_of_the_box_and_keeps_learning(fmus):
    """pretrained = true starts from the weights packed in resources/; frozen, they hold most
    held-out starts (plant seeds 2000-2199 were used by no candidate; scripts/pretrain measures
    all 200), and with learning on the controller trains on from them."""
    plant, ctrl = fmus
    held_out = range(2000, 2020)
    frozen = [
        coupled_run(plant, ctrl, s, {}, {"pretrained": True, "learning": False}, max_trials=1, success_steps=6000)[
            "success"
        ]
        for s in held_out
    ]
    assert sum(frozen) >= 16, f"{sum(frozen)}/20 held-out starts balanced for 60 s"
    fresh = [
        coupled_run(plant, ctrl, s, {}, {"learning": False}, max_trials=1, success_steps=6000)["success"]
        for s in held_out
    ]
    assert sum(fresh) <= 2, "random initial weights do not balance"
    # Learning on: from the packaged weights the controller trains where its errors are large, here
    # at a failure (near upright they already meet both stop rules); frozen, it never does.
    names = [ctrl.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")]
    cycles = []
    for learning in (True, False):
        inst = ctrl.instance("pretrained", pretrained=True, learning=learning)
        for x in ([0.01, 0.0, -0.005, 0.0, 0.0], [0.3, 2.0, 0.22, 3.0, -1.0]):
            inst.slave.setReal(names, x)
            inst.step(0.01)
        cycles.append(inst.slave.getInteger([ctrl.vr("critic_cycles")])[0])
        inst.close(terminate=False)
    assert cycles[0] > 0 and cycles[1] == 0, cycles


def test_pretrained_weights_for_another_network_shape_are_refused(fmus):
    _, ctrl = fmus
    with pytest.raises(FMICallException):
        ctrl.instance("no-resources", pretrained=True, n_hidden=5)


def test_options_reach_the_learner(fmus):
    plant, ctrl = fmus
    runs = [
        coupled_run(plant, ctrl, 3, ctrl_start=start, max_trials=4, success_steps=800)["trial_lengths"]
        for start in ({}, {"stop_rule": 1}, {"n_hidden": 4}, {"learning": False})
    ]
    assert len({tuple(r) for r in runs}) == 4, runs


def test_weights_file_round_trip_and_corruption(fmus, tmp_path):
    plant, ctrl = fmus
    path = tmp_path / "weights.json"
    run = coupled_run(plant, ctrl, 5, ctrl_start={"weights_file": str(path)}, max_trials=3, success_steps=10**6)
    assert run["trials"] == 3
    saved = json.loads(path.read_text())
    assert saved["format"] == "pendubot-adhdp weights" and saved["version"] == 2 and saved["trials"] == 3
    assert saved["algorithm"] == "adhdp" and saved["networks"]["n_hidden"] == 6
    # Loaded by a new instance.
    inst = ctrl.instance("reloaded", weights_file=str(path), seed=77)
    inst.close(terminate=False)
    # Corrupt files are refused at initialization with fmi2Error, never a silent fresh start.
    for bad in (
        '{"format": "pendubot-adhdp weights"',
        path.read_text().replace('"n_hidden": 6', '"n_hidden": 5'),
        "not json",
    ):
        broken = tmp_path / "broken.json"
        broken.write_text(bad)
        with pytest.raises(FMICallException):
            ctrl.instance("broken", weights_file=str(broken))
    assert json.loads(path.read_text()) == saved, "a refused load does not touch the good file"


RESTORE = r"""
import sys, json
from pendubot_adhdp.handle import Fmu
ctrl = Fmu(sys.argv[1])
inst = ctrl.instance("restored", algorithm=int(sys.argv[4]))
state = inst.slave.deSerializeFMUstate(open(sys.argv[2], "rb").read())
inst.slave.setFMUstate(state)
inst.time = inst.slave.getRealStatus(2)  # fmi2LastSuccessfulTime: the restored state's time
inputs = json.loads(open(sys.argv[3]).read())
out = []
for x in inputs:
    inst.slave.setReal([ctrl.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")], x)
    inst.step(0.01)
    values = inst.slave.getReal([ctrl.vr(n) for n in ("u", "J", "e_c", "e_m")])
    out.append([v.hex() for v in values] + [inst.get("trial")])
print(json.dumps(out))
"""


@pytest.mark.parametrize("algorithm", ["adhdp", "hdp", "model_lqr"])
def test_serialized_state_continues_bit_identically_in_a_fresh_process(fmus, tmp_path, algorithm):
    plant, ctrl = fmus
    start = {"algorithm": ALGORITHMS[algorithm]}
    run = coupled_run(plant, ctrl, 8, ctrl_start=start, max_trials=3, success_steps=2000, keep_controller=True)
    inst = run["controller"]
    state = inst.slave.getFMUstate()
    (tmp_path / "state.bin").write_bytes(bytes(inst.slave.serializeFMUstate(state)))
    # A fixed input sequence with a failure in it.
    inputs = [[0.01 * k % 0.1, -0.02, 0.005 * (k % 7), 0.1, -1.0 if k == 40 else 0.0] for k in range(120)]
    (tmp_path / "inputs.json").write_text(json.dumps(inputs))
    expected = []
    for x in inputs:
        inst.slave.setReal([ctrl.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")], x)
        inst.step(0.01)
        expected.append(
            [v.hex() for v in inst.slave.getReal([ctrl.vr(n) for n in ("u", "J", "e_c", "e_m")])] + [inst.get("trial")]
        )
    inst.close()
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            RESTORE,
            fmu_file("ADHDPController"),
            str(tmp_path / "state.bin"),
            str(tmp_path / "inputs.json"),
            str(ALGORITHMS[algorithm]),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(out.stdout) == expected


def test_learning_is_tunable_during_the_simulation(fmus):
    plant, ctrl = fmus
    inst = ctrl.instance("tunable", Tc=0.0, Ta=0.0)  # thresholds 0: every step trains
    vr_in = [ctrl.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")]
    inst.slave.setReal(vr_in, [0.01, 0.0, 0.0, 0.0, 0.0])
    inst.step(0.01)
    inst.step(0.01)
    assert inst.get("critic_cycles") > 0
    inst.set("learning", False)
    inst.step(0.01)
    assert (inst.get("critic_cycles"), inst.get("actor_cycles")) == (0, 0)
    with pytest.raises(FMICallException):
        inst.set("n_hidden", 3)  # fixed after initialization
    inst.close()


def test_table1_script_agrees_with_the_native_runner(tmp_path):
    """The main command's driver end to end on a few short runs: fmpy-coupled and native
    results agree run by run, and the files are written."""
    out = tmp_path / "results"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pendubot_adhdp.benchmark",
            "--runs",
            "2",
            "--max-trials",
            "4",
            "--success-steps",
            "1000",
            "--native",
            "--jobs",
            "2",
            "--out",
            str(out),
            "--set",
            "theta2=0.0106",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    doc = json.loads((out / "table1.json").read_text())
    assert doc["agreement"] == {"runs_compared": 4, "mismatches": []}
    assert doc["options"]["plant"] == {"theta2": 0.0106}
    assert "| ADHDP(λ) |" in proc.stdout and "24 %" in proc.stdout
    for name in (
        "table1.csv",
        "table1.md",
        "benchmark.json",
        "learning_curves.png",
        "fig3_angles.png",
        "trials_to_success.png",
    ):
        assert (out / name).stat().st_size > 0, name
