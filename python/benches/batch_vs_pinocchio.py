"""Every batch form on 10^4 states against a Python loop over the Pinocchio function of the same
quantity (`rnea`, `aba`, `computeRNEADerivatives`), on the same URDF files.

    PYTHONPATH=DIR ~/.cache/pinocchio-bench/venv/bin/python python/benches/batch_vs_pinocchio.py

Prints one line per model: ours / the loop, each the smallest of a few repeats.
"""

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
BATCH = 10_000


def best(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    for name, path in URDFS.items():
        model = dt.Model.from_urdf(str(path))
        pmodel = pin.buildModelFromUrdf(str(path))
        pdata = pmodel.createData()
        rng = np.random.default_rng(0)
        Q, V, A = rng.uniform(-1, 1, (3, BATCH, model.nv))
        T = dt.rnea_batch(model, Q, V, A)

        def loop(f, third):
            def run():
                for k in range(BATCH):
                    f(pmodel, pdata, Q[k], V[k], third[k])

            return run

        cells = []
        for label, ours, theirs in [
            ("rnea_batch", lambda: dt.rnea_batch(model, Q, V, A), loop(pin.rnea, A)),
            ("aba_batch", lambda: dt.aba_batch(model, Q, V, T), loop(pin.aba, T)),
            (
                "compute_rnea_derivatives_batch",
                lambda: dt.compute_rnea_derivatives_batch(model, Q, V, A),
                loop(pin.computeRNEADerivatives, A),
            ),
        ]:
            o, t = best(ours, 7), best(theirs, 3)
            cells.append(f"{label} {o * 1e3:.2f} / {t * 1e3:.2f} ms = {t / o:.1f}x")
        print(f"{name}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
