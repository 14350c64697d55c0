"""Writes crates/learners/tests/data/reference_steps.json: learner steps with their answers computed
independently — ADHDP(lambda) and HDP(lambda) by the NumPy implementation (adhdp_reference.py),
model_lqr's least squares by NumPy and its design by scipy's solve_discrete_are — so that the
learner crate's own tests (`cargo test -p learners`, and its mutants) check its arithmetic against them.
Each case is a learner state before a step (as learner_step lays it bare), the step, and the
reference's state and report after it. test_learner_reference.py checks that the file is what the
references compute from its states.

    .venv/bin/python tests/python/make_reference_steps.py      # after a change of arithmetic
"""

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import adhdp_reference  # noqa: E402
import conftest  # noqa: E402
import test_learner_reference as t  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "crates" / "learners" / "tests" / "data" / "reference_steps.json"
# Hidden layers of at most this many neurons keep the file small; every size is in the
# reference tests of test_learner_reference.py.
SMALLEST = 5


def network_case(before, step):
    after, report = adhdp_reference.step(before, step[:4], step[4])
    ((variant, inner),) = after.items()
    expected = {key: inner[key] for key in ("actor", "critic", "model") if key in inner}
    return {"before": before, "step": step, "expected": {variant: expected}, "report": report}


def lqr_expected(before, step):
    """model_lqr's step with a gain update due: the information sums, then the weighted least
    squares and the discrete LQR of the fitted model (scipy), and the torque of its gain."""
    import scipy.linalg

    inner = before["ModelLqr"]
    cfg = inner["cfg"]["model_lqr"]
    mu = cfg["rls_forgetting"]
    info = t.from_nalgebra(inner["info"])
    cross = t.from_nalgebra(inner["cross"])
    x0, tau0 = (t.from_nalgebra(v)[:, 0] for v in inner["previous"])
    phi = np.append(x0, tau0)
    info = mu * info + np.outer(phi, phi)
    cross = mu * cross + np.outer(phi, step[:4])
    theta = np.linalg.solve(info, cross)
    a, b = theta[:4].T, theta[4].reshape(4, 1)
    q = np.diag([cfg["lqr_weights"][k] for k in ("lqr_q1", "lqr_dq1", "lqr_q2", "lqr_dq2")])
    r = np.array([[cfg["lqr_r"]]])
    x = scipy.linalg.solve_discrete_are(a, b, q, r)
    k = np.linalg.solve(r + b.T @ x @ b, b.T @ x @ a)
    u = float(-(k @ np.array(step[:4]))[0]) / inner["cfg"]["tau_max"]
    tau = inner["cfg"]["tau_max"] if u > 0 else -inner["cfg"]["tau_max"]
    design = {"a": t.to_nalgebra(a), "b": t.to_nalgebra(b), "x": t.to_nalgebra(x), "k": t.to_nalgebra(k)}
    return {"info": t.to_nalgebra(info), "cross": t.to_nalgebra(cross), "design": design}, {"u": u, "tau": tau}


def main():
    run = conftest.learner_step_runner()
    cases = []
    for combo in t.ADHDP_CASES:
        rng = np.random.default_rng(5000 + t.ADHDP_CASES.index(combo))
        while True:
            options, steps = t.adhdp_draw(rng, combo, len(cases))
            options["n_hidden"] = min(options["n_hidden"], SMALLEST)
            out = run(options, steps)
            if t.amplification(out["before"], steps[-1][:4], steps[-1][4]) <= t.MOST_AMPLIFICATION:
                cases.append(network_case(out["before"], steps[-1]))
                break
    for combo in t.HDP_CASES:
        rng = np.random.default_rng(6000 + t.HDP_CASES.index(combo))
        while True:
            options, steps = t.hdp_draw(rng, combo, len(cases))
            options["n_hidden"] = min(options["n_hidden"], SMALLEST)
            out = run(options, steps)
            if t.amplification(out["before"], steps[-1][:4], steps[-1][4]) <= t.MOST_AMPLIFICATION:
                cases.append(network_case(out["before"], steps[-1]))
                break
    for k, (q, r, mu) in enumerate(
        [([1, 1, 1, 1], 1.0, 1.0), ([10, 0.1, 5, 0.5], 0.3, 0.98), ([1, 0, 2, 0], 20.0, 0.9)]
    ):
        rng = np.random.default_rng(7000 + k)
        names = ["lqr_q1", "lqr_dq1", "lqr_q2", "lqr_dq2"]
        options = {"algorithm": "model_lqr", "lqr_every": 1, "lqr_r": r, "rls_forgetting": mu}
        options["lqr_weights"] = dict(zip(names, map(float, q), strict=True))
        steps = [s + [0.0] for s in t.states(rng, 12)]
        out = run(options, steps)
        expected, report = lqr_expected(out["before"], steps[-1])
        cases.append({"before": out["before"], "step": steps[-1], "expected": {"ModelLqr": expected}, "report": report})
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    FIXTURE.write_text(json.dumps({"cases": cases}, separators=(",", ":")) + "\n")
    print(f"wrote {len(cases)} cases to {FIXTURE.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
