"""Throughput of the embedded engine, beside pysc2's own observation decoding as the yardstick.

    python benchmarks/engine_throughput.py [--steps 400] [--worlds 64] [--kernels numba,numpy]

Measures, on one core, for the seven SC2LE minigames and our complex domain:
  * the pysc2 facade (``EmbeddedSC2Env``, one env) in agent steps/s at screen 64 and 84, driven
    by the map's scripted agent (pysc2's, or ours: ``sc2hrl.agents.sc2le_scripts``; only
    ``env.step`` is timed);
  * the batched core (``BatchedWorld``, 1 and 64 worlds) in agent steps/s (world-steps), with random
    move/attack commands and the per-world player_relative screens rendered every step; on the
    economy maps every worker gathers (the maps' busiest state short of building);
  * the yardstick: the time pysc2's ``features.Features.transform_obs`` needs to decode one
    observation of the same size (built by ``pysc2.tests.dummy_observation``); the real game
    does this for every observation, on top of simulating and rendering.
All times are CPU time of this process (``time.process_time``), best of 3 runs, so that other
jobs on a shared machine do not count. Each of ``--kernels`` (the engine's game loop,
``sc2hrl.engine.mechanics.set_kernel``: the compiled numba loop, the numpy loop) runs every
measurement in turn in this process, so their ratio compares like with like.
Writes benchmarks/results/engine_throughput/README.md.
"""

from __future__ import annotations  # noqa: I001 - sc2hrl (pysc2 workarounds) before pysc2

import argparse
import os
import platform
import time
import timeit
from pathlib import Path

import numpy as np

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from pysc2.agents import scripted_agent
from pysc2.lib import features, point
from pysc2.tests import dummy_observation

from sc2hrl.agents import sc2le_scripts
from sc2hrl.engine import BatchedWorld, economy, make_env, mechanics, units

OUT = Path(__file__).resolve().parent / "results" / "engine_throughput" / "README.md"
# CPU time of this process: on a shared machine, wall time also counts other jobs' time slices.
CLOCK = time.process_time
AGENTS = {"MoveToBeacon": scripted_agent.MoveToBeacon,
          "CollectMineralShards": scripted_agent.CollectMineralShards,
          "FindAndDefeatZerglings": sc2le_scripts.FindAndDefeatZerglingsScript,
          "DefeatRoaches": scripted_agent.DefeatRoaches,
          "DefeatZerglingsAndBanelings": sc2le_scripts.DefeatZerglingsAndBanelingsScript,
          "CollectMineralsAndGas": sc2le_scripts.CollectMineralsAndGasScript,
          "BuildMarines": sc2le_scripts.BuildMarinesScript,
          "ComplexDomain": scripted_agent.DefeatRoaches}
FEATURE_UNITS = set(sc2le_scripts.SCRIPTS)  # our scripts read feature_units


def decode_time(size, repeat=5, number=100):
    """Seconds pysc2's transform_obs needs for one observation with screen/minimap ``size``."""
    aif = features.AgentInterfaceFormat(feature_dimensions=features.Dimensions(screen=size, minimap=64))
    feats = features.Features(aif, map_size=point.Point(64, 64))
    obs = dummy_observation.Builder(feats.observation_spec()).build()
    return min(timeit.repeat(lambda: feats.transform_obs(obs), number=number, repeat=repeat,
                             timer=CLOCK)) / number


def best_of(fn, *args, repeat=3):
    """The best of ``repeat`` runs (the machine is shared: the best run is the least disturbed)."""
    return max(fn(*args) for _ in range(repeat))


def facade_rate(map_name, size, steps):
    """Agent steps/s of the facade (env.step only), with the map's scripted agent."""
    env = make_env(map_name, screen_size=size, minimap_size=64, random_seed=0,
                   use_feature_units=map_name in FEATURE_UNITS)
    agent = AGENTS[map_name]()
    agent.setup(env.observation_spec()[0], env.action_spec()[0])
    agent.reset()  # as run_loop does: our scripts keep per-episode state
    ts = env.reset()[0]
    spent = 0.0
    for _ in range(steps):
        act = agent.step(ts)
        t = CLOCK()
        ts = env.step([act])[0]
        spent += CLOCK() - t
    return steps / spent


def batched_rate(map_name, n_worlds, steps):
    """Agent steps/s (summed over worlds) of the batched core with random commands + screens."""
    w = BatchedWorld(map_name, n_worlds, seed=0, auto_select=True)
    if w.map.economy:  # every worker gathers its nearest field
        for i in range(n_worlds):
            fields = np.flatnonzero(w.alive[i] & (w.kind[i] == units.MINERAL_FIELD))
            for s in np.flatnonzero(w.alive[i] & (w.kind[i] == units.SCV)):
                d = np.linalg.norm(w.pos[i, fields] - w.pos[i, s], axis=1)
                economy.gather(w, i, [s], int(fields[np.argmin(d)]))
    rng = np.random.default_rng(0)
    cmds = [np.stack([rng.choice([1, 2], n_worlds), rng.integers(0, 64, n_worlds),
                      rng.integers(0, 64, n_worlds)], axis=1) for _ in range(steps)]
    t = CLOCK()
    for c in cmds:
        w.step(c)
        w.screens()
    return n_worlds * steps / (CLOCK() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300, help="facade steps per map, size and run")
    ap.add_argument("--worlds", type=int, default=64)
    ap.add_argument("--batched-steps", type=int, default=60)
    ap.add_argument("--kernels", default="numba,numpy", help="the engine's game loops to compare, in turn")
    args = ap.parse_args()
    kernels = [k for k in args.kernels.split(",") if k]
    dec = {s: decode_time(s) for s in (64, 84)}
    rows = []
    for m in AGENTS:
        for k in kernels:
            mechanics.set_kernel(k)
            facade_rate(m, 64, 5)  # numba compiles (or loads its cache) outside the timed runs
            # The yardstick again beside each map's runs, so that the ratio compares like with like
            # on a machine whose load changes.
            d64 = decode_time(64)
            f64 = best_of(facade_rate, m, 64, args.steps)
            f84 = best_of(facade_rate, m, 84, args.steps)
            b = best_of(batched_rate, m, args.worlds, args.batched_steps)
            b1 = best_of(batched_rate, m, 1, args.batched_steps * 4)
            rows.append((m, k, f64, f84, b1, b, min(d64, decode_time(64))))
            print(f"{m:28s} {k:6s} facade64 {f64:8.0f}/s  facade84 {f84:8.0f}/s  batched1 {b1:8.0f}/s  "
                  f"batched{args.worlds} {b:9.0f}/s", flush=True)
    lines = [
        "# Embedded engine throughput",
        "",
        f"`python benchmarks/engine_throughput.py --kernels {args.kernels}` on {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} CPUs visible (one used), Python {platform.python_version()}, "
        f"numpy {np.__version__}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.",
        "",
        "Yardstick: pysc2 `features.transform_obs` decoding one observation (no simulation): "
        f"screen 64: {dec[64] * 1e3:.3f} ms = {1 / dec[64]:.0f}/s; "
        f"screen 84: {dec[84] * 1e3:.3f} ms = {1 / dec[84]:.0f}/s.",
        "",
        f"| Map | game loop | facade 64 (steps/s) | facade 84 (steps/s) | batched core, 1 world | batched core, "
        f"{args.worlds} worlds (agent steps/s) | decode 64 beside it (ms) | facade 64 step / one decode |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m, k, f64, f84, b1, b, d in rows:
        lines.append(f"| {m} | {k} | {f64:.0f} | {f84:.0f} | {b1:.0f} | {b:.0f} | {d * 1e3:.3f} | {(1 / f64) / d:.2f}x |")
    if len(kernels) > 1:
        first, *others = kernels
        lines += ["", f"The {first} loop against the others, same maps and process:", "",
                  "| Map | against | facade 64 | facade 84 | batched core |", "|---|---|---|---|---|"]
        by = {(m, k): r for m, k, *r in rows}
        for m in AGENTS:
            for o in others:
                a, b = by[(m, first)], by[(m, o)]
                lines.append(f"| {m} | {o} | {a[0] / b[0]:.2f}x | {a[1] / b[1]:.2f}x | {a[3] / b[3]:.2f}x |")
    lines += ["", "Times are CPU time of the benchmark process (the machine is shared; wall time would count other jobs), best of 3 runs each. Facade: one env, step_mul 8, the map's pysc2 scripted agent (DefeatRoaches' on "
              "ComplexDomain; ours on the four newer maps), env.step timed only. Batched: random move/attack "
              "commands, player_relative screens (64x64) rendered every step; on the economy maps every "
              "worker gathers. Targets: a facade step within 1.5x of one decode; batched >= 10,000/s on the "
              "economy maps with 64 worlds.", ""]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
