"""Configs from Python: run() against `mast run` on the same config, configs as dicts equal to
the same config as a file, the traffic fit and simulation, and bad configs raising with mast's
file:line message."""
import json
import pathlib
import tomllib

import numpy as np
import pytest

import mast


def test_shipped_configs_are_found_and_valid():
    configs = mast.shipped_configs()
    assert len(configs) > 20
    assert all(c["kind"] != "invalid" for c in configs), [c for c in configs if c["kind"] == "invalid"]
    assert all(pathlib.Path(c["file"]).is_file() for c in configs)


def test_run_writes_what_the_cli_writes(mast_cli, source_dir, tmp_path):
    config = source_dir / "experiments/time_optimal/tuning_grid.toml"
    summary = mast.run(config, tmp_path / "py", plot=False)
    mast_cli("run", config, "--out", tmp_path / "cli", "--no-plot")
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert summary["outputs"] == cli["outputs"]
    assert summary["inputs"] == cli["inputs"]
    assert summary["status"]["success"] is True
    assert summary["out"] == str(tmp_path / "py")
    for table in cli["files"]["tables"]:
        assert (tmp_path / "py" / table).read_text() == (tmp_path / "cli" / table).read_text(), table
    # The same provenance fields; the command line is the Python process's own.
    assert summary["schema_version"] == cli["schema_version"] == 1
    assert summary["provenance"].keys() == cli["provenance"].keys()
    assert summary["provenance"]["command_line"].startswith("python ")
    assert "run " + str(config) in cli["provenance"]["command_line"]


def test_a_config_as_a_dict_runs_like_the_file(source_dir):
    path = source_dir / "experiments/traffic/sparse_overtaking.toml"
    with open(path, "rb") as f:
        as_dict = tomllib.load(f)
    from_file = mast.simulate_traffic(path)
    from_dict = mast.simulate_traffic(as_dict)
    assert from_dict["outputs"] == from_file["outputs"]
    for name, table in from_file["tables"].items():
        for column, values in table.items():
            assert np.array_equal(from_dict["tables"][name][column], values), (name, column)
    traj = from_file["tables"]["trajectories"]
    assert {"t_s", "vehicle", "x_m", "y_m"} <= set(traj)
    assert {"graph", "from", "to", "weight"} <= set(from_file["tables"]["edges"])


def test_dict_scene_changes_take_effect(source_dir):
    with open(source_dir / "experiments/traffic/sparse_overtaking.toml", "rb") as f:
        scene = tomllib.load(f)
    scene["simulation"]["duration_s"] = 2.0
    r = mast.simulate_traffic(scene)
    assert r["tables"]["trajectories"]["t_s"].max() == pytest.approx(2.0)


def test_traffic_fit_from_a_path_equals_the_cli(mast_cli, source_dir, tmp_path):
    config = source_dir / "experiments/traffic_fit/fcdata_follower.toml"
    r = mast.fit_traffic(config)
    mast_cli("run", config, "--out", tmp_path / "cli", "--no-plot")
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r["outputs"] == cli["outputs"]
    assert r["success"] is True


def test_traffic_fit_from_a_dict_resolves_data_against_base_dir(source_dir):
    folder = source_dir / "experiments/traffic_fit"
    with open(folder / "fcdata_follower.toml", "rb") as f:
        config = tomllib.load(f)
    config["calibration"][0]["duration_s"] = 10.0
    config["validation"] = config["validation"][:1]
    config["fit"].pop("compare_solver", None)
    r = mast.fit_traffic(config, base_dir=folder)
    assert r["success"] is True, r["status"]
    with pytest.raises(ValueError, match="veh24.FCdata"):
        mast.fit_traffic(config, base_dir="/nonexistent")


def test_bad_configs_raise_value_error_with_position(tmp_path, source_dir):
    bad = tmp_path / "bad.toml"
    text = (source_dir / "experiments/time_optimal/tuning_grid.toml").read_text()
    bad.write_text(text + "\n[unexpected]\nkey = 1\n")
    with pytest.raises(ValueError, match=r"bad\.toml:\d+"):
        mast.run(bad, tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(ValueError, match="kind"):
        mast.run_experiment({"experiment": {"kind": "no_such_kind"}})
    with pytest.raises(ValueError, match="traffic_lane_less"):
        mast.simulate_traffic({"experiment": {"kind": "traffic_fit"}})
    with pytest.raises(ValueError, match="cannot open"):
        mast.run_experiment(tmp_path / "missing.toml")


def test_toml_text_round_trips():
    config = {"experiment": {"kind": "x", "seed": 3}, "model": {"k_y": 0.4, "flag": True, "name": "a b"},
              "matrix": {"A": np.array([[0.0, 1.0], [-2.0, -3.0]])}, "vehicles": [{"x_m": 1.0}, {"x_m": 2.5}]}
    back = tomllib.loads(mast.toml_text(config))
    assert back["model"] == {"k_y": 0.4, "flag": True, "name": "a b"}
    assert back["matrix"]["A"] == [[0.0, 1.0], [-2.0, -3.0]]
    assert back["vehicles"] == [{"x_m": 1.0}, {"x_m": 2.5}]
    with pytest.raises(ValueError, match="model.bad"):
        mast.toml_text({"model": {"bad": object()}})


def test_the_worked_example_runs_and_draws(source_dir, tmp_path):
    import subprocess
    import sys
    script = source_dir / "docs/examples/python/worked_example.py"
    r = subprocess.run([sys.executable, script, tmp_path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Geromel-Colaneri LMI 2.75084 s" in r.stdout
    for figure in ("dwell_time.png", "follower_fit.png", "minimum_time.png"):
        assert (tmp_path / figure).stat().st_size > 10_000, figure
