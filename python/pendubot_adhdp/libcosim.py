"""Playing the project's SSPs in libcosim, the Open Simulation Platform's co-simulation engine
(`libcosimpy`). Its fixed-step algorithm steps the FMUs of a system side by side with the
outputs of the previous communication point (no Gauss-Seidel), so a loop played there carries
one step of delay from the plant's state to the torque it holds.

`play` runs in this process; `python -m pendubot_adhdp.libcosim SSP SEED SECONDS [LQR_DELAY]` prints the
same result as JSON, for callers that keep a crashing engine out of their own process."""

import json
import sys

STEP_NS = 10_000_000  # 10 ms: libcosim reads no step size from an SSP without its own annotation


def play(ssp, seed, seconds, step_ns=STEP_NS, lqr_delay=1):
    """The system of `ssp` with both components' `seed` set, and the controller's `lqr_delay`
    where it has one (1: libcosim delays the torque one step), stepped for `seconds`: the plant's
    trial lengths (the steps of each failed trial), its trial and trial_steps at the end, and the
    controller's trial at the end."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {
        name: {v.name.decode(): v.reference for v in ex.slave_variables(index[name])}
        for name in ("plant", "controller")
    }
    for name in ("plant", "controller"):
        ex.integer_initial_value(index[name], refs[name]["seed"], seed)
    if "lqr_delay" in refs["controller"]:
        ex.integer_initial_value(index["controller"], refs["controller"]["lqr_delay"], lqr_delay)
    plant, p = index["plant"], refs["plant"]
    lengths, trial, steps = [], 1, 0
    for k in range(round(seconds * 1e9 / step_ns)):
        if not ex.step():
            raise RuntimeError(f"libcosim refused step {k} of {ssp}")
        now, now_steps = observer.last_integer_values(plant, [p["trial"], p["trial_steps"]])
        if now != trial:
            lengths.append(steps)
            trial = now
        steps = now_steps
    controller_trial = observer.last_integer_values(index["controller"], [refs["controller"]["trial"]])[0]
    return {"trial_lengths": lengths, "trial": trial, "trial_steps": steps, "controller_trial": controller_trial}


if __name__ == "__main__":
    ssp, seed, seconds = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    delay = int(sys.argv[4]) if len(sys.argv) > 4 else 1
    print(json.dumps(play(ssp, seed, seconds, lqr_delay=delay)))
