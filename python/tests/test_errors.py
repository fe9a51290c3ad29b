"""Bad input raises ValueError (OSError for files that cannot be read) with the Rust error's
one-line message; nothing crashes the interpreter."""

import numpy as np
import pytest

import dualtrack as dt
from conftest import REPO, ROBOTS

MODEL = dt.Model.puma560()
DATA = MODEL.create_data()
Z = np.zeros(6)


def test_wrong_length_names_the_argument():
    with pytest.raises(ValueError, match=r"^`q` has length 5, expected 6$"):
        dt.rnea(MODEL, DATA, np.zeros(5), Z, Z)
    with pytest.raises(ValueError, match=r"^`tau` has length 7, expected 6$"):
        dt.aba(MODEL, DATA, Z, Z, np.zeros(7))


def test_wrong_dimensions():
    with pytest.raises(ValueError, match=r"^`v` must be a 1-D array, got shape \[2, 3\]$"):
        dt.compute_rnea_derivatives(MODEL, DATA, Z, np.zeros((2, 3)), Z)
    with pytest.raises(ValueError, match=r"^`A` must have shape \(N, 6\), got \[4, 5\]$"):
        dt.rnea_batch(MODEL, np.zeros((4, 6)), np.zeros((4, 6)), np.zeros((4, 5)))
    with pytest.raises(ValueError, match="same number of rows, got 4, 3, 4"):
        dt.aba_batch(MODEL, np.zeros((4, 6)), np.zeros((3, 6)), np.zeros((4, 6)))


@pytest.mark.parametrize(
    "call",
    [
        lambda q: dt.rnea(MODEL, DATA, q, Z, Z),
        lambda q: dt.crba(MODEL, DATA, q),
        lambda q: dt.aba(MODEL, DATA, q, Z, Z),
        lambda q: dt.compute_rnea_derivatives(MODEL, DATA, q, Z, Z),
        lambda q: dt.compute_aba_derivatives(MODEL, DATA, q, Z, Z),
        lambda q: dt.compute_rnea_second_order_derivatives(MODEL, DATA, q, Z, Z),
    ],
)
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_input(call, bad):
    q = np.zeros(6)
    q[2] = bad
    with pytest.raises(ValueError, match=r"^`q\[2\]` is not finite$"):
        call(q)


def test_batch_error_names_the_first_failing_point():
    q = np.zeros((100, 6))
    q[70, 1] = np.nan
    q[40, 0] = np.inf
    with pytest.raises(ValueError, match=r"^point 40: `q\[0\]` is not finite$"):
        dt.rnea_batch(MODEL, q, np.zeros_like(q), np.zeros_like(q))


def test_data_of_another_model():
    other = dt.Model.puma560().create_data()
    with pytest.raises(ValueError, match="created by another model"):
        dt.rnea(MODEL, other, Z, Z, Z)


def test_missing_urdf_is_an_os_error(tmp_path):
    with pytest.raises(OSError, match="cannot read model file"):
        dt.Model.from_urdf(str(tmp_path / "missing.urdf"))


def test_bad_urdf_is_a_value_error(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(ValueError, match="URDF parse error"):
        dt.Model.from_urdf(str(bad))
    with pytest.raises(ValueError, match="gravity"):
        dt.Model.from_urdf(str(ROBOTS / "ur5.urdf"), gravity=(0.0, 0.0, float("nan")))


def test_scenario_errors(tmp_path):
    with pytest.raises(OSError, match="missing.toml"):
        dt.Scenario.load(str(tmp_path / "missing.toml"))
    bad = tmp_path / "bad.toml"
    bad.write_text("not = [valid")
    with pytest.raises(ValueError, match="cannot parse scenario"):
        dt.Scenario.load(str(bad))
    with pytest.raises(ValueError, match='method must be "continuous" or "discrete"'):
        dt.gain_schedule(dt.Scenario.builtin(), method="newton")
    with pytest.raises(ValueError, match="no controller named"):
        dt.simulate(dt.Scenario.builtin(), "nonesuch")
    assert (REPO / "scenarios" / "ur5.toml").is_file()


def test_parse_errors_name_the_file_and_place(tmp_path):
    """The typed `SimError::Parse` (file, line, column) as one line, from a file and from text."""
    bad = tmp_path / "bad.toml"
    bad.write_text('[robot]\nname = "puma560"\nno_such_key = 1\n')
    with pytest.raises(ValueError) as e:
        dt.Scenario.load(str(bad))
    msg = str(e.value)
    assert msg.startswith(f"cannot parse scenario: {bad}: line 3, column "), msg
    assert "no_such_key" in msg and "\n" not in msg
    with pytest.raises(ValueError, match=r"^cannot parse scenario: line 3, column \d+.*no_such_key"):
        dt.Scenario.from_toml(bad.read_text())
