"""The learners checked against independent implementations: one step of ADHDP, ADHDP(lambda) (every
trace kind, both critic rules, every way the trace meets the critic cycles) and HDP(lambda) against
NumPy (adhdp_reference.py) on random weights and states, to 1e-12; model_lqr's recursive least
squares against a batch weighted least-squares fit, and its design against scipy's
solve_discrete_are and python-control's dlqr for several Q and R, to 1e-9 relative.

The Rust side is `learner_step` (tests/src/bin/learner_step.rs): the learner's state before and
after its last step, in its serde form."""

import itertools
import json
import math

import adhdp_reference
import control
import numpy as np
import pytest
import scipy.linalg

TOLERANCE = 1e-12


def states(rng, n):
    """Plausible pendubot states: angles within the failure box, speeds of a few rad/s."""
    return [list(rng.uniform([-0.6, -3, -0.2, -4], [0.6, 3, 0.2, 4])) for _ in range(n)]


def assert_close(ours, theirs, where):
    if isinstance(theirs, dict):
        for key, value in theirs.items():
            assert_close(ours[key], value, f"{where}.{key}")
    elif isinstance(theirs, list):
        assert len(ours) == len(theirs), where
        for i, (a, b) in enumerate(zip(ours, theirs, strict=True)):
            assert_close(a, b, f"{where}[{i}]")
    elif theirs is None or isinstance(theirs, (bool, str)):
        assert ours == theirs, f"{where}: {ours} != {theirs}"
    else:
        assert abs(ours - theirs) <= TOLERANCE * (1 + abs(theirs)), f"{where}: Rust {theirs}, NumPy {ours}"


def leaves(tree, path=""):
    """The numbers of a JSON tree, by path."""
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from leaves(value, f"{path}.{key}")
    elif isinstance(tree, list):
        for i, value in enumerate(tree):
            yield from leaves(value, f"{path}[{i}]")
    elif isinstance(tree, (int, float)) and not isinstance(tree, bool):
        yield path, float(tree)


def perturbed(tree, rng, size):
    """`tree` with every weight and trace value moved by a relative `size` of random sign."""
    if isinstance(tree, dict):
        return {k: v if k in ("cfg", "progress", "rng") else perturbed(v, rng, size) for k, v in tree.items()}
    if isinstance(tree, list):
        return [perturbed(v, rng, size) for v in tree]
    if isinstance(tree, float):
        return tree * (1 + size * rng.choice([-1.0, 1.0]))
    return tree


PERTURBATION = 1e-10
# A step whose outputs move by more than this many times a relative perturbation of its inputs
# amplifies rounding too much for a comparison to 1e-12: it crosses a discontinuity of the bang-bang
# action or the stop rules.
MOST_AMPLIFICATION = 100.0
# A learner whose weights, trace or values exceed this has diverged (it rolls back only non-finite
# values); its tanh and sigmoid units sit within rounding of +-1, where no two implementations agree.
LARGEST_VALUE = 1e6


def amplification(before, x, r):
    """How much the reference's step amplifies a relative perturbation of its weights (infinite for
    a diverged learner)."""
    ((_, inner),) = before.items()
    if any(abs(v) > LARGEST_VALUE for _, v in leaves({k: v for k, v in inner.items() if k not in ("cfg", "rng")})):
        return np.inf
    base, base_report = adhdp_reference.step(before, x, r)
    moved, moved_report = adhdp_reference.step(perturbed(before, np.random.default_rng(0), PERTURBATION), x, r)
    if any(base_report[k] != moved_report[k] for k in ("critic_cycles", "actor_cycles", "tau")):
        return np.inf
    worst = 0.0
    for (_, a), (_, b) in zip(leaves([base, base_report]), leaves([moved, moved_report]), strict=True):
        worst = max(worst, abs(a - b) / (PERTURBATION * (1 + abs(a))))
    return worst


def check_step(run, options, steps):
    """Checks the last step against the reference; returns the Rust output, or None when the step
    is too ill-conditioned to compare at 1e-12 (see MOST_AMPLIFICATION)."""
    out = run(options, steps)
    x, r = steps[-1][:4], steps[-1][4]
    if amplification(out["before"], x, r) > MOST_AMPLIFICATION:
        return None
    ours, report = adhdp_reference.step(out["before"], x, r)
    ((variant, theirs),) = out["after"].items()
    mine = ours[variant]
    for part in ("actor", "critic", "model", "previous"):
        if part in theirs:
            assert_close(mine[part], theirs[part], f"{variant}.{part}")
    for key in ("lr_c", "lr_a", "trial", "trial_steps", "settled"):
        assert_close(mine["progress"][key], theirs["progress"][key], f"progress.{key}")
    for key, value in report.items():
        assert_close(value, out["report"][key], f"report.{key}")
    return out


ADHDP_CASES = list(
    itertools.product(
        ["accumulating", "replacing", "dutch"],
        ["through_current", "temporal_difference"],
        ["refresh", "frozen", "first_cycle_only"],
    )
)


def adhdp_draw(rng, combo, k):
    """The options and steps of the k-th drawn ADHDP(lambda) step of a parametrization: the other
    choices drawn at random (the k-th alternates a failure)."""
    trace_kind, critic_rule, trace_cycles = combo
    options = {
        "trace_kind": trace_kind,
        "critic_rule": critic_rule,
        "trace_cycles": trace_cycles,
        "lambda": [0.85, 0.0, 0.5, 0.95][k % 4],
        "gamma": float(rng.choice([0.85, 0.95])),
        "failure_value": str(rng.choice(["critic", "zero"])),
        "gamma_in_critic_gradient": bool(rng.integers(2)),
        "stop_rule": str(rng.choice(["half_square", "absolute"])),
        "activation": str(rng.choice(["bipolar_sigmoid", "tanh"])),
        "critic_action": str(rng.choice(["continuous", "applied"])),
        "actor_rule": str(rng.choice(["gradient", "compare"])),
        "biases": bool(rng.integers(2)),
        "n_hidden": int(rng.integers(1, 17)),
        "critic_renorm": float(rng.choice([0.0, 1.5])),
        "actor_renorm": float(rng.choice([0.0, 2.0])),
        "init_range": float(rng.uniform(0.3, 2.0)),
        "Nc": int(rng.integers(1, 60)),
        "Na": int(rng.integers(1, 120)),
        "lr_every": int(rng.integers(0, 4)),
        "forward_view": bool(rng.integers(2)),
        "Uc": float(rng.choice([0.0, -0.4, 0.3])),
        "Tc": float(rng.choice([0.05, 0.002])),
        "Ta": float(rng.choice([0.005, 0.05])),
        "compare_margin": float(rng.choice([0.1, 0.6])),
        "seed": int(rng.integers(2**31)),
    }
    steps = [s + [0.0] for s in states(rng, int(rng.integers(2, 9)))]
    if k % 2:
        steps[-1][4] = -1.0  # the step is a failure
    return options, steps


@pytest.mark.parametrize("trace_kind,critic_rule,trace_cycles", ADHDP_CASES)
def test_adhdp_lambda_steps_as_the_numpy_reference(learner_step, trace_kind, critic_rule, trace_cycles):
    combo = (trace_kind, critic_rule, trace_cycles)
    rng = np.random.default_rng(1000 + ADHDP_CASES.index(combo))
    checked = 0
    for k in range(16):
        checked += check_step(learner_step, *adhdp_draw(rng, combo, k)) is not None
        if checked == 4:
            break
    assert checked == 4, f"only {checked} of {k + 1} drawn steps were well-conditioned"


HDP_CASES = list(
    itertools.product(
        ["surrogate", "applied"],
        ["increment", "next_state"],
        ["through_current", "temporal_difference"],
        ["accumulating", "replacing", "dutch"],
    )
)


def hdp_draw(rng, combo, k):
    """As adhdp_draw, for HDP(lambda) (every third a failure)."""
    model_action, model_target, critic_rule, trace_kind = combo
    options = {
        "algorithm": "hdp",
        "model_action": model_action,
        "model_target": model_target,
        "critic_rule": critic_rule,
        "trace_kind": trace_kind,
        "trace_cycles": str(rng.choice(["refresh", "frozen", "first_cycle_only"])),
        "lambda": float(rng.choice([0.0, 0.85])),
        "failure_value": str(rng.choice(["critic", "zero"])),
        "stop_rule": str(rng.choice(["half_square", "absolute"])),
        "activation": str(rng.choice(["bipolar_sigmoid", "tanh"])),
        "biases": bool(rng.integers(2)),
        "n_hidden": int(rng.integers(1, 17)),
        "critic_renorm": float(rng.choice([0.0, 1.5])),
        "Nc": int(rng.integers(1, 60)),
        "Na": int(rng.integers(1, 120)),
        "Nm": int(rng.integers(1, 20)),
        "Tm": float(rng.choice([1e-6, 1e-3, 0.02])),
        "forward_view": bool(rng.integers(2)),
        "lm": float(rng.choice([0.1, 0.2])),
        "Uc": float(rng.choice([0.0, -0.4, 0.3])),
        "Tc": float(rng.choice([0.05, 0.002])),
        "Ta": float(rng.choice([0.005, 0.05])),
        "seed": int(rng.integers(2**31)),
    }
    steps = [s + [0.0] for s in states(rng, int(rng.integers(2, 9)))]
    if k % 3 == 2:
        steps[-1][4] = -1.0
    return options, steps


@pytest.mark.parametrize("model_action,model_target,critic_rule,trace_kind", HDP_CASES)
def test_hdp_lambda_steps_as_the_numpy_reference(learner_step, model_action, model_target, critic_rule, trace_kind):
    combo = (model_action, model_target, critic_rule, trace_kind)
    rng = np.random.default_rng(2000 + HDP_CASES.index(combo))
    checked = 0
    for k in range(12):
        out = check_step(learner_step, *hdp_draw(rng, combo, k))
        if out is not None:
            assert out["report"]["e_m"] > 0, "the model was trained on the step's transition"
            checked += 1
        if checked == 3:
            break
    assert checked == 3, f"only {checked} of {k + 1} drawn steps were well-conditioned"


def test_the_reference_follows_the_rust_learner_over_many_steps(learner_step):
    """Not one step only: every step of a run of 40, each from the Rust state before it."""
    rng = np.random.default_rng(7)
    options = {"critic_rule": "temporal_difference", "trace_kind": "dutch", "biases": True, "lr_every": 3}
    steps = [s + [0.0] for s in states(rng, 40)]
    steps[25][4] = -1.0
    checked = sum(check_step(learner_step, options, steps[:n]) is not None for n in range(2, len(steps) + 1))
    assert checked >= 35, f"{checked} of 39 steps well-conditioned"


# --- model_lqr ---------------------------------------------------------------------------------


def lqr_design(run, options, steps):
    """model_lqr's design after `steps` (random states, not a plant it drives), and the torques it
    applied after each state: a step's torque is the report of the run that ends there."""
    options = {"algorithm": "model_lqr", "lqr_min_transitions": len(steps) - 1, **options}
    taus = [run(options, steps[:k])["report"]["tau"] for k in range(1, len(steps))]
    out = run(options, steps)
    design = out["after"]["ModelLqr"]["design"]
    assert design is not None, out["report"]
    return design, np.array(taus)


def from_nalgebra(stored):
    """A matrix from nalgebra's serde form of a dynamic matrix: [column-major entries, rows, columns]
    (columns null for a vector)."""
    data, rows, cols = stored
    return np.array(data, dtype=float).reshape(cols or 1, rows).T


def to_nalgebra(m):
    """A matrix in nalgebra's serde form of a dynamic matrix."""
    m = np.asarray(m, dtype=float)
    return [list(m.T.reshape(-1)), m.shape[0], m.shape[1]]


@pytest.mark.parametrize("forgetting", [1.0, 0.97])
def test_model_lqr_least_squares_equal_a_batch_fit(learner_step, forgetting):
    rng = np.random.default_rng(11)
    steps = [s + [0.0] for s in states(rng, 25)]
    # No gain update before the last step's: the torques stay the exploration rule's.
    design, taus = lqr_design(learner_step, {"lqr_every": 1000, "rls_forgetting": forgetting}, steps)
    x = np.array([s[:4] for s in steps])
    phi = np.column_stack([x[:-1], taus])
    # A transition k steps old weighs forgetting^k: the weighted least squares of x(t+1) on phi(t).
    w = np.sqrt(forgetting ** np.arange(len(phi) - 1, -1, -1))
    theta, *_ = np.linalg.lstsq(phi * w[:, None], x[1:] * w[:, None], rcond=None)
    for ours, batch, what in [
        (from_nalgebra(design["a"]), theta[:4].T, "A"),
        (from_nalgebra(design["b"])[:, 0], theta[4], "b"),
    ]:
        error = np.abs(ours - batch).max() / np.abs(batch).max()
        assert error < 1e-9, f"{what}: relative error {error:.2e} against the batch fit"


@pytest.mark.parametrize(
    "q,r",
    [
        ([1.0, 1.0, 1.0, 1.0], 1.0),
        ([10.0, 0.1, 5.0, 0.5], 0.3),
        ([1.0, 0.0, 2.0, 0.0], 20.0),
        ([0.5, 2.0, 0.5, 2.0], 0.02),
    ],
)
def test_model_lqr_design_equals_scipy_and_python_control(learner_step, q, r):
    rng = np.random.default_rng(int(100 * r) + 3)
    names = ["lqr_q1", "lqr_dq1", "lqr_q2", "lqr_dq2"]
    options = {"algorithm": "model_lqr", "lqr_every": 1000, "lqr_r": r, "lqr_weights": dict(zip(names, q, strict=True))}
    steps = [s + [0.0] for s in states(rng, 41)]
    out = learner_step({**options, "lqr_min_transitions": 40}, steps)
    design = out["after"]["ModelLqr"]["design"]
    assert design is not None, out["report"]
    a, x, b, k = (from_nalgebra(design[key]) for key in ("a", "x", "b", "k"))
    qm, rm = np.diag(q), np.array([[r]])
    x_scipy = scipy.linalg.solve_discrete_are(a, b, qm, rm)
    k_scipy = np.linalg.solve(rm + b.T @ x_scipy @ b, b.T @ x_scipy @ a)
    k_control, x_control, _ = control.dlqr(a, b, qm, rm)
    for ours, theirs, what in [
        (x, x_scipy, "X vs scipy"),
        (k, k_scipy, "K vs scipy"),
        (x, x_control, "X vs python-control"),
        (k, k_control, "K vs python-control"),
    ]:
        error = np.abs(ours - theirs).max() / np.abs(theirs).max()
        assert error < 1e-9, f"{what}: relative error {error:.2e}"


def agree_to_rounding(ours, theirs, path="case"):
    """The same structure, the same integers, flags and strings, and reals equal to 1e-12 (relative
    above 1, absolute below): the references multiply through NumPy's BLAS, whose kernel (chosen
    per processor, and changed between OpenBLAS builds) sums in its own order, so that their
    answers agree with the learner's to rounding (Haswell's kernel of OpenBLAS 0.3.31: within 128
    ulps), not bit for bit on every machine."""
    if isinstance(ours, dict):
        assert isinstance(theirs, dict) and ours.keys() == theirs.keys(), f"{path}: {sorted(ours)} != {theirs}"
        for key in ours:
            agree_to_rounding(ours[key], theirs[key], f"{path}.{key}")
    elif isinstance(ours, list):
        assert isinstance(theirs, list) and len(ours) == len(theirs), f"{path}: lengths differ"
        for i, (a, b) in enumerate(zip(ours, theirs, strict=True)):
            agree_to_rounding(a, b, f"{path}[{i}]")
    elif isinstance(ours, float) or isinstance(theirs, float):
        assert type(ours) is type(theirs) and math.isclose(ours, theirs, rel_tol=1e-12, abs_tol=1e-12), (
            f"{path}: {ours!r} != {theirs!r}"
        )
    else:
        assert ours == theirs, f"{path}: {ours!r} != {theirs!r}"


def test_the_learner_crates_reference_steps_are_the_references_answers():
    """crates/learners/tests/data/reference_steps.json, which `cargo test -p learners` checks the
    learners against bit for bit, holds what the independent references compute from its states,
    to rounding (regenerate it with tests/python/make_reference_steps.py after a change of
    arithmetic)."""
    import make_reference_steps

    cases = json.loads(make_reference_steps.FIXTURE.read_text())["cases"]
    assert len(cases) >= 45
    for k, case in enumerate(cases):
        if "ModelLqr" in case["expected"]:
            expected, report = make_reference_steps.lqr_expected(case["before"], case["step"])
            recomputed = {"before": case["before"], "step": case["step"], "expected": {"ModelLqr": expected}}
            recomputed["report"] = report
        else:
            recomputed = make_reference_steps.network_case(case["before"], case["step"])
        agree_to_rounding(case, json.loads(json.dumps(recomputed)), f"case {k}")
