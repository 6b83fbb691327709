"""k_theta from arrays and the trajectory readers from Python, against the `mast fit ktheta`
command on the same log, a log simulated here in NumPy, and the raw files read by hand."""
import math

import numpy as np
import pytest

import mast

TRUE_K, TRUE_LAG = 9.81, 0.08  # m/s^2 per rad, s


def simulate_axis(t, command, k, lag, x0=0.2, v0=-0.1):
    """The identification model, integrated exactly per interval (constant command, first-order
    attitude): written here independently of mast's code."""
    x, v, theta = x0, v0, command[0]
    xs = [x]
    for i in range(len(t) - 1):
        h, c = t[i + 1] - t[i], command[i]
        e = math.exp(-h / lag)
        gap = theta - c
        x += v * h + k * (c * h * h / 2 + gap * lag * (h - lag * (1 - e)))
        v += k * (c * h + gap * lag * (1 - e))
        theta = c + gap * e
        xs.append(x)
    return np.array(xs)


@pytest.fixture(scope="module")
def log():
    rng = np.random.default_rng(21)
    t = np.arange(0, 12, 0.01)
    command = np.deg2rad(1.0) * np.sign(np.sin(2 * math.pi * t / 3.0))  # +-1 degree square wave
    x = simulate_axis(t, command, TRUE_K, TRUE_LAG) + rng.normal(0, 1e-3, t.size)
    y = simulate_axis(t, -command, TRUE_K, TRUE_LAG) + rng.normal(0, 1e-3, t.size)
    return t, x, y, command


def test_k_theta_recovers_the_truth_within_its_standard_error(log):
    t, x, _, command = log
    e = mast.fit_k_theta(t, x, command)
    assert e["success"], e["status"]
    assert abs(e["k_theta_mps2_per_rad"] - TRUE_K) < 4 * e["k_theta_stderr_mps2_per_rad"]
    assert e["k_theta_mps2_per_rad"] == pytest.approx(TRUE_K, rel=1e-2)
    assert e["lag_s"] == pytest.approx(TRUE_LAG, rel=0.1)
    assert e["rmse_m"] == pytest.approx(1e-3, rel=0.2)
    assert e["correlation"].shape == (4, 4)
    assert e["parameter_names"][0] == "k_theta"


def test_k_theta_equals_the_cli_on_the_same_log(log, mast_cli, tmp_path):
    t, x, y, command = log
    path = tmp_path / "log.csv"
    rows = "\n".join(f"{a!r},{b!r},{c!r},{d!r},{f!r}" for a, b, c, d, f in zip(t, x, y, command, -command))
    path.write_text("t,x,y,pitch_cmd,roll_cmd\n" + rows + "\n")
    cli = mast_cli.json("fit", "ktheta", "--log", path, "--json")
    for axis, position, cmd in (("x", x, command), ("y", y, -command)):
        e = mast.fit_k_theta(t, position, cmd)
        assert e["k_theta_mps2_per_rad"] == pytest.approx(cli[axis]["k_theta"], rel=1e-9)
        assert e["k_theta_stderr_mps2_per_rad"] == pytest.approx(cli[axis]["stderr"], rel=1e-6)
        assert e["status"] == cli[axis]["status"]


def test_k_theta_rejects_bad_arrays(log):
    t, x, _, command = log
    with pytest.raises(ValueError):
        mast.fit_k_theta(t[::-1], x, command)  # time must increase
    with pytest.raises(ValueError):
        mast.fit_k_theta(t, x[:-5], command)
    with pytest.raises(ValueError, match="one-dimensional"):
        mast.fit_k_theta(np.zeros((3, 3)), x, command)


def test_fcdata_reader_gives_the_documented_conversions(source_dir):
    path = source_dir / "experiments/traffic_fit/data/veh24.FCdata"
    raw = np.loadtxt(path, comments="#")
    s = mast.read_trajectories(path, format="fcdata", options={"lane_width_m": 3.5})
    follower = next(v for v in s["vehicles"] if v["id"] == 24)
    leader = next(v for v in s["vehicles"] if v["id"] == 11)
    # follower y = pos - length / 2, x = (lane - 0.5) lane_width, vy = v; leader y = pos + gap + length / 2
    assert np.allclose(follower["t_s"], raw[:, 0])
    assert np.allclose(follower["y_m"], raw[:, 1] - 4.5 / 2)
    assert np.allclose(follower["x_m"], (raw[:, 3] - 0.5) * 3.5)
    assert np.allclose(follower["vy_mps"], raw[:, 2])
    lead_rows = raw[:, 6] == 11
    assert np.allclose(leader["y_m"], raw[lead_rows, 1] + raw[lead_rows, 4] + 4.5 / 2)


def test_songdo_reader_reads_the_shipped_recording(source_dir):
    s = mast.read_trajectories(source_dir / "experiments/traffic_fit/data/U_video_cut.csv", format="songdo")
    assert len(s["vehicles"]) > 0 and s["road_width_m"] > 0
    for v in s["vehicles"]:
        assert np.all(np.diff(v["t_s"]) > 0)
        assert v["x_m"].shape == v["y_m"].shape == v["t_s"].shape


def test_readers_name_the_file_and_line_of_bad_input(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("id,t,x,y\n1,0.0,1.0,2.0\n1,0.1,abc,2.0\n")
    with pytest.raises(ValueError, match=r"bad\.csv:3"):
        mast.read_trajectories(bad)
    with pytest.raises(ValueError, match="unknown trajectory format 'osm'"):
        mast.read_trajectories(bad, format="osm")
    with pytest.raises(ValueError, match="unknown option 'lane_width'"):
        mast.read_trajectories(bad, format="fcdata", options={"lane_width": 3.0})
    with pytest.raises(ValueError, match="unknown option 'fps_hz' for the fcdata format"):
        mast.read_trajectories(bad, format="fcdata", options={"fps_hz": 25.0})
    with pytest.raises(ValueError, match="unknown option 'lanes' for the csv format"):
        mast.read_trajectories(bad, options={"lanes": 3})


def test_field_formats_read_through_the_one_format_list(tmp_path):
    ngsim = tmp_path / "ngsim.csv"
    ngsim.write_text(
        "Vehicle_ID,Frame_ID,Local_X,Local_Y,v_length,v_Width,v_Class,Location\n"
        "3,50,6,100,15,6,2,us-101\n3,51,6,104,15,6,2,us-101\n3,50,6,10,15,6,2,i-80\n3,51,6,14,15,6,2,i-80\n")
    s = mast.read_trajectories(ngsim, format="ngsim", options={"location": "us-101", "vehicle_classes": [2]})
    v = s["vehicles"][0]
    assert v["t_s"].tolist() == [50 / 10.0, 51 / 10.0]
    assert v["y_m"][1] == pytest.approx((104.0 - 15.0 / 2) * 0.3048, rel=1e-15)
    assert v["length_m"] == pytest.approx(15.0 * 0.3048, rel=1e-15)
    with pytest.raises(ValueError, match=r"ngsim\.csv:1: column 'Location': no row of location 'peachtree' \(locations: i-80, us-101\)"):
        mast.read_trajectories(ngsim, format="ngsim", options={"location": "peachtree"})
    with pytest.raises(ValueError, match=r"option 'frame_rate_hz' = 0.0: must be finite and > 0 \(Hz\)"):
        mast.read_trajectories(ngsim, format="ngsim", options={"frame_rate_hz": 0.0})
    with pytest.raises(ValueError, match="option 'location' = 3 has the wrong type"):
        mast.read_trajectories(ngsim, format="ngsim", options={"location": 3})

    fcd = tmp_path / "fcd.xml"
    fcd.write_text(
        '<fcd-export>\n'
        '<timestep time="0.00"><vehicle id="car A" x="10" y="2" angle="90" type="car" speed="5"/></timestep>\n'
        '<timestep time="1.00"><vehicle id="car A" x="15" y="2" angle="90" type="car" speed="5"/></timestep>\n'
        '</fcd-export>\n')
    s = mast.read_trajectories(fcd, format="fcd", options={"road_origin_m": [0.0, 4.0], "road_direction": [1.0, 0.0],
                                                          "vehicle_type_lengths_m": ["car=4"]})
    assert s["names"] == ["car A"]
    v = s["vehicles"][0]
    assert v["name"] == "car A"
    assert v["y_m"].tolist() == pytest.approx([10.0 - 4.0 / 2, 15.0 - 4.0 / 2], abs=1e-12)
    assert v["x_m"].tolist() == pytest.approx([4.0 - 2.0, 4.0 - 2.0], abs=1e-12)
    assert v["vy_mps"].tolist() == pytest.approx([5.0, 5.0], abs=1e-12)
    with pytest.raises(ValueError, match=r"fcd\.xml:2:\d+: attribute 'x' of <vehicle>: the value is not in quotes"):
        fcd.write_text('<fcd-export>\n<timestep time="0"><vehicle id="a" x=1/></timestep>\n</fcd-export>\n')
        mast.read_trajectories(fcd, format="fcd")
