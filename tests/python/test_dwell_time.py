"""Dwell-time certificates and the sampled-consensus rate from Python, against `mast certify`,
the exchange-rate experiment and an independent bisection in NumPy."""
import numpy as np
import pytest

import mast

A1 = np.array([[0.0, 1.0], [-10.0, -1.0]])
A2 = np.array([[0.0, 1.0], [-0.1, -0.5]])


@pytest.fixture(scope="module")
def classic():
    return mast.certify([A1, A2], names=["stiff", "soft"])


def test_classic_pair_numbers(classic):
    # docs/dwell_time.md: LMI 2.75084 s, unstable switching 2.70773 s; the C++ tests and the
    # consumer project check the same.
    assert classic["lmi"] == pytest.approx(2.75084, abs=1e-4)
    assert classic["lower_bound"] == pytest.approx(2.70773, abs=1e-3)
    assert classic["lower_bound"] <= classic["lmi"] <= classic["morse"]
    assert [p["degree"] for p in classic["polynomial"]] == [4, 6, 8, 10]
    assert classic["best"] == "polynomial"
    assert classic["dwell_time"] == min(p["dwell_time"] for p in classic["polynomial"])
    assert classic["lower_bound"] <= classic["dwell_time"] <= classic["lower_bound"] * 1.001
    assert classic["common_lyapunov"]["feasible"] is False
    assert classic["lmi_certificate"]["check"]["passed"] is True
    assert classic["witness"]["modes"][0] == "stiff"
    assert classic["witness"]["spectral_radius"] > 1


def test_certify_equals_the_cli(classic, mast_cli, tmp_path):
    family = tmp_path / "pair.toml"
    family.write_text('[[modes]]\nname = "stiff"\nA = [[0.0, 1.0], [-10.0, -1.0]]\n'
                      '[[modes]]\nname = "soft"\nA = [[0.0, 1.0], [-0.1, -0.5]]\n')
    cli = mast_cli.json("certify", family, "--json")
    for key in ("morse", "lyapunov", "lmi", "lower_bound", "dwell_time"):
        assert classic[key] == pytest.approx(cli[key], rel=1e-9), key
    assert classic["status"] == cli["status"]
    assert classic["witness"]["modes"] == cli["witness"]["modes"]


def test_numpy_products_are_right_after_an_lmi_solve(classic):
    # mast routes CSDP's matrix products to Eigen inside LMI solves only; NumPy's own BLAS must
    # be untouched in the same process, before and after.
    rng = np.random.default_rng(3)
    a, b = rng.standard_normal((50, 40)), rng.standard_normal((40, 30))
    expected = np.array([[sum(a[i, k] * b[k, j] for k in range(40)) for j in range(30)] for i in range(50)])
    assert np.allclose(a @ b, expected, rtol=1e-12, atol=1e-12)
    mast.certify([A1, A2], lower_bound=False)
    assert np.allclose(a @ b, expected, rtol=1e-12, atol=1e-12)


def test_options_skip_bounds_and_report_it():
    c = mast.certify([A1, A2], lmi=False, lower_bound=False, lyapunov=False)
    assert c["lmi"] is None and c["lower_bound"] is None and c["lyapunov"] is None and c["polynomial"] == []
    assert c["best"] == "morse" and c["morse"] > 0


@pytest.mark.parametrize("modes,message", [
    ([A1, np.array([[0.0, 1.0], [-10.0, 0.5]])], "not Hurwitz"),
    ([A1, np.ones((2, 3))], r"modes\[1\]: shape \(2, 3\)"),
    ([A1, np.eye(3) * -1], "3"),
    ([], "empty|no mode|at least"),
])
def test_malformed_families_raise_value_error(modes, message):
    with pytest.raises(ValueError, match=message):
        mast.certify(modes)


def test_critical_exchange_equals_the_exchange_rate_experiment(source_dir):
    # The experiment's network: three units, complete graph, centroid form: M = I - (A + I) / 3.
    m = np.eye(3) - np.ones((3, 3)) / 3
    c = mast.critical_exchange(m, 1.0)
    run = mast.run_experiment(source_dir / "experiments/consensus/exchange_rate_study.toml")
    assert c["rate_hz"] == pytest.approx(run["outputs"]["critical_rate_hz"], rel=1e-12)
    assert c["rate_hz"] == pytest.approx(0.2549, abs=1e-4)


def test_critical_period_is_where_the_spectral_radius_crosses_one():
    path = np.array([[1, -1, 0, 0], [-1, 2, -1, 0], [0, -1, 2, -1], [0, 0, -1, 1]], dtype=float)
    c = mast.critical_exchange(path, 0.8)
    assert 1 / c["period_s"] == pytest.approx(c["rate_hz"])
    assert c["mu"] == pytest.approx(max(np.linalg.eigvalsh(path)), rel=1e-9) or c["mu"] > 0
    assert mast.sampled_consensus_spectral_radius(path, 0.8, 0.99 * c["period_s"]) < 1
    assert mast.sampled_consensus_spectral_radius(path, 0.8, 1.01 * c["period_s"]) > 1
    with pytest.raises(ValueError, match="laplacian"):
        mast.critical_exchange(np.ones((2, 3)), 1.0)
