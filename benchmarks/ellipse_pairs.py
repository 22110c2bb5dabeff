"""Model A's step on one thread, for comparing two builds of deem side by side: CPU time
per particle-step and a hash of the final state (equal hashes: the same bits).

    python benchmarks/ellipse_pairs.py --out out/ellipse_pairs --steps 4000 [--dt 5e-5]
        [--method chord] [--dashpot predicted] [--threads 1]

The first run builds model A (`deem.builders.model_a`, cached as ``model_a.json``, or
copied from ``out/whole_run``), shakes it for 1 s under benchmarks/whole_run.py's
growing sine (1.97 m/s^3, 5 Hz) and saves that state (``model_a_shaken.json``); every
run then steps that state ``--steps`` steps, recording every 0.01 s. Run it with each
build's Python in turns (docs/performance.md, "Ellipse pairs"), or under callgrind
(in the extension `World::advance` is inlined into the closure of `Simulation::run`,
which then holds the whole step loop):

    valgrind --tool=callgrind \\
        --toggle-collect='deem::simulation::Simulation::run::{{closure}}' \\
        python benchmarks/ellipse_pairs.py --steps 300
"""

from __future__ import annotations

import argparse
import hashlib
import shutil
import time
from pathlib import Path

import deem
from deem import builders


def shaken(out: Path, dt: float) -> Path:
    """Model A after 1 s of shaking at ``dt``, built once and cached under ``out``."""
    path = out / f"model_a_shaken_{dt:g}.json"
    if path.exists():
        return path
    built = out / "model_a.json"
    cached = Path("out/whole_run/model_a.json")
    if not built.exists():
        if cached.exists():
            shutil.copy(cached, built)
        else:
            builders.model_a().save(built)
    scene = deem.Scene.load(built).replace(
        excitation=deem.GrowingSine(1.97, 5.0, (1.0, 0.0)), dt=dt
    )
    sim = deem.Simulation(scene, threads=1)
    sim.run(1.0, record_every=0.01, progress=False)
    sim.state().save(path)
    return path


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out/ellipse_pairs"))
    parser.add_argument("--steps", type=int, default=4000)
    parser.add_argument("--dt", type=float, default=5e-5, help="[s]")
    parser.add_argument("--method", default="chord", help="contact_method")
    parser.add_argument("--dashpot", default="predicted")
    parser.add_argument("--threads", type=int, default=1, help="(the hash is the same on any)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    scene = deem.Scene.load(shaken(args.out, args.dt))
    scene = scene.replace(contact_method=args.method, dashpot=args.dashpot)
    sim = deem.Simulation(scene, threads=args.threads)
    cpu = time.process_time()
    sim.run(args.steps * scene.dt, record_every=0.01, progress=False)
    cpu = time.process_time() - cpu
    state = sim.state()
    grains = [(p.x, p.y, p.angle) for p in state.particles]
    digest = hashlib.sha256(repr(grains).encode()).hexdigest()[:16]
    per = cpu / args.steps / len(grains) * 1e9
    print(f"{deem.__file__}: {per:.1f} ns per particle-step (CPU), state {digest}")


if __name__ == "__main__":
    main()
