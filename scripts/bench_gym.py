#!/usr/bin/env python3
"""What a step of the Gymnasium environments costs against fmpy's own calls on the same plant FMU,
measured in one process, in rounds that alternate the loops (the median round is printed):

  fmpy doStep        FMU2Slave.doStep alone, the plant restarting its trials itself
  fmpy step loop     setReal(actuator), doStep, getReal(the four states and r): a plant step by hand
  env.step           PlantEnv.step (pendubot_adhdp.envs), resetting after each episode
  env.step, held     the same with each action held for 10 steps (the torque is set only when it changes)
  gym.make step      the same through gymnasium.make's wrappers (order enforcing, passive checker)

The action alternates 0, 1 (the torque changes sign at every step) but in "env.step, held". Writes
results/bench-gym.json and, with --doc, the figures into docs/gymnasium.md's "Speed" item of "The plants in
Gymnasium". Run it through scripts/bench-gym."""

import argparse
import json
import statistics
import time
from pathlib import Path

import gymnasium as gym
import pendubot_adhdp.envs
from pendubot_adhdp.doc import replace_block
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.paths import ROOT


def fmpy_loops(env, n):
    """The fmpy loops on the plant FMU of `env` (a PlantEnv), with its parameters, step and actions."""
    fmu = Fmu(env.fmu.path)
    auto = {"reset_on_failure": True} if "reset_on_failure" in fmu.vars else {}
    inst = fmu.instance("bench", **auto, **env.parameters)
    s, h = inst.slave, env.step_size
    outputs, actuator = fmu.plant_io()
    outs = [fmu.vr(v) for v in outputs]
    act = [fmu.vr(actuator)]
    torque = (float(env.low[0]), float(env.high[0]))
    clock = [0.0]  # the instance's time goes on across loops and rounds

    def do_step():
        t = clock[0]
        start = time.perf_counter()
        for _ in range(n):
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
        clock[0] = t
        return (time.perf_counter() - start) / n

    def step_loop():
        t = clock[0]
        start = time.perf_counter()
        for i in range(n):
            s.setReal(act, [torque[i & 1]])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            s.getReal(outs)
            t += h
        clock[0] = t
        return (time.perf_counter() - start) / n

    return inst, fmu, do_step, step_loop


def env_loop(env, n, hold=1):
    def loop():
        env.reset(seed=0)
        start = time.perf_counter()
        for i in range(n):
            _, _, terminated, truncated, _ = env.step((i // hold) & 1)
            if terminated or truncated:
                env.reset()
        return (time.perf_counter() - start) / n

    return loop


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20_000, help="steps per loop and round")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--doc", action="store_true", help="write the figures into docs/gymnasium.md")
    args = ap.parse_args()
    results = {}
    for env_id, kwargs in pendubot_adhdp.envs.ENV_IDS.items():
        if "actuation" in kwargs:
            continue  # the shipped plants with their files' own bang-bang actions
        env = pendubot_adhdp.envs.PlantEnv(**kwargs)
        inst, fmu, do_step, step_loop = fmpy_loops(env, args.steps)
        made = gym.make(env_id)
        loops = {
            "fmpy doStep": do_step,
            "fmpy step loop": step_loop,
            "env.step": env_loop(env, args.steps),
            "env.step, held": env_loop(env, args.steps, hold=10),
            "gym.make step": env_loop(made, args.steps),
        }
        times = {k: [] for k in loops}
        for _ in range(args.rounds):
            for k, loop in loops.items():
                times[k].append(loop())
        med = {k: statistics.median(v) * 1e6 for k, v in times.items()}
        base = med["fmpy doStep"]
        print(f"{env_id} ({Path(env.fmu.path).name}), median of {args.rounds} rounds of {args.steps} steps:")
        loop = med["fmpy step loop"]
        for k, us in med.items():
            print(f"  {k:16s} {us:6.2f} µs   {us / base:4.2f} × fmpy doStep   {us / loop:4.2f} × step loop")
        results[env_id] = {"us_per_step": med, "ratio_to_do_step": {k: v / base for k, v in med.items()}}
        inst.close()
        fmu.close()
        env.close()
        made.close()
    if args.doc:
        parts = []
        for env_id, r in results.items():
            us = r["us_per_step"]
            env, do_step, loop = us["env.step"], us["fmpy doStep"], us["fmpy step loop"]
            parts.append(
                f"`{env_id.split('/')[1]}`: {env:.1f} µs a step, {env / do_step:.2f} × fmpy's `doStep` alone "
                f"({do_step:.1f} µs) and {env / loop:.2f} × fmpy's `setReal`, `doStep`, `getReal` ({loop:.1f} µs); "
                f"{us['env.step, held'] / do_step:.2f} × `doStep` with actions held for 10 steps"
            )
        body = (
            f"Median of {args.rounds} rounds of {args.steps} steps on this machine: " + "; ".join(parts) + ". "
            "The environment calls the FMU's functions through ctypes with preallocated arguments, three calls "
            "a step; fmpy's own wrappers check and convert every argument."
        )
        replace_block(ROOT / "docs" / "gymnasium.md", "<!-- bench-gym:begin -->", "<!-- bench-gym:end -->", body)
    out = ROOT / "results" / "bench-gym.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps({"steps": args.steps, "rounds": args.rounds, "plants": results}, indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
