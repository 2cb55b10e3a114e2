"""The Python package against the C++ library and the command line: same conventions, same
numbers, same errors. Run by ctest (Python.PytestSuite) with PYTHONPATH at the built package."""
import json
import math
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import imutrack

SOURCE = pathlib.Path(os.environ.get("IMUTRACK_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY = os.environ.get("IMUTRACK_BINARY", str(SOURCE / "build/apps/imutrack/imutrack"))
BROAD = SOURCE / "recordings" / "broad"
TRIALS = sorted(p.name[: -len("_truth.csv.gz")] for p in BROAD.glob("*_truth.csv.gz"))


def cli_scores(trial, *mode):
    out = subprocess.run(
        [BINARY, "replay", str(BROAD / f"{trial}.csv.gz"),
         "--truth", str(BROAD / f"{trial}_truth.csv.gz"),
         "--segments", str(BROAD / f"{trial}_movement_segments.csv"), "--mode", *mode],
        check=True, capture_output=True, text=True).stdout
    m = re.search(r"RMS error: total ([0-9.]+) deg, heading ([0-9.]+) deg, "
                  r"inclination ([0-9.]+) deg", out)
    return m.groups()


def test_version_is_the_command_lines():
    out = subprocess.run([BINARY, "--version"], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == f"imutrack {imutrack.__version__}"


def test_a_body_rate_held_for_its_interval_turns_by_rate_times_time():
    # 1 rad/s about z for π/2 s is a quarter turn: q = (cos π/4, 0, 0, sin π/4), not a half turn.
    n = 158
    t = np.linspace(0.0, math.pi / 2, n)
    gyro = np.tile([0.0, 0.0, 1.0], (n, 1))
    params = imutrack.TrackerParams()
    params.mode = "gyro"
    out = imutrack.track(t, gyro, params=params)
    np.testing.assert_allclose(out["q"][-1], [math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)],
                               atol=1e-12)
    assert out["mode"] == "gyro"
    assert out["status"][0] & 1  # the first sample starts the stream


def test_the_batch_call_equals_the_tracker_sample_by_sample():
    log = imutrack.read_sample_log(str(BROAD / f"{TRIALS[0]}.csv.gz"))
    batch = imutrack.track(log["t"], log["gyro"], log["accel"], log["mag"])
    tracker = imutrack.Tracker(imutrack.TrackerParams())
    for k in range(0, len(log["t"])):
        e = tracker.update(log["t"][k], log["gyro"][k], log["accel"][k], log["mag"][k])
        if k % 997 == 0:
            np.testing.assert_array_equal(batch["q"][k], e.q)
            np.testing.assert_array_equal(batch["bias"][k], e.bias_rad_s)
            assert batch["status"][k] == e.status
    assert tracker.mode == batch["mode"] == "9d"
    # the heading filter's second state, learned on 02's slow turns: small, and there
    assert 0 < abs(tracker.estimate.gyro_scale_error) < 0.001


def test_a_tracker_set_to_another_ones_state_continues_exactly_and_params_stay_as_given():
    log = imutrack.read_sample_log(str(BROAD / f"{TRIALS[0]}.csv.gz"))
    params = imutrack.TrackerParams()
    through, resumed = imutrack.Tracker(params), imutrack.Tracker(params)
    rows = [(log["t"][k], log["gyro"][k], log["accel"][k], log["mag"][k])
            for k in range(len(log["t"]))]
    half = len(rows) // 2
    for row in rows[:half]:
        through.update(*row)
    state = through.state()
    assert state.started and state.samples == half and state.mode == "9d"
    # the bias was learned into the state, never into the parameters
    assert np.linalg.norm(state.gyro_bias_rad_s - state.bias_seed_rad_s) > 1e-4
    np.testing.assert_array_equal(through.params.gyro_bias_rad_s, [0, 0, 0])
    resumed.set_state(state)
    for row in rows[half:]:
        a, b = through.update(*row), resumed.update(*row)
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.bias_rad_s, b.bias_rad_s)
    resumed.reset()
    assert not resumed.state().started and resumed.state().samples == 0
    np.testing.assert_array_equal(resumed.state().gyro_bias_rad_s, [0, 0, 0])


@pytest.mark.parametrize("trial", TRIALS)
def test_scores_are_the_command_lines_on_every_bundled_broad_trial(trial):
    for mode, offline in (("6d", False), ("9d", False), ("9d", True)):
        r = imutrack.replay(str(BROAD / f"{trial}.csv.gz"),
                            truth=str(BROAD / f"{trial}_truth.csv.gz"),
                            segments=str(BROAD / f"{trial}_movement_segments.csv"),
                            mode=mode, offline=offline)
        ours = tuple(f"{r[k]:.3f}" for k in ("total_deg", "heading_deg", "inclination_deg"))
        assert ours == cli_scores(trial, mode, *(["--offline"] if offline else [])), (mode, offline)


def test_sample_logs_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    t = np.arange(200) * 0.01
    gyro, accel = rng.normal(size=(200, 3)), rng.normal(size=(200, 3))
    path = str(tmp_path / "log.csv.gz")
    imutrack.write_sample_log(path, t, gyro, accel)
    back = imutrack.read_sample_log(path)
    assert sorted(back) == ["accel", "gyro", "t"]
    np.testing.assert_array_equal(back["t"], t)
    np.testing.assert_allclose(back["gyro"], gyro, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(back["accel"], accel, rtol=1e-9, atol=1e-12)


def test_the_gyro_bias_fit_recovers_a_known_bias():
    rng = np.random.default_rng(2)
    n, bias = 20000, np.array([0.003, -0.002, 0.004])
    t = np.arange(n) / 200.0
    gyro = bias + rng.normal(scale=0.002, size=(n, 3))
    fit = imutrack.fit_gyro_bias(t, gyro, 1 / 200.0)
    assert np.all(np.abs(fit["bias_rad_s"] - bias) < 4 * fit["standard_error_rad_s"])
    assert fit["samples"] == n


def test_errors_are_exceptions_with_the_command_lines_messages(tmp_path):
    with pytest.raises(imutrack.IoError, match="nowhere.csv"):
        imutrack.read_sample_log(str(tmp_path / "nowhere.csv"))
    bad = tmp_path / "bad.csv"
    bad.write_text("t_s,gx,gy,gz\n0,0,0,0\n0.01,1.2.3,0,0\n")
    with pytest.raises(OSError, match=r"bad.csv:3: column 2 \(gx\): expected a number"):
        imutrack.read_sample_log(str(bad))
    with pytest.raises(ValueError, match=r"gyro: expected shape \(3, 3\)"):
        imutrack.track(np.zeros(3), np.zeros((3, 2)))
    params = imutrack.TrackerParams()
    with pytest.raises(ValueError, match="expected gyro, 6d, 9d or auto"):
        params.mode = "7d"
    gyro_only = tmp_path / "gyro_only.csv"
    gyro_only.write_text("t_s,gx,gy,gz\n0,0,0,0\n0.01,0,0,0\n")
    with pytest.raises(ValueError, match=r"mode: 9d: .*gyro_only.csv has no accelerometer"):
        imutrack.replay(str(gyro_only), mode="9d")


def test_a_csv_in_another_layout_reads_with_columns_or_by_its_names(tmp_path):
    named = tmp_path / "phone.csv"
    named.write_text("\ufefftimestamp_ms,gyro_x_dps,gyro_y_dps,gyro_z_dps\r\n"
                     "1000,90,0,0\r\n1010,90,0,0\r\n1020,90,0,0\r\n")
    back = imutrack.read_sample_log(str(named))
    np.testing.assert_allclose(back["t"], [1.0, 1.01, 1.02])
    np.testing.assert_allclose(back["gyro"][:, 0], math.pi / 2)
    bare = tmp_path / "bare.csv"
    bare.write_text("a,b,c,d\n1000,90,0,0\n1010,90,0,0\n1020,90,0,0\n")
    given = imutrack.read_sample_log(str(bare), columns="t:ms,gx:dps,gy:dps,gz:dps")
    np.testing.assert_array_equal(given["gyro"], back["gyro"])
    report = imutrack.replay(str(named))
    assert report["columns_read_as"].startswith("t=timestamp_ms [ms]")
    assert report["integrated"] == 2
    with pytest.raises(ValueError, match="columns: column t: unit"):
        imutrack.read_sample_log(str(bare), columns="t:min,gx,gy,gz")
    empty = tmp_path / "empty.csv"
    empty.write_text("t_s,gx,gy,gz\n")
    with pytest.raises(OSError, match="nothing integrated: the log has no sample rows"):
        imutrack.replay(str(empty))


def test_replay_writes_the_formats_and_plots_of_the_command_line(tmp_path):
    trial = BROAD / f"{TRIALS[0]}.csv.gz"
    out, svg = tmp_path / "out.jsonl", tmp_path / "run.svg"
    imutrack.replay(str(trial), output=str(out), format="jsonl", euler=True, rate_hz=10,
                    svg=str(svg))
    import json
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(rows) > 100 and {"t_s", "q", "yaw_deg"} <= set(rows[0])
    assert all(abs(b["t_s"] - a["t_s"] - 0.1) < 1e-9 for a, b in zip(rows, rows[1:]))
    assert svg.read_text().startswith("<?xml")


@pytest.mark.parametrize("offline", [False, True])
def test_replay_arrays_are_the_orientation_file_it_writes(tmp_path, offline):
    trial = BROAD / f"{TRIALS[0]}.csv.gz"
    out = tmp_path / "out.csv"
    r = imutrack.replay(str(trial), output=str(out), offline=offline)
    rows = np.genfromtxt(out, delimiter=",", names=True)
    assert r["q"].shape == (len(rows), 4) and r["t"].shape == (len(rows),)
    # The file has 9 decimals.
    np.testing.assert_allclose(r["t"], rows["t_s"], atol=5e-10)
    q = np.stack([rows["qw"], rows["qx"], rows["qy"], rows["qz"]], axis=1)
    np.testing.assert_allclose(r["q"], q, atol=5e-10)
    np.testing.assert_allclose(r["omega"], np.stack([rows["wx"], rows["wy"], rows["wz"]], 1),
                               atol=5e-10)
    np.testing.assert_allclose(r["bias"], np.stack([rows["bx"], rows["by"], rows["bz"]], 1),
                               atol=5e-10)
    assert (r["status"] == rows["status"].astype(np.uint32)).all()
    summary = imutrack.replay(str(trial), offline=offline, estimates=False)
    assert "q" not in summary and summary["samples"] == len(rows)


def test_track_offline_is_replay_offline_and_not_the_live_tracker():
    trial = BROAD / f"{TRIALS[0]}.csv.gz"
    log = imutrack.read_sample_log(str(trial))
    offline = imutrack.track(log["t"], log["gyro"], log["accel"], log["mag"], offline=True)
    assert (offline["q"] == imutrack.replay(str(trial), offline=True)["q"]).all()
    assert offline["mode"] == "9d" and offline["status"].dtype == np.uint32
    live = imutrack.track(log["t"], log["gyro"], log["accel"], log["mag"])
    assert (live["q"] == imutrack.replay(str(trial))["q"]).all()
    assert np.abs(live["q"] - offline["q"]).max() > 1e-3


def test_a_replay_with_no_answer_or_a_rate_too_fine_leaves_no_output(tmp_path):
    one = tmp_path / "one.csv"
    one.write_text("t_s,gx,gy,gz\n0,0,0,0\n")
    out, svg = tmp_path / "out.csv", tmp_path / "out.svg"
    with pytest.raises(OSError, match="nothing integrated"):
        imutrack.replay(str(one), output=str(out), svg=str(svg))
    trial = BROAD / f"{TRIALS[0]}.csv.gz"
    with pytest.raises(ValueError, match="more than 10 times the log's own rate"):
        imutrack.replay(str(trial), output=str(out), rate_hz=1e9)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.csv"]


def test_parameters_the_command_line_refuses_are_refused_by_name():
    params = imutrack.TrackerParams()
    with pytest.raises(ValueError, match="initial_orientation: expected a unit quaternion"):
        params.initial_orientation = np.array([np.nan, 0, 0, 0])
    with pytest.raises(ValueError,
                       match=r"max_gap_s: expected a number above 0 s \(inf: no limit\), got -1"):
        params.max_gap_s = -1
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="drift.tau_accel_s: expected a finite number"):
            params.drift.tau_accel_s = bad
    with pytest.raises(ValueError, match="gyro_matrix: expected an invertible 3x3 matrix"):
        params.gyro_matrix = np.zeros((3, 3))
    # Nothing refused was kept, and every drift number of the command line is an attribute.
    assert params.max_gap_s == 0.5 and params.drift.tau_accel_s == 3.0
    assert params.initial_orientation is None
    for name in ("rest_gyro_deviation_rad_s", "rest_accel_deviation_m_s2", "tau_rest_filter_s",
                 "bias_sigma_init_rad_s", "bias_random_walk_rad_s_sqrt_s",
                 "gyro_noise_floor_rad_s"):
        value = getattr(params.drift, name)
        setattr(params.drift, name, 2 * value)
        assert getattr(params.drift, name) == 2 * value


def test_every_parameter_of_the_table_is_an_attribute_refused_out_of_its_range():
    table = imutrack.parameters()
    cli = {p["name"]: p for p in json.loads(subprocess.run(
        [BINARY, "params", "--format", "json"], check=True, capture_output=True, text=True).stdout)}
    assert [p["name"] for p in table] == list(cli)
    attributes = set()
    for p in table:
        params = imutrack.TrackerParams()
        owner, name = ((params.drift, p["name"][len("drift."):]) if p["name"].startswith("drift.")
                       else (params, p["name"]))
        attributes.add(p["name"])
        assert hasattr(owner, name), p["name"]
        if "min" not in p:
            continue
        assert getattr(owner, name) == p["default"] == cli[p["name"]]["default"], p["name"]
        bad = [p["min"] if p["above_min"] else p["min"] - 1, float("nan"), -float("inf")]
        if not p["infinity_allowed"]:
            bad.append(float("inf"))
        if math.isfinite(p["max"]):
            bad.append(p["max"] * 2)
        for value in bad:
            with pytest.raises(ValueError, match=re.escape(p["name"]) + ": expected a "):
                setattr(owner, name, value)
            assert getattr(owner, name) == p["default"], p["name"]
    # and every attribute is in the table
    public = lambda o: {a for a in dir(o) if not a.startswith("_")}
    assert public(imutrack.TrackerParams()) - {"drift"} == {
        a for a in attributes if not a.startswith("drift.")}
    assert public(imutrack.DriftCorrectionParams()) == {
        a[len("drift."):] for a in attributes if a.startswith("drift.")}


def test_logs_and_fits_refuse_what_they_could_not_give_back(tmp_path):
    t = np.arange(100) * 0.01
    gyro = np.zeros((100, 3))
    with pytest.raises(ValueError, match="t: row 50 is not after the previous one"):
        imutrack.write_sample_log(str(tmp_path / "x.csv"), np.concatenate([t[:50], t[:50]]), gyro)
    t_nan = t.copy()
    t_nan[3] = np.nan
    with pytest.raises(ValueError, match="t: row 3 is not finite"):
        imutrack.write_sample_log(str(tmp_path / "x.csv"), t_nan, gyro)
    assert not (tmp_path / "x.csv").exists()
    gyro_nan = gyro.copy()
    gyro_nan[7, 1] = np.nan
    with pytest.raises(ValueError, match="gyro: row 7 is not finite"):
        imutrack.fit_gyro_bias(t, gyro_nan)
    with pytest.raises(OSError, match="NUL byte"):
        imutrack.read_sample_log(str(tmp_path / "a.csv") + "\0.gz")
    with pytest.raises(OSError, match="NUL byte"):
        imutrack.write_sample_log(str(tmp_path / "b.csv") + "\0x", t, gyro)


def test_fit_gyro_bias_measures_the_sample_period_as_the_command_does():
    rng = np.random.default_rng(4)
    t = np.arange(20000) * 0.005
    gyro = rng.normal(0.0, 0.002, (20000, 3)) + [0.01, -0.02, 0.003]
    measured = imutrack.fit_gyro_bias(t, gyro)
    given = imutrack.fit_gyro_bias(t, gyro, 0.005)
    assert np.allclose(measured["noise_density_rad_s_sqrt_hz"], given["noise_density_rad_s_sqrt_hz"])
    assert np.allclose(measured["noise_density_rad_s_sqrt_hz"], 0.002 * np.sqrt(0.005), rtol=0.05)


def test_a_calibration_file_from_the_command_line_is_the_one_python_applies(tmp_path):
    # calibrate bias -> Python's replay(calibration=...): the scores the command line prints.
    trial = BROAD / "07_undisturbed_fast_rotation_B"
    cal = tmp_path / "bias.json"
    subprocess.run([BINARY, "calibrate", "bias", f"{trial}.csv.gz", "--window", "0:24.5",
                    "-o", str(cal)], check=True, capture_output=True)
    truth, segments = f"{trial}_truth.csv.gz", f"{trial}_movement_segments.csv"
    out = subprocess.run([BINARY, "replay", f"{trial}.csv.gz", "--truth", truth, "--segments",
                          segments, "--mode", "gyro", "--calibration", str(cal)],
                         check=True, capture_output=True, text=True).stdout
    total = float(re.search(r"RMS error: total ([0-9.]+) deg", out).group(1))
    r = imutrack.replay(f"{trial}.csv.gz", truth=truth, segments=segments, mode="gyro",
                        calibration=str(cal))
    assert round(r["total_deg"], 3) == total
    plain = imutrack.replay(f"{trial}.csv.gz", truth=truth, segments=segments, mode="gyro")
    assert round(plain["total_deg"], 3) != total


def test_a_mag_only_calibration_file_is_taken(tmp_path):
    # calibrate mag --force on BROAD 02 writes a file with a mag section alone; replay takes it.
    trial = BROAD / "02_undisturbed_slow_rotation_B"
    cal = tmp_path / "mag.json"
    subprocess.run([BINARY, "calibrate", "mag", f"{trial}.csv.gz", "--force", "-o", str(cal)],
                   check=True, capture_output=True)
    r = imutrack.replay(f"{trial}.csv.gz", calibration=str(cal))
    plain = imutrack.replay(f"{trial}.csv.gz")
    assert r["mode"] == "9d"
    assert not np.allclose(r["final_orientation"], plain["final_orientation"])


def test_the_truth_output_is_the_command_lines(tmp_path):
    trial = BROAD / "02_undisturbed_slow_rotation_B"
    truth = f"{trial}_truth.csv.gz"
    imutrack.replay(f"{trial}.csv.gz", truth=truth, format="tum", truth_output=str(tmp_path / "p"))
    subprocess.run([BINARY, "replay", f"{trial}.csv.gz", "--truth", truth, "--format", "tum",
                    "--truth-output", str(tmp_path / "c")], check=True, capture_output=True)
    assert (tmp_path / "p").read_text() == (tmp_path / "c").read_text()
    with pytest.raises(ValueError, match="truth_output: needs truth"):
        imutrack.replay(f"{trial}.csv.gz", truth_output=str(tmp_path / "x"))


def test_a_multi_position_calibration_from_the_command_line_is_the_one_python_applies(tmp_path):
    # calibrate multipos -> replay with the file, from the command line and from Python: the
    # same last orientation.
    log = SOURCE / "recordings" / "imu_tk_xsens" / "xsens_raw_counts.csv.gz"
    cal, out = tmp_path / "multipos.json", tmp_path / "out.csv"
    subprocess.run([BINARY, "calibrate", "multipos", str(log), "--raw", "--gravity", "9.81744",
                    "--initial-rest", "50", "-o", str(cal)], check=True, capture_output=True)
    subprocess.run([BINARY, "replay", str(log), "--calibration", str(cal), "-o", str(out)],
                   check=True, capture_output=True)
    last = out.read_text().splitlines()[-1].split(",")
    r = imutrack.replay(str(log), calibration=str(cal))
    assert np.allclose(r["final_orientation"], [float(x) for x in last[1:5]], atol=1e-9)
    with pytest.raises(imutrack.IoError, match="are the units those of the columns"):
        imutrack.replay(str(log))  # raw counts: only the calibration makes them rates


def test_a_time_column_rounded_by_its_logger_is_re_timed_as_on_the_command_line(tmp_path):
    rounded = tmp_path / "rounded.csv"
    with open(rounded, "w") as f:
        f.write("t_s,gx,gy,gz\n")
        for k in range(3000):  # 285.7 Hz, every time rounded to 10 ms: three rows share each
            f.write(f"{round(k * 0.0035, 2):.2f},0.1,0,0\n")
    report = imutrack.replay(str(rounded))
    assert report["time_column"].startswith("time column rounded to 10 ms, ")
    assert re.search(r"fitted a 285\.7[12] Hz clock, re-timed 3000 of 3000 rows", report["time_column"])
    cli = subprocess.run([BINARY, "replay", str(rounded)], check=True, capture_output=True,
                         text=True).stdout
    assert cli.splitlines()[0] == report["time_column"]
    with pytest.raises(OSError, match="rounded.csv:3: column 1 .t_s.: time 0 s is not after"):
        imutrack.replay(str(rounded), time="as-given")
    with pytest.raises(ValueError, match="time: expected auto, as-given or regular"):
        imutrack.replay(str(rounded), time="fixed")


def test_a_bag_and_an_mcap_file_read_as_the_same_samples_as_their_csv(tmp_path):
    # Written by Debian's rosbag and by the MCAP specification in Python, not by imutrack.
    subprocess.run(["/usr/bin/python3", str(SOURCE / "tests/bags/make_robotics_logs.py"),
                    str(BROAD / "07_undisturbed_fast_rotation_B.csv.gz"), "500", str(tmp_path)],
                   check=True)
    csv = imutrack.read_sample_log(str(tmp_path / "log.csv"))
    for name in ("log_lz4.bag", "log_zstd.mcap"):
        log = imutrack.read_sample_log(str(tmp_path / name), topic="/imu/data")
        for key in ("t", "gyro", "accel", "mag"):
            np.testing.assert_array_equal(log[key], csv[key])
        scored = imutrack.replay(str(tmp_path / name), mode="6d", estimates=False)
        assert scored["samples"] == 500
    with pytest.raises(ValueError, match="topic: no topic /nope"):
        imutrack.read_sample_log(str(tmp_path / "log_lz4.bag"), topic="/nope")

    # Cut off before its footer, as a recorder killed leaves it: its whole chunks (of 1000
    # samples), and a warning.
    longer = tmp_path / "longer"
    longer.mkdir()
    subprocess.run(["/usr/bin/python3", str(SOURCE / "tests/bags/make_robotics_logs.py"),
                    str(BROAD / "07_undisturbed_fast_rotation_B.csv.gz"), "2500", str(longer)],
                   check=True)
    whole = (longer / "log_none.mcap").read_bytes()
    (longer / "cut_off.mcap").write_bytes(whole[:len(whole) // 2])
    with pytest.warns(UserWarning, match=r"cut_off.mcap: byte \d+ \(Chunk\): the file ends in "
                                         r"this record, before the footer"):
        cut = imutrack.read_sample_log(str(longer / "cut_off.mcap"))
    assert len(cut["t"]) == 1000
    np.testing.assert_array_equal(
        cut["gyro"], imutrack.read_sample_log(str(longer / "log.csv"))["gyro"][:1000])
