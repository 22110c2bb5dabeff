"""Two builds of deem side by side on the LAMMPS bench's shaken disk piles: each build
steps the same pile in its own process, the builds taking turns (A, B, A, B, ...), and
each turn prints both builds' CPU time per particle-step, their ratio (B / A) and the
SHA-256 of each final state, so that a change is timed and its bits checked in one run
(docs/performance.md, "Disk pairs in four lanes").

A build is a folder holding the package `deem` with its extension, e.g. a copy of
`python/deem` made after `make install` (``mkdir -p /tmp/a && cp -r python/deem /tmp/a``):

    .venv/bin/python benchmarks/lammps/builds.py /tmp/a /tmp/b --n 500 5000 50000 --repeats 3

The piles are bench.py's (``bench.py deposit``, cached in out/lammps).
"""

import argparse
import hashlib
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def one_run(n: int, threads: int, steps: int, out: Path) -> None:
    """Steps pile `n` (in this process's build) and prints its CPU ns and state hash."""
    sys.path.insert(0, str(HERE))
    import bench
    import deem_side

    pile = bench.settled_pile(out, n)
    common = dict(gravity=bench.GRAVITY, dt=bench.DT, steps=steps, shaking=bench.SHAKING)
    run = deem_side.simulate(pile, bench.MATERIAL, threads=threads, **common)
    h = hashlib.sha256()
    for a in (run.position, run.velocity, run.omega):
        h.update(a.tobytes())
    print(f"{run.cpu_ns_per_particle_step()} {h.hexdigest()[:16]}")


def turn(build: str, n: int, threads: int, steps: int, out: Path) -> tuple[float, str]:
    """One run of `build` in a fresh process: its CPU ns per particle-step and hash."""
    env = dict(os.environ, PYTHONPATH=build)
    args = [sys.executable, __file__, "--one", str(n), str(threads), str(steps), "--out", str(out)]
    ns, digest = subprocess.run(
        args, env=env, check=True, capture_output=True, text=True
    ).stdout.split()
    return float(ns), digest


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("builds", nargs="*", help="two folders, each holding a built `deem`")
    p.add_argument("--n", type=int, nargs="+", default=[500, 5000, 50000])
    p.add_argument("--threads", type=int, nargs="+", default=[1])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--steps", type=int, help="steps per run (default: 1e7 / N, at least 200)")
    p.add_argument("--out", type=Path, default=Path("out/lammps"))
    p.add_argument("--one", type=int, nargs=3, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.one:
        one_run(*args.one, args.out)
        return
    if len(args.builds) != 2:
        p.error("give two builds")
    a, b = args.builds
    for n in args.n:
        steps = args.steps or max(200, 10_000_000 // n)
        for threads in args.threads:
            ratios = []
            for rep in range(args.repeats):
                (ns_a, h_a), (ns_b, h_b) = (turn(x, n, threads, steps, args.out) for x in (a, b))
                ratios.append(ns_b / ns_a)
                same = "same bits" if h_a == h_b else f"BITS DIFFER {h_a} {h_b}"
                print(
                    f"n={n} threads={threads} rep={rep}: A {ns_a:.1f} B {ns_b:.1f} ns CPU, "
                    f"B/A {ratios[-1]:.3f}, {same} (load {os.getloadavg()[0]:.1f})",
                    flush=True,
                )
            ratios.sort()
            print(
                f"n={n} threads={threads}: B/A median {statistics.median(ratios):.3f} "
                f"({ratios[0]:.3f}-{ratios[-1]:.3f})"
            )


if __name__ == "__main__":
    main()
