"""The box-DDP solver of crates/ocp through `solve_box_ddp`: the returned trajectory is the
model's semi-implicit Euler rollout of the returned controls (checked here with `aba`), the
reported cost is the cost of that trajectory (recomputed here from the weights), no control
leaves its box, the KKT residual vanishes, and bad input is a ValueError."""

import numpy as np
import pytest

import dualtrack as dt

N, DT = 40, 0.01


@pytest.fixture(scope="module")
def arm():
    return dt.Model.puma560()


def problem(model, limit_scale):
    """From rest at zero to a configuration reached early: the reference jumps, so the
    unconstrained optimum wants more torque than a scaled-down box allows."""
    n = model.nv
    target = np.array([0.4, -0.3, 0.5, 0.2, -0.2, 0.3])
    data = model.create_data()
    hold = dt.rnea(model, data, target, np.zeros(n), np.zeros(n))
    x_ref = np.tile(np.concatenate([target, np.zeros(n)]), (N + 1, 1))
    u_ref = np.tile(hold, (N, 1))
    limits = limit_scale * np.asarray(model.effort_limits)
    return dict(
        x0=np.zeros(2 * n),
        x_ref=x_ref,
        u_ref=u_ref,
        dt=DT,
        q=np.concatenate([np.full(n, 100.0), np.full(n, 1.0)]),
        r=np.full(n, 1e-3),
        qf=np.diag(np.concatenate([np.full(n, 1000.0), np.full(n, 10.0)])),
        lower=-limits,
        upper=limits,
    )


def rollout(model, x0, us):
    """The semi-implicit Euler step of `ocp::EulerArm`: v' = v + dt aba(q, v, u), q' = q + dt v'."""
    n = model.nv
    data = model.create_data()
    xs = [np.asarray(x0, dtype=float)]
    for u in us:
        q, v = xs[-1][:n], xs[-1][n:]
        v1 = v + DT * dt.aba(model, data, q, v, u)
        xs.append(np.concatenate([q + DT * v1, v1]))
    return np.array(xs)


def cost(p, xs, us):
    q = np.diag(p["q"]) if np.ndim(p["q"]) == 1 else p["q"]
    r = np.diag(p["r"]) if np.ndim(p["r"]) == 1 else p["r"]
    dx, du = xs - p["x_ref"], us - p["u_ref"]
    running = 0.5 * DT * (np.einsum("ki,ij,kj->", dx[:-1], q, dx[:-1]) + np.einsum("ki,ij,kj->", du, r, du))
    return running + 0.5 * dx[-1] @ p["qf"] @ dx[-1]


@pytest.mark.parametrize("scale", [1.0, 0.15])
def test_solution_is_the_rollout_within_the_box_and_optimal(arm, scale):
    p = problem(arm, scale)
    s = dt.solve_box_ddp(arm, **p, max_iter=200)
    n = arm.nv
    assert s["xs"].shape == (N + 1, 2 * n) and s["us"].shape == (N, n)
    assert s["gains"].shape == (N, n, 2 * n)
    assert s["status"] == "converged", s
    # Limits never exceeded.
    assert (s["us"] >= p["lower"]).all() and (s["us"] <= p["upper"]).all()
    assert s["bound_excess"] == 0.0
    if scale < 1.0:
        assert s["active"] > 0, "the scaled-down box should bind"
    assert s["min_multiplier"] >= -1e-9 * max(1.0, s["gradient_scale"])
    assert s["kkt_residual"] <= 1e-6 * max(1.0, s["gradient_scale"]), s
    np.testing.assert_allclose(s["xs"], rollout(arm, p["x0"], s["us"]), rtol=0, atol=1e-9)
    assert s["cost"] == pytest.approx(cost(p, s["xs"], s["us"]), rel=1e-9)
    assert np.isfinite(s["gains"]).all()


def test_box_binds_and_costs_more(arm):
    free = dt.solve_box_ddp(arm, **problem(arm, 1.0))
    tight = dt.solve_box_ddp(arm, **problem(arm, 0.15))
    assert tight["cost"] > free["cost"]
    assert np.abs(free["us"]).max() > 0.15 * np.max(arm.effort_limits)


def test_terminal_constraint_reaches_the_target(arm):
    s = dt.solve_box_ddp(arm, **problem(arm, 1.0), terminal_tol=1e-6, max_iter=200)
    assert s["status"] == "converged" and s["outer"] >= 1
    assert s["terminal_error"] <= 1e-6
    target = problem(arm, 1.0)["x_ref"][-1]
    assert np.abs(s["xs"][-1] - target).max() <= 1e-6


def test_warm_start_and_default_limits(arm):
    p = problem(arm, 1.0)
    del p["lower"], p["upper"]
    first = dt.solve_box_ddp(arm, **p)
    again = dt.solve_box_ddp(arm, **p, us_init=first["us"])
    assert again["iterations"] <= first["iterations"]
    assert again["cost"] == pytest.approx(first["cost"], rel=1e-6)
    limits = np.asarray(arm.effort_limits)
    assert (np.abs(first["us"]) <= limits).all()


def test_bad_input_is_a_value_error(arm):
    p = problem(arm, 1.0)
    with pytest.raises(ValueError, match="one row more than `u_ref`"):
        dt.solve_box_ddp(arm, **{**p, "x_ref": p["x_ref"][:-1]})
    with pytest.raises(ValueError, match=r"^`x0` has length 5, expected 12$"):
        dt.solve_box_ddp(arm, **{**p, "x0": np.zeros(5)})
    with pytest.raises(ValueError, match="`q` has length 6, expected 12"):
        dt.solve_box_ddp(arm, **{**p, "q": np.ones(6)})
    with pytest.raises(ValueError):
        dt.solve_box_ddp(arm, **{**p, "lower": p["upper"], "upper": p["lower"]})
    with pytest.raises(ValueError):
        dt.solve_box_ddp(arm, **{**p, "dt": -0.01})
    with pytest.raises(ValueError):
        dt.solve_box_ddp(arm, **{**p, "r": np.zeros(6)})


def test_mpc_scenario_stays_within_the_limits():
    """`kind = "mpc"` through `simulate`, as crates/sim/tests/mpc.rs runs it: the hardest case
    of scenarios/puma560_limits.toml (every model error, the start 1 rad off, the drive
    clipping at the limits)."""
    from conftest import REPO

    s = dt.Scenario.load(str(REPO / "scenarios" / "puma560_limits.toml"))
    assert "mpc" in s.controllers
    plant = s.plants.index("all_errors")
    r = dt.simulate(s, "mpc", plant=plant, disturbance=1.0)
    assert r["diverged"] is None, r["diverged"]
    assert r["saturated_samples"] == 0
    assert (r["peak_torque_ratio"] <= 1.0).all()
    assert r["final_position_error"] < 1e-3
    limits = np.asarray(dt.Model.puma560().effort_limits)
    assert (np.abs(r["tau"]) <= limits * (1 + 1e-12)).all()
