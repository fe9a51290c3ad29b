"""Every dynamics function on the PUMA-560 against the Robotics Toolbox and Pinocchio values
of ../shared/reference (rigid model unless the field says otherwise)."""

import numpy as np
import pytest

import dualtrack as dt
from conftest import assert_close, assert_close_to_max

RIGID = dt.Model.puma560(armature=False, friction=False)


def points(vectors):
    return vectors["points"]


def test_model_attributes_match_the_model_file(puma_model_file):
    m = dt.Model.puma560()
    assert (m.nq, m.nv) == (6, 6)
    assert len(m.joint_names) == 6
    qlim = np.array([link["qlim"] for link in puma_model_file["links"]])
    assert_close(m.lower_limits, qlim[:, 0], "lower limits")
    assert_close(m.upper_limits, qlim[:, 1], "upper limits")
    # Armstrong, Khatib & Burdick (1986), as the Rust crate.
    assert_close(m.effort_limits, [97.6, 186.4, 89.4, 24.2, 20.1, 21.3], "effort limits")
    assert m.gravity == (0.0, 0.0, -9.81)


def test_rnea_rigid_full_and_gravity(puma_vectors):
    full = dt.Model.puma560(armature=True, friction=True)
    d_rigid, d_full = RIGID.create_data(), full.create_data()
    zero = np.zeros(6)
    for p in points(puma_vectors):
        q, qd, qdd = (np.array(p[k]) for k in ("q", "qd", "qdd"))
        assert_close(dt.rnea(RIGID, d_rigid, q, qd, qdd), p["tau_rigid"], p["label"])
        assert_close(dt.rnea(full, d_full, q, qd, qdd), p["tau_full"], p["label"])
        assert_close(dt.rnea(RIGID, d_rigid, q, zero, zero), p["g"], p["label"] + " g")


def test_crba_rigid_and_with_armature(puma_vectors):
    arm = dt.Model.puma560(armature=True, friction=False)
    d_rigid, d_arm = RIGID.create_data(), arm.create_data()
    for p in points(puma_vectors):
        q = np.array(p["q"])
        m = dt.crba(RIGID, d_rigid, q)
        assert_close(m, p["M_rigid"], p["label"])
        assert_close(m, m.T, p["label"] + " symmetric")
        assert_close(dt.crba(arm, d_arm, q), p["M_full"], p["label"] + " armature")


def test_aba_inverts_rnea(puma_vectors):
    data = RIGID.create_data()
    for p in points(puma_vectors):
        ddq = dt.aba(RIGID, data, p["q"], p["qd"], p["tau_rigid"])
        assert_close_to_max(ddq, p["qdd"], p["label"])


def test_rnea_derivatives(puma_vectors):
    data = RIGID.create_data()
    for p in points(puma_vectors):
        dq, dv, da = dt.compute_rnea_derivatives(RIGID, data, p["q"], p["qd"], p["qdd"])
        assert_close(dq, p["dtau_dq"], p["label"] + " dtau_dq")
        assert_close(dv, p["dtau_dqd"], p["label"] + " dtau_dqd")
        assert_close(da, p["dtau_dqdd"], p["label"] + " dtau_dqdd")


def test_aba_derivatives(puma_vectors):
    data = RIGID.create_data()
    for p in points(puma_vectors):
        dq, dv, dtau = dt.compute_aba_derivatives(RIGID, data, p["q"], p["qd"], p["tau_rigid"])
        assert_close_to_max(dq, p["ddq_dq"], p["label"] + " ddq_dq")
        assert_close_to_max(dv, p["ddq_dqd"], p["label"] + " ddq_dqd")
        assert_close_to_max(dtau, p["Minv"], p["label"] + " Minv")


def test_second_order_derivatives(puma_vectors):
    data = RIGID.create_data()
    labelled = [p for p in points(puma_vectors) if p.get("second_order")]
    assert len(labelled) == len(puma_vectors["points_with_second_order"]) == 5
    for p in labelled:
        so = p["second_order"]
        dqq, dqv, dvv, dm = dt.compute_rnea_second_order_derivatives(
            RIGID, data, p["q"], p["qd"], p["qdd"]
        )
        assert dqq.shape == (6, 6, 6)
        assert_close(dqq, so["d2tau_dq2"], p["label"] + " d2tau_dq2")
        assert_close(dqv, so["d2tau_dq_dqd"], p["label"] + " d2tau_dq_dqd")
        assert_close(dvv, so["d2tau_dqd2"], p["label"] + " d2tau_dqd2")
        assert_close(dm, so["dM_dq"], p["label"] + " dM_dq")


@pytest.mark.parametrize("armature", [False, True])
def test_second_order_dm_dq_is_the_derivative_of_crba(armature):
    """dM_dq[i, j, k] = dM_ij / dq_k: the index order checked by central differences of crba
    (also with armature, which the reference file has no tensor for)."""
    m = dt.Model.puma560(armature=armature)
    data = m.create_data()
    rng = np.random.default_rng(3)
    q, v, a = rng.uniform(-1, 1, (3, 6))
    dm = dt.compute_rnea_second_order_derivatives(m, data, q, v, a)[3]
    h = 1e-6
    for k in range(6):
        e = np.zeros(6)
        e[k] = h
        fd = (dt.crba(m, data, q + e) - dt.crba(m, data, q - e)) / (2 * h)
        np.testing.assert_allclose(dm[:, :, k], fd, atol=1e-7)
