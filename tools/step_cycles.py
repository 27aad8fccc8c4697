#!/usr/bin/env python3
"""Cycles of one coupled step on a model of the processor, without the machine's noise.

The step's speed cannot be measured to a few per cent on this shared VM (README "Speed":
slow spells make the same binary 1.5x slower) and perf has no hardware counters here. This
tool traces the instructions one `Actuator::step` executes (gdb, single-stepping the
`coupled_step` bench after its warm-up) and runs the trace through llvm-mca's model of the
core (Zen 3 by default), which gives the cycles a step takes, and, from the timeline, which
source lines hold up the in-order retirement (the cycles each one costs). On 2026-12-25 it
predicted 677 cycles at N_d = N_o = 20 and 2 004 at 80 against 680-715 and 2 030-2 130
measured in quiet spells, so a change can be judged on it before it is timed.

    cargo bench --profile dev --no-default-features --bench coupled_step --no-run
    python3 tools/step_cycles.py --variant coupled:20 --attribute 30
    python3 tools/step_cycles.py --variant coupled:20 --without 'libm|Waveform::voltage'

Needs gdb, llvm-mca (LLVM 14 or later), binutils' nm and addr2line, and python3; none of
them is needed to build or test the crate. What the model leaves out: branches (dropped
from the trace: the step's are predictable), cache misses (the step's data fits in L1) and
store-to-load forwarding (mca assumes no aliasing). It is not a timing: it put the AVX build
(`-C target-cpu=native`) at 833 cycles where that build measures the same as the baseline,
and a build that differs by one predictable branch a step at 716 against 677 where both
time the same, so it misjudges changes of code generation; a change it favours or
disfavours still has to be timed (the bench's fixed-step mode, probe-checked).
"""

import argparse
import bisect
import collections
import glob
import os
import re
import subprocess
import sys
import tempfile

STEP_SYMBOL = "microjet::model::actuator::Actuator::step"

# Control flow and padding: not modelled by llvm-mca's straight-line simulation.
SKIPPED = re.compile(r"(j\w+|call\w*|ret\w*|nop\w*|endbr64|data16|cs nopw)\b")

GDB_SCRIPT = r'''
import gdb, re
gdb.execute("set pagination off")
gdb.execute("set confirm off")
gdb.execute("starti")
maps = gdb.execute("info proc mappings", to_string=True)
base = int(re.search(r"\n\s+(0x[0-9a-f]+)\s+0x[0-9a-f]+\s+0x[0-9a-f]+\s+0x0\s", maps).group(1), 16)
gdb.execute("break *%d" % (base + {offset}))
gdb.execute("continue")
gdb.execute("ignore 1 {skip}")
gdb.execute("continue")
gdb.execute("delete")
gdb.execute("set language c")
ret = int(gdb.parse_and_eval("*(unsigned long*)$sp"))
seen = 0
with open("{out}", "w") as out:
    for _ in range({limit}):
        pc = int(gdb.parse_and_eval("$pc"))
        if pc == ret:
            seen += 1
            if seen == {steps}:
                break
        ins = gdb.execute("x/i $pc", to_string=True)
        if ":" in ins:
            out.write("%x\t%s\n" % (pc - base, ins.split(":", 1)[1].strip()))
        gdb.execute("stepi", to_string=True)
gdb.execute("kill")
'''


def newest_bench():
    benches = [
        b
        for b in glob.glob("target/debug/deps/coupled_step-*")
        if os.access(b, os.X_OK) and not b.endswith(".d")
    ]
    if not benches:
        sys.exit("no coupled_step bench: build it with "
                 "`cargo bench --profile dev --no-default-features --bench coupled_step --no-run`")
    return max(benches, key=os.path.getmtime)


def symbols(binary):
    """Sorted (address, demangled name) of the binary's functions."""
    out = subprocess.run(["nm", "-C", "-n", "--defined-only", binary],
                         capture_output=True, text=True, check=True).stdout
    table = []
    for line in out.splitlines():
        parts = line.split(" ", 2)
        if len(parts) == 3 and parts[1] in "tTwW":
            table.append((int(parts[0], 16), parts[2]))
    return table


def trace(binary, variant, steps, warm_up):
    table = symbols(binary)
    offsets = [a for a, name in table if name == STEP_SYMBOL]
    if not offsets:
        sys.exit(f"{STEP_SYMBOL} not found in {binary}")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "trace.txt")
        script = os.path.join(tmp, "trace.py")
        with open(script, "w") as f:
            f.write(GDB_SCRIPT.format(offset=offsets[0], skip=warm_up, out=out,
                                      steps=steps, limit=200_000 * steps))
        env = dict(os.environ, MICROJET_PROBE="off",
                   MICROJET_STEPS=f"{variant}:{warm_up + 1000}")
        subprocess.run(["gdb", "-q", "-batch", "-x", script, binary], env=env,
                       capture_output=True, check=False)
        if not os.path.exists(out) or os.path.getsize(out) == 0:
            sys.exit(f"no step traced: does variant {variant} step an Actuator "
                     "(coupled, pressure_jump, plate)?")
        rows = []
        for line in open(out):
            address, text = line.rstrip("\n").split("\t", 1)
            text = re.sub(r"<[^>]*>", "", text).split("#")[0].strip()
            rows.append((int(address, 16), text))
    return table, rows


def mca(instructions, cpu, iterations, timeline=False):
    args = ["llvm-mca", f"-mcpu={cpu}", f"-iterations={iterations}", "-resource-pressure=0",
            "-instruction-info=0"]
    args += (["-timeline", f"-timeline-max-iterations={iterations}", "-timeline-max-cycles=0"]
             if timeline else ["-timeline=0"])
    result = subprocess.run(args, input="\n".join(instructions) + "\n", capture_output=True,
                            text=True, check=True)
    return result.stdout


def total_cycles(report):
    return int(re.search(r"Total Cycles:\s+(\d+)", report).group(1))


def modelled(rows):
    return [(a, t) for a, t in rows if not SKIPPED.match(t)]


def retirement_stalls(report, count):
    """Cycles by which each instruction of the second iteration delays retirement."""
    retire = {}
    for line in report.splitlines():
        m = re.match(r"^\[(\d+),(\d+)\]", line)
        if not m:
            continue
        rest = line[m.end():]
        end = len(rest) - len(rest.lstrip(" .DeER=-"))
        retire[(int(m.group(1)), int(m.group(2)))] = rest[:end].find("R")
    stalls = collections.Counter()
    previous = retire[(0, count - 1)]
    for i in range(count):
        r = retire[(1, i)]
        if r > previous:
            stalls[i] = r - previous
        previous = r
    return stalls


def source_lines(binary, addresses):
    """The innermost frame in the crate's own sources (not the SIMD wrapper) of each address."""
    out = subprocess.run(["addr2line", "-e", binary, "-i", "-a"] + [f"{a:x}" for a in addresses],
                         capture_output=True, text=True, check=True).stdout
    frames, current = {}, None
    for line in out.splitlines():
        if line.startswith("0x"):
            current = int(line, 16)
            frames[current] = []
        else:
            frames[current].append(line)
    where = {}
    for address, lines in frames.items():
        own = [f for f in lines if "/src/" in f and "/rustc/" not in f and "lanes.rs" not in f]
        pick = own[0] if own else (lines[0] if lines else "?")
        where[address] = re.sub(r".*/(src/)", r"\1", pick.split(" ")[0])
    return where


def function_of(table, address):
    starts = [a for a, _ in table]
    i = bisect.bisect_right(starts, address) - 1
    in_binary = 0 <= i and address < 0x1_0000_0000
    return table[i][1] if in_binary else "libm"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bench", help="coupled_step bench binary (default: the newest built)")
    p.add_argument("--variant", default="coupled:20", help="MICROJET_STEPS variant:N")
    p.add_argument("--steps", type=int, default=1, help="consecutive steps traced")
    p.add_argument("--warm-up", type=int, default=2600, help="steps before the traced one")
    p.add_argument("--cpu", default="znver3", help="llvm-mca's -mcpu")
    p.add_argument("--iterations", type=int, default=4, help="trace repetitions simulated")
    p.add_argument("--attribute", type=int, default=0, metavar="N",
                   help="print the N source lines that hold up retirement most")
    p.add_argument("--without", action="append", default=[], metavar="REGEX",
                   help="cycles with the functions matching REGEX left out (repeatable)")
    a = p.parse_args()
    binary = a.bench or newest_bench()
    table, rows = trace(binary, a.variant, a.steps, a.warm_up)
    kept = modelled(rows)
    cycles = total_cycles(mca([t for _, t in kept], a.cpu, a.iterations)) / a.iterations / a.steps
    print(f"{a.variant}: {len(rows) / a.steps:.0f} instructions a step ({len(kept) / a.steps:.0f} "
          f"modelled), {cycles:.0f} cycles a step on {a.cpu} ({os.path.basename(binary)})")
    for regex in a.without:
        pattern = re.compile(regex)
        left = [t for addr, t in kept if not pattern.search(function_of(table, addr))]
        c = total_cycles(mca(left, a.cpu, a.iterations)) / a.iterations / a.steps
        print(f"  without /{regex}/: {c:.0f} cycles ({c - cycles:+.0f}), "
              f"{(len(left) - len(kept)) / a.steps:+.0f} instructions")
    if a.attribute:
        report = mca([t for _, t in kept], a.cpu, 3, timeline=True)
        stalls = retirement_stalls(report, len(kept))
        where = source_lines(binary, sorted({addr for addr, _ in kept if addr < 0x1_0000_0000}))
        cost, count = collections.Counter(), collections.Counter()
        for i, (addr, _) in enumerate(kept):
            line = where.get(addr, "libm")
            count[line] += 1
            cost[line] += stalls.get(i, 0)
        print(f"  retirement held up, cycles of the second of 3 iterations ({sum(cost.values())}):")
        for line, c in cost.most_common(a.attribute):
            print(f"  {c:5d} cycles {count[line]:5d} instructions  {line}")


if __name__ == "__main__":
    main()
