#!/usr/bin/env python3
"""Two or more builds of the coupled step compared the way the README's "Speed" table is.

On this shared VM one timing says little: in slow spells another tenant shares the core and
the same binary runs 1.4-1.6x slower. So `time` runs the `coupled_step` bench's fixed-step
mode (`MICROJET_STEPS=variant:N:steps`) of each build in turn, round after round, keeps a run
only when the bench's core probe read quiet before and after it (its int+fp mix at least
`--quiet` instructions a cycle), and prints each build's best and median time per step over
the kept runs, and whether the builds' final states are the same to the bit. `count` gives
each build's instructions per step (callgrind: the difference of a 3000- and a 1000-step
run, so that the set-up cancels), which do not move with the load.

    cargo bench --profile dev --no-default-features --bench coupled_step --no-run
    cp target/debug/deps/coupled_step-<hash> /tmp/before     # then change, rebuild, and:
    python3 tools/ab_steps.py time --spec coupled:80:20000 /tmp/before target/debug/deps/coupled_step-<hash>
    python3 tools/ab_steps.py count --spec coupled:80 /tmp/before /tmp/after

Needs python3 and, for `count`, valgrind; neither is needed to build or test the crate.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

BEST = re.compile(r"best ([0-9.]+) µs")
MIX = re.compile(r"int\+fp mix ([0-9.]+)/cycle")
REFS = re.compile(r"refs:\s+([0-9,]+)")


def run(binary, spec, probe=True):
    """One fixed-step run: (µs per step, final-state line, probe mixes before and after)."""
    env = dict(os.environ, MICROJET_STEPS=spec)
    if not probe:
        env["MICROJET_PROBE"] = "off"
    out = subprocess.run([binary], env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{binary} {spec}: exit {out.returncode}\n{out.stderr}")
    lines = out.stdout.strip().splitlines()
    best = BEST.search(lines[0]) if lines else None
    if best is None:
        sys.exit(f"{binary} {spec}: no timing in its output:\n{out.stdout}")
    mixes = [float(m) for m in MIX.findall(out.stderr)]
    return float(best.group(1)), lines[-1], mixes


def time_builds(a):
    kept = {b: [] for b in a.builds}
    finals = {}
    for r in range(a.rounds):
        for b in a.builds:
            t, final, mixes = run(b, a.spec)
            finals.setdefault(b, final)
            quiet = len(mixes) == 2 and min(mixes) >= a.quiet
            if quiet:
                kept[b].append(t)
            mix = " ".join(f"{m:.2f}" for m in mixes)
            print(f"round {r + 1} {os.path.basename(b)}: {t:.4f} µs (probe mix {mix})"
                  f"{'' if quiet else ', slow spell: not kept'}", flush=True)
        time.sleep(a.pause)
    print()
    for b in a.builds:
        ts = kept[b]
        if ts:
            print(f"{os.path.basename(b)}: best {min(ts):.4f} µs, median {statistics.median(ts):.4f}"
                  f" µs over {len(ts)} quiet runs of {a.rounds}")
        else:
            print(f"{os.path.basename(b)}: no quiet run in {a.rounds}")
    same = len(set(finals.values())) == 1
    print("final states: " + ("the same to the bit" if same else "differ:"))
    if not same:
        for b, f in finals.items():
            print(f"  {os.path.basename(b)}: {f}")


def instructions(binary, spec):
    """Instructions a step of `spec` (variant:N): callgrind's count of 3000 steps less 1000."""
    counts = []
    for steps in (1000, 3000):
        env = dict(os.environ, MICROJET_STEPS=f"{spec}:{steps}", MICROJET_PROBE="off")
        out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                              binary], env=env, capture_output=True, text=True)
        refs = REFS.search(out.stderr)
        if out.returncode != 0 or refs is None:
            sys.exit(f"{binary} {spec}: callgrind failed\n{out.stderr[-2000:]}")
        counts.append(int(refs.group(1).replace(",", "")))
    return (counts[1] - counts[0]) / 2000


def count_builds(a):
    for b in a.builds:
        print(f"{os.path.basename(b)} {a.spec}: {instructions(b, a.spec):.1f} instructions a step",
              flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("time", help="alternate the builds, keep the quiet runs")
    t.add_argument("--spec", default="coupled:20:20000", help="MICROJET_STEPS variant:N:steps")
    t.add_argument("--rounds", type=int, default=10)
    t.add_argument("--quiet", type=float, default=5.4,
                   help="least probe int+fp mix (a cycle) before and after a kept run")
    t.add_argument("--pause", type=float, default=2.0, help="seconds between rounds")
    t.add_argument("builds", nargs="+", help="coupled_step bench binaries")
    c = sub.add_parser("count", help="instructions per step (callgrind)")
    c.add_argument("--spec", default="coupled:20", help="variant:N")
    c.add_argument("builds", nargs="+", help="coupled_step bench binaries")
    a = p.parse_args()
    (time_builds if a.command == "time" else count_builds)(a)


if __name__ == "__main__":
    main()
