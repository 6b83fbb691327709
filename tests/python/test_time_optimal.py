"""The closed-form transfer and collocation from Python, against the hand-checked table of the
C++ tests and the `mast mintime` command on the same inputs."""
import math
import threading

import numpy as np
import pytest

import mast

R2, R15, R3, R11, R95, H = map(math.sqrt, (2.0, 1.5, 3.0, 1.1, 9.5, 0.5))
# (x0, v0, xf, vf, a) -> (T, t_switch, sign, peak): tests/solvers/test_time_optimal_closed_form.cpp
TABLE = [
    ((1, 0, 0, 0, 2), (R2, R2 / 2, -1, -R2)),
    ((0, 1, 0, 0, 1), (1 + R2, 1 + H, -1, -H)),
    ((-0.5, 1, 0, 0, 1), (1, 1, -1, 0)),
    ((0, 0, 1, 1, 1), (2 * R15 - 1, R15, 1, R15)),
    ((0, 2, 1.4, 1, 1), (2 * R11 + 3, R11 + 2, -1, -R11)),
    ((5, -3, -1, 2, 0.5), ((2 * R95 - 1) / 0.5, (R95 - 3) / 0.5, -1, -R95)),
    ((3, 0, 3, 0, 1), (0, 0, 0, 0)),
]


def test_version_is_the_programs(mast_cli):
    assert mast_cli("--version").stdout.split()[1] == mast.__version__


@pytest.mark.parametrize("case,expected", TABLE)
def test_scalar_cases_match_the_hand_checked_table(case, expected):
    p = mast.time_optimal_transfer(*case)
    assert p["duration_s"] == pytest.approx(expected[0], abs=1e-12)
    assert p["switch_time_s"] == pytest.approx(expected[1], abs=1e-12)
    assert p["first_sign"] == expected[2]
    assert p["peak_velocity_mps"] == pytest.approx(expected[3], abs=1e-12)
    assert isinstance(p["duration_s"], float)


def test_arrays_broadcast_and_equal_the_scalar_calls():
    rng = np.random.default_rng(7)
    x0 = rng.uniform(-5, 5, (40, 3))
    v0 = rng.uniform(-3, 3, (40, 3))
    a = np.array([0.5, 1.0, 2.0])  # broadcast along the last axis
    out = mast.time_optimal_transfer(x0, v0, 0.0, 0.0, a)
    assert out["duration_s"].shape == (40, 3)
    for i in range(40):
        for j in range(3):
            s = mast.time_optimal_transfer(x0[i, j], v0[i, j], 0.0, 0.0, a[j])
            for key, value in s.items():
                assert out[key][i, j] == value, key


def test_closed_form_equals_the_cli(mast_cli):
    for case, _ in TABLE[:5]:
        x0, v0, xf, vf, a = case
        cli = mast_cli.json("mintime", "--from", f"{x0},{v0}", "--to", f"{xf},{vf}", "--umax", a, "--json")
        p = mast.time_optimal_transfer(*case)
        assert p["duration_s"] == pytest.approx(cli["duration"], rel=1e-15, abs=1e-15)
        assert p["switch_time_s"] == pytest.approx(cli["switch_time"], rel=1e-15, abs=1e-15)
        assert p["first_sign"] == cli["u_first"]


def test_bad_inputs_raise_value_error_naming_the_case_and_quantity():
    with pytest.raises(ValueError, match=r"case 2: .*a.*-1"):
        mast.time_optimal_transfer([0, 0, 0], [0, 0, 0], [1, 1, 1], [0, 0, 0], [1, 1, -1])
    with pytest.raises(ValueError, match="case 0: .*x0"):
        mast.time_optimal_transfer(float("nan"), 0, 1, 0, 1)
    with pytest.raises(ValueError, match="shape mismatch|broadcast"):
        mast.time_optimal_transfer([0, 1], [0, 1, 2], 0, 0, 1)


@pytest.mark.parametrize("scheme", ["trapezoidal", "hermite-simpson"])
def test_collocation_converges_to_the_closed_form_and_equals_the_cli(mast_cli, scheme):
    r = mast.min_time_collocation(0.0, 1.0, 2.0, 0.0, 1.5, nodes=41, scheme=scheme)
    assert r["success"], r["status"]
    exact = mast.time_optimal_transfer(0.0, 1.0, 2.0, 0.0, 1.5)
    assert r["duration_s"] == pytest.approx(exact["duration_s"], rel=2e-2)
    assert r["first_sign"] == exact["first_sign"]
    assert r["t_s"].shape == r["x_m"].shape == r["u_mps2"].shape
    assert np.all(np.abs(r["u_mps2"]) <= 1.5 + 1e-6)
    cli = mast_cli.json("mintime", "--from", "0,1", "--to", "2,0", "--umax", 1.5, "--method", "collocation",
                        "--nodes", 41, "--scheme", scheme, "--json")
    assert r["duration_s"] == pytest.approx(cli["duration"], rel=1e-9)
    assert r["status"] == cli["solver_status"]


def test_collocation_rejects_an_unknown_scheme_and_solver():
    with pytest.raises(ValueError, match="scheme 'euler'"):
        mast.min_time_collocation(0, 0, 1, 0, 1, scheme="euler")
    r = None
    try:
        r = mast.min_time_collocation(0, 0, 1, 0, 1, solver="no-such-solver")
    except ValueError as e:
        assert "no-such-solver" in str(e)
    if r is not None:
        assert not r["success"] and "no-such-solver" in r["message"]


def test_long_calls_release_the_gil():
    # While one thread is inside the C++ loop over 3e6 cases (called directly, so the thread does
    # no Python work around it), this thread must keep running Python. Were the GIL held, it could
    # run only once the call had returned.
    n = 3_000_000
    flat = [np.linspace(-5, 5, n), np.zeros(n), np.zeros(n), np.zeros(n), np.ones(n)]
    outputs = mast.transfer_outputs(n)
    started, done = threading.Event(), threading.Event()

    def work():
        started.set()
        mast._core._time_optimal_transfer_into(*flat, outputs)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    spins = 0
    while not done.is_set():
        spins += 1
    t.join()
    assert spins > 1000, spins


def test_out_arrays_receive_the_same_results_without_allocating():
    rng = np.random.default_rng(5)
    x0 = rng.uniform(-5, 5, (30, 4))
    out = mast.transfer_outputs((30, 4))
    returned = mast.time_optimal_transfer(x0, 1.0, 0.0, 0.0, 2.0, out=out)
    assert returned is out
    fresh = mast.time_optimal_transfer(x0, 1.0, 0.0, 0.0, 2.0)
    for key in mast.TRANSFER_OUTPUTS:
        assert np.array_equal(out[key], fresh[key]), key
    with pytest.raises(ValueError, match="shape"):
        mast.time_optimal_transfer(x0, 1.0, 0.0, 0.0, 2.0, out=mast.transfer_outputs((4, 30)))
    bad = mast.transfer_outputs((30, 4))
    bad["duration_s"] = np.empty((4, 30)).T  # right shape, not contiguous
    with pytest.raises(ValueError, match="C-contiguous"):
        mast.time_optimal_transfer(x0, 1.0, 0.0, 0.0, 2.0, out=bad)
    bad = mast.transfer_outputs((30, 4))
    bad["first_sign"] = np.empty((30, 4))  # float64 where int8 is expected
    with pytest.raises(ValueError, match="int8"):
        mast.time_optimal_transfer(x0, 1.0, 0.0, 0.0, 2.0, out=bad)
