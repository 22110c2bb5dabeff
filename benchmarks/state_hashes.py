"""Hashes of the final states and record tables of a few scenes on 1 and 2 threads, to
compare two builds: ``.venv/bin/python benchmarks/state_hashes.py benchmarks`` in each
branch (docs/performance.md, "Kernel memory")."""

import hashlib
import sys

import numpy as np

sys.path.insert(0, sys.argv[1])  # the benchmarks folder of the build under test
import state_hash  # noqa: E402

import deem  # noqa: E402


def digest(sim, result) -> str:
    h = hashlib.sha256()
    flat = sim.state().to_flat()
    for key in sorted(flat):
        value = flat[key]
        if isinstance(value, np.ndarray):
            h.update(key.encode())
            h.update(np.ascontiguousarray(value).tobytes())
    for table in (result.steps, result.particles):
        for name in table.columns:
            h.update(name.encode())
            h.update(np.ascontiguousarray(table[name].to_numpy()).tobytes())
    return h.hexdigest()[:16]


def disks_only(scene):
    grains = [
        g
        if isinstance(g, deem.Disk)
        else deem.Disk(g.x, g.y, r=0.009, vx=g.vx, vy=g.vy, omega=g.omega)
        for g in scene.particles
    ]
    return grains


def big(rows: int, cols: int, ellipses: bool) -> deem.Scene:
    """A shaken box of rows x cols grains, in parallel on 2 threads."""
    rng = np.random.default_rng(5)
    grains = []
    for r in range(rows):
        for c in range(cols):
            x, y = 0.0125 + 0.025 * c, 0.0125 + 0.025 * r
            vx, vy, spin = rng.uniform(-0.3, 0.3, 3)
            if ellipses and (r * cols + c) % 3:
                angle = rng.uniform(0, 6.3)
                grains.append(deem.Ellipse(x, y, a=0.012, b=0.008, angle=angle, vx=vx, vy=vy))
            else:
                grains.append(deem.Disk(x, y, r=0.0124, vx=vx, vy=vy, omega=spin / 0.008))
    w = 0.025 * cols
    walls = [deem.Wall(), deem.Wall((0.0, 0.0), (1.0, 0.0)), deem.Wall((w, 0.0), (-1.0, 0.0))]
    base = state_hash.scene()
    return deem.Scene(
        particles=grains, walls=walls, material=base.material, dt=1e-4, excitation=base.excitation
    )


def main() -> None:
    mixed = state_hash.scene()
    scenes = {"mixed": mixed}
    import dataclasses

    scenes["disks"] = dataclasses.replace(mixed, particles=disks_only(mixed))
    scenes["disks_fluid"] = dataclasses.replace(scenes["disks"], fluid=deem.Fluid(thickness=0.2))
    scenes["mixed_fluid"] = dataclasses.replace(mixed, fluid=deem.Fluid(thickness=0.2))
    scenes["mixed_energy"] = dataclasses.replace(mixed, energy=True)
    scenes["big_disks"] = big(50, 50, False)
    scenes["big_mixed"] = big(25, 30, True)
    for name, scene in scenes.items():
        out = []
        for threads in (1, 2):
            sim = deem.Simulation(scene, threads=threads, check=False)
            result = sim.run(0.05, 0.005, particles_every=0.01, progress=False)
            out.append(digest(sim, result))
        print(name, out, flush=True)


if __name__ == "__main__":
    main()
