"""The Gauss-Seidel master of the experiment: Pendubot.fmu and ADHDPController.fmu coupled at
h = 0.01 s, one run per (plant, controller) pair, in exactly the order of the native runner:

    at each communication point t:
        x(t), r(t)  <- plant outputs            (fmi2GetReal)
        controller inputs <- x(t), r(t)         (fmi2SetReal)
        controller.doStep(t, h)                 trains and sets u(t), tau(t)
        plant.tau   <- controller.tau           (fmi2SetReal)
        plant.doStep(t, h)                      integrates, or starts the next trial after a failure

Two Jacobi masters step both FMUs with the same communication point instead:

    "dependencies" (ordered by the declared dependencies; ADHDPController.fmu's outputs depend
    directly on its inputs, Pendubot.fmu's on none):
        x(t), r(t) <- plant; controller inputs <- x(t), r(t); tau <- controller (evaluates at t);
        plant.tau <- tau; controller.doStep(t, h); plant.doStep(t, h)
    "jacobi" (blind to dependencies, as fmpy's simulate_ssp and many generic masters):
        controller inputs <- x(t), r(t); plant.tau <- the tau read at the previous point;
        controller.doStep(t, h); plant.doStep(t, h); then read x(t + h) and tau
so the plant holds over [t, t + h] the torque computed from x(t - h): a one-step delay.

The plant restarts trials itself (reset_on_failure = true): the master only reads the failure
from r, so any generic master would see the same run. The master counts each trial's steps and
checks the count against the plant's trial_steps at every failure.
"""

import ctypes

from .handle import Fmu, FmuError, ints, reals, refs

FMI2_OK = 0


def _check(status, what):
    if status > 1:  # fmi2Discard or worse
        raise FmuError(f"{what} returned status {status}")


MASTERS = ("gauss_seidel", "dependencies", "jacobi")

# ADHDPController.fmu's inputs and actuator, which take any plant's signals in their order.
PENDUBOT_SIGNALS = ("q1", "dq1", "q2", "dq2", "r")
PENDUBOT_ACTUATOR = "tau"


def controller_io(ctrl_fmu: Fmu, plant_outputs, plant_actuator):
    """The controller's inputs for the plant's outputs and its output for the plant's actuator:
    variables of the plant's names where the controller has them (a controller packaged for this
    plant), else ADHDPController.fmu's, in the same order."""
    if all(n in ctrl_fmu.vars for n in (*plant_outputs, plant_actuator)):
        return tuple(plant_outputs), plant_actuator
    return PENDUBOT_SIGNALS, PENDUBOT_ACTUATOR


def coupled_run(
    plant_fmu: Fmu,
    ctrl_fmu: Fmu,
    seed: int,
    plant_start=None,
    ctrl_start=None,
    max_trials=300,
    success_steps=6000,
    h=0.01,
    keep_controller=False,
    record_trial=None,
    master="gauss_seidel",
    record_starts=False,
):
    """Plays one run; returns a dict with success, trials, trial_lengths and steps.

    `plant_start` and `ctrl_start` map parameter names to values; both FMUs get `seed`. With
    `keep_controller` the controller instance is returned (not terminated) under "controller".
    With `record_trial` = k, the states (q1, dq1, q2, dq2) of trial k are returned under
    "trajectory", one row per communication point. The plant's four state outputs, reward and
    actuator input come from its model description (`Fmu.plant_io`). With `record_starts`, each
    trial's first state is returned under "trial_starts". `master` is "gauss_seidel",
    "dependencies" or "jacobi" (module docstring)."""
    if master not in MASTERS:
        raise ValueError(f"master {master!r}: choose one of {', '.join(MASTERS)}")
    outputs, actuator = plant_fmu.plant_io()
    auto_reset = {"reset_on_failure": True} if "reset_on_failure" in plant_fmu.vars else {}
    plant = plant_fmu.instance("plant", seed=seed, **auto_reset, **(plant_start or {}))
    ctrl = ctrl_fmu.instance("controller", seed=seed, **(ctrl_start or {}))
    # The libraries' functions without ctypes argtypes: every argument is passed as a ctypes
    # object of the right C type, which halves the cost of a call against fmpy's checked wrappers.
    # FMI 3.0 FMUs through the same calls (Instance.calls adds what FMI 3.0's take beyond FMI 2.0's).
    pc, cc = ctypes.c_void_p(plant.component), ctypes.c_void_p(ctrl.component)
    p_get_real, p_set_real, p_get_int, p_step = plant.calls()
    c_get_real, c_set_real, _, c_step = ctrl.calls()
    x_out = refs(*(plant_fmu.vr(n) for n in outputs))
    inputs, action = controller_io(ctrl_fmu, outputs, actuator)
    x_in = refs(*(ctrl_fmu.vr(n) for n in inputs))
    tau_out, tau_in = refs(ctrl_fmu.vr(action)), refs(plant_fmu.vr(actuator))
    steps_ref = refs(plant_fmu.vr("trial_steps"))
    x, tau, trial_steps = reals(5), reals(1), ints(1)
    five, one, true = ctypes.c_size_t(5), ctypes.c_size_t(1), ctypes.c_int(1)
    tc, hc = ctypes.c_double(0.0), ctypes.c_double(h)
    lengths = []
    starts = [] if record_starts else None  # the state at each trial's first communication point
    trajectory = [] if record_trial else None
    t, n = 0.0, 0
    ctrl_time = 0.0  # the controller's time after its last step
    in_trial = 0  # steps of the current trial, counted here and checked against the plant at failures
    success = False
    try:
        while True:
            tc.value = t
            s = p_get_real(pc, x_out, five, x)
            if in_trial == 0 and starts is not None:
                starts.append((x[0], x[1], x[2], x[3]))
            if trajectory is not None and len(lengths) + 1 == record_trial and x[4] == 0.0:
                trajectory.append((x[0], x[1], x[2], x[3]))
            s |= c_set_real(cc, x_in, five, x)
            if master == "gauss_seidel":
                s |= c_step(cc, tc, hc, true)
                s |= c_get_real(cc, tau_out, one, tau)
            elif master == "dependencies":
                s |= c_get_real(cc, tau_out, one, tau)
                s |= c_step(cc, tc, hc, true)
            else:  # jacobi: the plant gets the torque read at the previous point
                s |= c_step(cc, tc, hc, true)
            ctrl_time = t + h
            if x[4] < 0.0:  # r = -1: the trial has failed; the plant's next step starts a new one
                s |= p_get_int(pc, steps_ref, one, trial_steps)
                if trial_steps[0] != in_trial:
                    raise FmuError(
                        f"the plant reports a trial of {trial_steps[0]} steps, the master counted {in_trial}"
                    )
                lengths.append(in_trial)
                in_trial = -1
                if len(lengths) >= max_trials:
                    _check(s, "a coupled step")
                    break
            s |= p_set_real(pc, tau_in, one, tau)
            s |= p_step(pc, tc, hc, true)
            if master == "jacobi":
                s |= c_get_real(cc, tau_out, one, tau)
            if s > 1:
                _check(s, f"a coupled step at t = {t}")
            t += h
            n += 1
            in_trial += 1
            if in_trial >= success_steps:
                lengths.append(in_trial)
                success = True
                break
    finally:
        ctrl.time, plant.time = ctrl_time, t
        plant.close()
        if not keep_controller:
            ctrl.close()
    result = {
        "seed": seed,
        "success": success,
        "trials": len(lengths),
        "trial_lengths": lengths,
        "steps": n,
    }
    if keep_controller:
        result["controller"] = ctrl
    if trajectory is not None:
        result["trajectory"] = trajectory
    if starts is not None:
        result["trial_starts"] = starts
    return result
