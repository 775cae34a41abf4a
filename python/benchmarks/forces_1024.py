"""Energy and forces of the paper's 1024-cell tissue from Python, timed as criterion times the
same call in Rust (`cargo bench --bench forces -- forces/1024`: a 32 × 32 honeycomb, h0 = 1.5,
jitter 0.05, seed 1, k_p = 10, k_V = 100, q_a0 = 3.81).

Prints the median over `--repeats` batches of the time per call of `Model.evaluate` (energy,
energy per term and the force array), `Model.forces` and `Model.energy`.

Usage: python forces_1024.py [--repeats 30] [--number 2000]
"""

from __future__ import annotations

import argparse
import statistics
import timeit

import monolayer as ml


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--number", type=int, default=2000)
    args = parser.parse_args()
    tissue = ml.Tissue.honeycomb(32, 32, h0=1.5, jitter=0.05, seed=1)
    model = ml.Model(qa0=3.81, kp=10.0, kv=100.0)
    for name, call in [
        ("evaluate", lambda: model.evaluate(tissue)),
        ("forces", lambda: model.forces(tissue)),
        ("energy", lambda: model.energy(tissue)),
    ]:
        call()
        times = timeit.repeat(call, repeat=args.repeats, number=args.number)
        per_call = [t / args.number * 1e6 for t in times]
        print(f"{name:<9} median {statistics.median(per_call):8.2f} µs  (min {min(per_call):.2f}, {args.repeats} × {args.number} calls)")


if __name__ == "__main__":
    main()
