"""The batch forms give the single calls' values, point by point, on every arm."""

import numpy as np
import pytest

import dualtrack as dt
from conftest import ROBOTS


def models():
    return {
        "puma560": dt.Model.puma560(armature=True, friction=True),
        "ur5": dt.Model.from_urdf(str(ROBOTS / "ur5.urdf")),
        "panda": dt.Model.from_urdf(str(ROBOTS / "panda.urdf")),
    }


MODELS = models()


def states(model, count, seed):
    rng = np.random.default_rng(seed)
    n = model.nv
    lo = np.maximum(model.lower_limits, -3.0)
    hi = np.minimum(model.upper_limits, 3.0)
    q = rng.uniform(lo, hi, (count, n))
    return q, rng.uniform(-2, 2, (count, n)), rng.uniform(-2, 2, (count, n))


@pytest.mark.parametrize("name", MODELS)
def test_rnea_and_aba_batch_equal_the_single_calls(name):
    model = MODELS[name]
    data = model.create_data()
    # More points than one rayon task takes, so the batch really splits.
    q, v, a = states(model, 300, 1)
    tau = dt.rnea_batch(model, q, v, a)
    assert tau.shape == q.shape
    # Four states per pass of the batch kernel: the single call's torques up to the order of
    # a few sums.
    for k in range(len(q)):
        np.testing.assert_allclose(
            tau[k], dt.rnea(model, data, q[k], v[k], a[k]), rtol=1e-12, atol=1e-12
        )
    ddq = dt.aba_batch(model, q, v, tau)
    for k in range(len(q)):
        np.testing.assert_array_equal(ddq[k], dt.aba(model, data, q[k], v[k], tau[k]))


@pytest.mark.parametrize("name", MODELS)
def test_derivative_batches_equal_the_single_calls(name):
    model = MODELS[name]
    data = model.create_data()
    n = model.nv
    q, v, a = states(model, 100, 2)
    batch = dt.compute_rnea_derivatives_batch(model, q, v, a)
    assert [b.shape for b in batch] == [(100, n, n)] * 3
    tau = dt.rnea_batch(model, q, v, a)
    fwd = dt.compute_aba_derivatives_batch(model, q, v, tau)
    for k in range(len(q)):
        for got, want in zip(batch, dt.compute_rnea_derivatives(model, data, q[k], v[k], a[k])):
            np.testing.assert_array_equal(got[k], want)
        for got, want in zip(fwd, dt.compute_aba_derivatives(model, data, q[k], v[k], tau[k])):
            np.testing.assert_array_equal(got[k], want)


def test_empty_batch():
    model = MODELS["ur5"]
    e = np.zeros((0, 6))
    assert dt.rnea_batch(model, e, e, e).shape == (0, 6)
    assert dt.compute_rnea_derivatives_batch(model, e, e, e)[0].shape == (0, 6, 6)


def test_non_contiguous_and_integer_inputs_are_converted():
    model = MODELS["ur5"]
    data = model.create_data()
    q, v, a = states(model, 4, 3)
    wide = np.zeros((4, 12))
    wide[:, ::2] = q
    strided = wide[:, ::2]
    assert not strided.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(dt.rnea_batch(model, strided, v, a), dt.rnea_batch(model, q, v, a))
    np.testing.assert_array_equal(
        dt.rnea(model, data, wide[0, ::2], v[0], a[0]), dt.rnea(model, data, q[0], v[0], a[0])
    )
    zero = [0, 0, 0, 0, 0, 0]
    np.testing.assert_array_equal(
        dt.rnea(model, data, zero, zero, zero), dt.rnea(model, data, np.zeros(6), np.zeros(6), np.zeros(6))
    )
