"""Scenarios, gain schedules and closed-loop runs through the simulation library."""

import numpy as np
import pytest

import dualtrack as dt
from conftest import REPO


@pytest.fixture(scope="module")
def builtin():
    return dt.Scenario.builtin()


@pytest.fixture(scope="module")
def schedules(builtin):
    return {m: dt.gain_schedule(builtin, method=m) for m in ("continuous", "discrete")}


def test_builtin_is_the_papers_file(builtin):
    s = dt.Scenario.load(str(REPO / "scenarios" / "puma560_paper.toml"))
    assert (s.tf, s.rate_hz, s.controllers) == (builtin.tf, builtin.rate_hz, builtin.controllers)
    assert builtin.controllers == ["feedforward", "pd", "computed_torque", "optimal", "mpc"]


@pytest.mark.parametrize("method", ["continuous", "discrete"])
def test_schedule_shapes_and_nominal(builtin, schedules, method):
    g = schedules[method]
    ticks = round(builtin.tf * builtin.rate_hz)
    n = 6
    assert len(g) == ticks + 1
    np.testing.assert_allclose(g.t, np.arange(ticks + 1) / builtin.rate_hz, atol=1e-12)
    assert g.K1.shape == (ticks + 1, n, 2 * n)
    assert g.K2.shape[:2] == (ticks + 1, n)
    assert g.x0.shape == (ticks + 1, 2 * n) and g.tau0.shape == (ticks + 1, n)
    assert np.isfinite(g.K1).all() and np.isfinite(g.K2).all()
    # The nominal starts and ends at rest; tau0 = rnea of the control model at x0 with the
    # nominal acceleration, which is zero at both ends of the quintic.
    np.testing.assert_allclose(g.x0[0, n:], 0.0, atol=1e-12)
    np.testing.assert_allclose(g.x0[-1, n:], 0.0, atol=1e-12)


def test_continuous_and_discrete_gains_agree_away_from_tf(schedules):
    """At 1 kHz the ZOH discretization changes the gains little in mid-trajectory."""
    c, d = schedules["continuous"].K1, schedules["discrete"].K1
    mid = len(c) // 2
    rel = np.abs(c[mid] - d[mid]).max() / np.abs(c[mid]).max()
    assert 0 < rel < 0.05


def test_optimal_tracks_better_than_feedforward(builtin):
    d = builtin.disturbances[-1]
    opt = dt.simulate(builtin, "optimal", plant=0, disturbance=d)
    ff = dt.simulate(builtin, "feedforward", plant=0, disturbance=d)
    n = 6
    ticks = round(builtin.tf * builtin.rate_hz)
    assert opt["q"].shape == (ticks + 1, n) and opt["tau"].shape == (ticks, n)
    assert opt["diverged"] is None
    assert opt["final_position_error"] < 1e-3
    assert opt["rms_position_error"] < ff["rms_position_error"]
    # The initial state carries the disturbance along the scenario's direction.
    assert np.abs(opt["q"][0] - ff["q"][0]).max() == 0.0


def test_run_returns_every_case(builtin):
    s = dt.Scenario.load(str(REPO / "scenarios" / "ur5.toml"))
    runs = dt.run(s)
    assert len(runs) == len(s.plants) * len(s.disturbances) * len(s.controllers)
    assert {r["controller"] for r in runs} == set(s.controllers)
    for r in runs:
        assert r["t"].shape[0] == r["q"].shape[0] == r["v"].shape[0] == r["tau"].shape[0] + 1
