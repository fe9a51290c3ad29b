"""Per-call `rnea` from Python, dualtrack against Pinocchio's `pin.rnea`, and `rnea_batch` on
10^4 points against a Python loop over `pin.rnea`, on the same URDF files, in one sitting.

Run with a Python that has both packages, e.g. Pinocchio's benchmark venv with the dualtrack
package on the path (BENCHMARKS.md gives the exact commands):

    PYTHONPATH=DIR ~/.cache/pinocchio-bench/venv/bin/python python/benches/rnea_vs_pinocchio.py

Prints a markdown table. Each figure is the smallest over ROUNDS rounds (the two sides
interleaved in each) of the median over REPEATS repeats: the shared host drifts.
"""

import os
import statistics
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

import dualtrack as dt

REPO = Path(__file__).resolve().parents[2]
URDFS = {
    "puma560": REPO / "crates" / "puma560" / "urdf" / "puma560.urdf",
    "ur5": REPO.parent / "shared" / "robots" / "ur5.urdf",
    "panda": REPO.parent / "shared" / "robots" / "panda.urdf",
}
CALLS = int(os.environ.get("CALLS", "20000"))
REPEATS = int(os.environ.get("REPEATS", "7"))
ROUNDS = int(os.environ.get("ROUNDS", "3"))
BATCH = 10_000


def median_ns(fn, calls):
    """Median over REPEATS of the time per call of `fn(calls)` (which loops `calls` times)."""
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter_ns()
        fn(calls)
        times.append((time.perf_counter_ns() - start) / calls)
    return statistics.median(times)


def bench(name, path):
    pmodel = pin.buildModelFromUrdf(str(path))
    pdata = pmodel.createData()
    model = dt.Model.from_urdf(str(path))
    data = model.create_data()
    n = model.nv
    assert pmodel.nv == n
    rng = np.random.default_rng(0)
    q, v, a = rng.uniform(-1, 1, (3, n))
    # Same model, same numbers: the comparison is of equal work.
    diff = np.abs(dt.rnea(model, data, q, v, a) - pin.rnea(pmodel, pdata, q, v, a)).max()
    assert diff < 1e-9, f"{name}: dualtrack and Pinocchio differ by {diff:e}"

    def ours(calls):
        for _ in range(calls):
            dt.rnea(model, data, q, v, a)

    def theirs(calls):
        for _ in range(calls):
            pin.rnea(pmodel, pdata, q, v, a)

    Q, V, A = rng.uniform(-1, 1, (3, BATCH, n))

    def batch(_):
        dt.rnea_batch(model, Q, V, A)

    def loop(_):
        for k in range(BATCH):
            pin.rnea(pmodel, pdata, Q[k], V[k], A[k])

    best = [float("inf")] * 4
    for _ in range(ROUNDS):
        figures = [
            median_ns(ours, CALLS),
            median_ns(theirs, CALLS),
            median_ns(batch, 1) / 1e6,
            median_ns(loop, 1) / 1e6,
        ]
        best = [min(b, f) for b, f in zip(best, figures)]
    return (name, n, *best)


def main():
    print(f"pinocchio {pin.__version__}, numpy {np.__version__}, {os.cpu_count()} CPUs")
    print(
        "| model | n | dt.rnea ns | pin.rnea ns | ratio | dt.rnea_batch 1e4 ms "
        "| pin.rnea loop 1e4 ms | speed-up |"
    )
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, path in URDFS.items():
        name, n, so, sp, bo, bp = bench(name, path)
        print(
            f"| {name} | {n} | {so:.0f} | {sp:.0f} | {so / sp:.2f} | {bo:.2f} | {bp:.2f} "
            f"| {bp / bo:.1f}x |"
        )


if __name__ == "__main__":
    main()
