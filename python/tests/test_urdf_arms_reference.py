"""Every dynamics function on the UR5 and the Panda (URDF files of example-robot-data) against
the Pinocchio 4.1.0 values of ../shared/robots."""

import numpy as np
import pytest

import dualtrack as dt
from conftest import ROBOTS, arm_points, assert_close, assert_close_to_max

ARMS = ["ur5", "panda"]


@pytest.fixture(scope="module", params=ARMS)
def arm(request):
    ref = arm_points(request.param)
    model = dt.Model.from_urdf(str(ROBOTS / ref["urdf"]), gravity=tuple(ref["gravity"]))
    return model, model.create_data(), ref


def test_joints_in_pinocchio_order(arm):
    model, _, ref = arm
    assert model.nq == model.nv == ref["dof"]
    assert model.joint_names == ref["joint_names"]
    assert model.lower_limits.shape == model.upper_limits.shape == (ref["dof"],)
    assert np.all(model.lower_limits <= model.upper_limits)
    assert np.all(model.effort_limits > 0)


def test_rnea_gravity_and_coriolis(arm):
    model, data, ref = arm
    zero = np.zeros(model.nv)
    for p in ref["points"]:
        assert_close(dt.rnea(model, data, p["q"], p["qd"], p["qdd"]), p["tau"], p["label"])
        assert_close(dt.rnea(model, data, p["q"], zero, zero), p["g"], p["label"] + " g")
        # c = C(q, qd) qd: rnea(q, qd, 0) - g.
        c = dt.rnea(model, data, p["q"], p["qd"], zero) - np.asarray(p["g"])
        assert_close(c, p["c"], p["label"] + " c")


def test_crba(arm):
    model, data, ref = arm
    for p in ref["points"]:
        assert_close(dt.crba(model, data, p["q"]), p["M"], p["label"])


def test_aba(arm):
    model, data, ref = arm
    for p in ref["points"]:
        assert_close_to_max(dt.aba(model, data, p["q"], p["qd"], p["tau"]), p["qdd"], p["label"])


def test_rnea_derivatives(arm):
    model, data, ref = arm
    for p in ref["points"]:
        dq, dv, da = dt.compute_rnea_derivatives(model, data, p["q"], p["qd"], p["qdd"])
        assert_close(dq, p["dtau_dq"], p["label"] + " dtau_dq")
        assert_close(dv, p["dtau_dqd"], p["label"] + " dtau_dqd")
        assert_close(da, p["M"], p["label"] + " dtau_da")


def test_aba_derivatives(arm):
    model, data, ref = arm
    for p in ref["points"]:
        dq, dv, dtau = dt.compute_aba_derivatives(model, data, p["q"], p["qd"], p["tau"])
        assert_close_to_max(dq, p["ddq_dq"], p["label"] + " ddq_dq")
        assert_close_to_max(dv, p["ddq_dqd"], p["label"] + " ddq_dqd")
        assert_close_to_max(dtau, p["Minv"], p["label"] + " Minv")


def test_second_order_derivatives(arm):
    model, data, ref = arm
    n = model.nv
    for p in ref["points"]:
        so = p["second_order"]
        out = dt.compute_rnea_second_order_derivatives(model, data, p["q"], p["qd"], p["qdd"])
        for got, key in zip(out, ["d2tau_dq2", "d2tau_dq_dqd", "d2tau_dqd2", "dM_dq"]):
            assert got.shape == (n, n, n)
            assert_close(got, so[key], f"{p['label']} {key}")


def test_urdf_friction_only_when_asked():
    """The Panda's URDF has joint damping: with friction=True rnea adds it, by default (as in
    Pinocchio) it does not."""
    ref = arm_points("panda")
    path = str(ROBOTS / "panda.urdf")
    rigid, damped = dt.Model.from_urdf(path), dt.Model.from_urdf(path, friction=True)
    p = ref["points"][0]
    args = (p["q"], p["qd"], p["qdd"])
    assert_close(dt.rnea(rigid, rigid.create_data(), *args), p["tau"], "rigid")
    extra = dt.rnea(damped, damped.create_data(), *args) - np.asarray(p["tau"])
    assert np.abs(extra).max() > 1e-3
