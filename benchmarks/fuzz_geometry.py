"""Contact geometry fuzzing at scale (issue 7): millions of random pairs through
`deem.geometry.contact_batch`, every result checked by `deem.testing.contact_violations`.

Pairs are drawn as by `deem.testing.contact_pairs` (vectorised here): minor semi-axes
1e-6 to 1e6 m, the two within 1e4 of each other, aspect ratios 1 to 1000, centers up to
1e6 m from the origin, any orientation, the second shape at 0 to 1.1 times the reach
along a random direction, a third of them within 1e-15..1e-3 of tangency.

    nice -n 10 .venv/bin/python benchmarks/fuzz_geometry.py --pairs 1000000 --seed 1

prints, per combination of kinds, the pairs tested, how many touch, are contained or
cross four times, and the violations by invariant (docs/robustness.md has the last run).
"""

from __future__ import annotations

import argparse
import time as clock

import numpy as np

from deem.geometry import contact_batch
from deem.testing import _support, contact_violations

COMBINATIONS = (
    ("ellipse", "ellipse"),
    ("ellipse", "disk"),
    ("disk", "ellipse"),
    ("disk", "disk"),
    ("ellipse", "wall"),
    ("disk", "wall"),
)


def _shapes(rng: np.random.Generator, kind: str, centre: np.ndarray, size: np.ndarray):
    n = size.size
    if kind == "disk":
        return np.column_stack([centre, size])
    aspect = 10.0 ** rng.uniform(0.0, 3.0, n)
    angle = np.where(rng.random(n) < 0.1, 0.0, rng.uniform(-1e3, 1e3, n))
    return np.column_stack([centre, size * aspect, size, angle])


def draw(rng: np.random.Generator, p_kind: str, q_kind: str, n: int):
    """``n`` pairs of ``p_kind`` against ``q_kind``, as `contact_batch` rows."""
    size = 10.0 ** rng.uniform(-6.0, 6.0, n)
    far = np.where(rng.random(n) < 0.3, 0.0, rng.uniform(-1e6, 1e6, n))
    centre = np.column_stack([far, rng.uniform(-1.0, 1.0, n) * far])
    p = _shapes(rng, p_kind, centre, size)
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    u = np.column_stack([np.cos(phi), np.sin(phi)])
    offset = 10.0 ** rng.uniform(-15.0, -3.0, n)
    which = rng.integers(0, 3, n)
    reach = np.select(
        [which == 0, which == 1], [rng.uniform(0.0, 1.1, n), 1.0 + offset], 1.0 - offset
    )
    if q_kind == "wall":
        length = 10.0 ** rng.uniform(-6.0, 6.0, n)
        point = centre - (_support(p_kind, p, -u) * reach)[:, None] * u
        return p, np.column_stack([point, u * length[:, None]])
    q = _shapes(rng, q_kind, centre, size * 10.0 ** rng.uniform(-4.0, 4.0, n))
    distance = _support(p_kind, p, u) + _support(q_kind, q, -u)
    q[:, :2] = centre + (reach * distance)[:, None] * u
    return p, q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pairs", type=int, default=1_000_000, help="per combination of kinds")
    parser.add_argument("--batch", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    total = 0
    started = clock.perf_counter()
    print("| p | q | pairs | touching | contained | four crossings | violations |")
    print("|---|---|---:|---:|---:|---:|---|")
    for p_kind, q_kind in COMBINATIONS:
        counts = {"touching": 0, "contained": 0, "four": 0}
        bad: dict[str, int] = {}
        examples = []
        done = 0
        while done < args.pairs:
            n = min(args.batch, args.pairs - done)
            p, q = draw(rng, p_kind, q_kind, n)
            res = contact_batch(p_kind, p, q_kind, q)
            counts["touching"] += int((res.status == 1).sum())
            counts["contained"] += int((res.status == 2).sum())
            counts["four"] += int((res.crossings == 4).sum())
            for name, rows in contact_violations(p_kind, p, q_kind, q).items():
                bad[name] = bad.get(name, 0) + rows.size
                if len(examples) < 3:
                    examples.append((name, p[rows[0]].tolist(), q[rows[0]].tolist()))
            done += n
        total += done
        text = ", ".join(f"{k} {v}" for k, v in bad.items()) or "none"
        print(
            f"| {p_kind} | {q_kind} | {done:,} | {counts['touching']:,} | "
            f"{counts['contained']:,} | {counts['four']:,} | {text} |",
            flush=True,
        )
        for example in examples:
            print("   example:", example, flush=True)
    print(f"{total:,} pairs in {clock.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
