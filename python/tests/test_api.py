"""The Python package against the command line: the same numbers, to round-off, for every
analysis; and the package's own behaviour (pickling, cracks, the interpreter released)."""

import csv
import io
import json
import pickle
import threading
import time

import numpy as np
import pytest

import rotorcrack as rc

MODEL = "examples/models/paper_rotor_offset_disk.toml"


@pytest.fixture(scope="module")
def root():
    from pathlib import Path

    return Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def offset(root):
    return rc.Rotor.from_file(str(root / MODEL))


def csv_columns(text):
    rows = list(csv.reader(io.StringIO(text)))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def test_modal_equals_the_cli(cli, root, offset):
    doc = cli("modal", root / MODEL, "--speed-rpm", 3000, "--modes", 6, "--json", json_out=True)
    m = offset.modal(speed_rpm=3000.0, modes=6)
    for key in ["frequency_hz", "frequency_rad_s", "log_dec", "damping_ratio", "whirl_index",
                "frequency_parameter"]:
        np.testing.assert_allclose(m[key], [d[key] for d in doc["modes"]], rtol=1e-13, atol=0)
    assert m["whirl"] == [d["whirl"] for d in doc["modes"]]
    assert m["plane"] == [d["plane"] for d in doc["modes"]]
    assert m["rigid_body_modes"] == doc["rigid_body_modes"]


def test_campbell_equals_the_cli(cli, root, offset):
    doc = cli("campbell", root / MODEL, "--speeds-rpm", "0:12000:25", "--modes", 4,
              "--orders", "1,2", "--json", json_out=True)
    c = offset.campbell(doc["speeds_rpm"], modes=4, orders=[1.0, 2.0])
    assert c["frequency_hz"].shape == (25, 4)
    np.testing.assert_allclose(c["frequency_hz"].T, [d["frequency_hz"] for d in doc["modes"]],
                               rtol=1e-13)
    np.testing.assert_allclose(c["log_dec"].T, [d["log_dec"] for d in doc["modes"]],
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c["critical_speeds_rpm"], doc["critical_speeds_rpm"], rtol=1e-13)
    assert [(x["mode"], x["order"], x["whirl"]) for x in c["crossings"]] == [
        (x["mode"], x["order"], x["whirl"]) for x in doc["crossings"]]
    assert c["stability_threshold_rpm"] == doc["stability_threshold_rpm"]


def test_unbalance_equals_the_cli_csv(cli, root, offset, tmp_path):
    path = tmp_path / "u.csv"
    cli("unbalance", root / MODEL, "--speeds-rpm", "500:9000:18", "--damping-ratio", 0.02,
        "--csv", path)
    expected = csv_columns(path.read_text())
    got = offset.unbalance(expected["speed_rpm"], damping_ratio=0.02)
    assert [k for k in got if k not in ("stations", "warnings")] == list(expected)
    for name, values in expected.items():
        np.testing.assert_allclose(got[name], values, rtol=1e-13, atol=0, err_msg=name)


def test_simulate_equals_the_cli_csv(cli, tmp_path):
    path = tmp_path / "s.csv"
    cli("simulate", "--crack", "0.35:0.5:0", "--duration", 0.05, "--speed-rpm", 2470,
        "--quiet", "--csv", path)
    expected = csv_columns(path.read_text())
    got = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.5, orientation_deg=0.0) \
        .simulate(duration_s=0.05, speed_rpm=2470.0)
    assert got["method"] == "newmark"
    assert got["t_s"] is got["time_s"]
    for name, values in expected.items():
        # the CSV prints every number so that it reads back to the same bits
        np.testing.assert_array_equal(got[name], values, err_msg=name)


def test_reduced_simulate_equals_the_cli_csv(cli, tmp_path):
    path = tmp_path / "r.csv"
    cli("simulate", "--crack", "0.35:0.5:0", "--duration", 0.05, "--speed-rpm", 2470,
        "--reduced-modes", 8, "--quiet", "--csv", path)
    expected = csv_columns(path.read_text())
    cracked = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.5, orientation_deg=0.0)
    got = cracked.simulate(duration_s=0.05, speed_rpm=2470.0, reduced_modes=8)
    for name, values in expected.items():
        np.testing.assert_array_equal(got[name], values, err_msg=name)
    full = cracked.simulate(duration_s=0.05, speed_rpm=2470.0)
    assert not np.array_equal(full["disk1_v_m"], got["disk1_v_m"])  # another model ran
    swing = np.ptp(full["disk1_v_m"])
    assert np.max(np.abs(full["disk1_v_m"] - got["disk1_v_m"])) < 5e-3 * swing
    with pytest.raises(ValueError, match="reduced_modes"):
        cracked.simulate(duration_s=0.01, reduced_modes=-1)


def test_tap_equals_the_cli_csv(cli, tmp_path):
    path = tmp_path / "tap.csv"
    cli("simulate", "--tap", "--duration", 0.2, "--tap-position", 0.3, "--quiet", "--csv", path)
    expected = csv_columns(path.read_text())
    got = rc.Rotor.default().simulate(duration_s=0.2, tap=True, tap_position=0.3)
    assert got["method"] == "matrix-exponential"
    assert len(got["time_s"]) == len(expected["time_s"])
    for name, values in expected.items():
        np.testing.assert_array_equal(got[name], values, err_msg=name)


def test_sweep_equals_the_cli(cli):
    doc = cli("sweep", "--crack-position", "0.1:0.9:5", "--depth-ratio", "0.2:0.6:3",
              "--modes", 3, "--json", "--quiet", json_out=True)
    positions = sorted({p["position"] for p in doc["points"]})
    depths = sorted({p["depth_ratio"] for p in doc["points"]})
    ratios = rc.sweep(rc.Rotor.default(), positions, depths, modes=3)
    assert ratios.shape == (5, 3, 3)
    for p in doc["points"]:
        i, j = positions.index(p["position"]), depths.index(p["depth_ratio"])
        np.testing.assert_allclose(ratios[i, j], p["ratios"], rtol=1e-14)


def test_identify_equals_the_cli(cli, tmp_path):
    healthy = rc.Rotor.default()
    seeded = healthy.with_crack(position=0.35, depth_ratio=0.4)
    measured = {"relative_std": 1e-3, "cracked_hz": list(seeded.modal(modes=6)["frequency_hz"])}
    path = tmp_path / "m.json"
    path.write_text(json.dumps(measured))
    doc = cli("identify", "--measured", path, "--json", json_out=True)
    got = rc.identify(healthy, measured, cracks=1)
    for result in (doc, got):
        del result["wall_s"]
        # a cost figure, not a result: two threads that miss the memo at the same moment both
        # solve, so it may differ by one between runs
        del result["forward_solves"]
    assert got == doc
    crack = got["cracks"][0]
    assert abs(crack["position"] - 0.35) < 1e-6 and abs(crack["depth_ratio"] - 0.4) < 1e-6
    # a path works as the dict does
    assert rc.identify(healthy, str(path))["cracks"] == got["cracks"]


def test_pickle_keeps_the_model_and_its_cracks():
    cracked = rc.Rotor.default().with_crack(position=0.3, depth_ratio=0.5, orientation_deg=90.0)
    back = pickle.loads(pickle.dumps(cracked))
    assert back.cracks == cracked.cracks
    assert repr(back) == repr(cracked)
    np.testing.assert_array_equal(back.modal()["frequency_hz"], cracked.modal()["frequency_hz"])


def test_with_crack_returns_a_new_rotor():
    healthy = rc.Rotor.default()
    cracked = healthy.with_crack(position_m=0.4, depth_ratio=0.3)
    assert healthy.cracks == []
    assert cracked.cracks[0]["position"] == pytest.approx(0.4 / healthy.length_m, abs=1e-15)
    assert cracked.modal()["frequency_hz"][0] < healthy.modal()["frequency_hz"][0]
    assert rc.Rotor.from_json(cracked.to_json()).cracks == cracked.cracks


def test_long_calls_release_the_interpreter():
    """A Python thread keeps running while a simulation is computed in another."""
    rotor = rc.Rotor.default().with_crack(position=0.4, depth_ratio=0.4, orientation_deg=0.0)
    ticks = []
    done = threading.Event()

    def work():
        rotor.simulate(duration_s=3.0, speed_rpm=3000.0)
        done.set()

    thread = threading.Thread(target=work)
    start = time.perf_counter()
    thread.start()
    while not done.is_set():
        ticks.append(time.perf_counter() - start)
        time.sleep(0.005)
    thread.join()
    elapsed = time.perf_counter() - start
    # Holding the interpreter would leave this loop one or two ticks, however long the call
    # takes; the call's own length depends on the machine, so only the ticks are asserted.
    assert len(ticks) >= 5, (elapsed, len(ticks))


def test_orders_equal_the_cli_csv(cli, tmp_path):
    path = tmp_path / "o.csv"
    cli("orders", "--crack", "0.35:0.5:30", "--speeds-rpm", "1000:3000:9", "--damping-ratio", 0.02,
        "--csv", path)
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    got = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.5, orientation_deg=30.0) \
        .orders(np.linspace(1000, 3000, 9), damping_ratio=0.02)
    assert len(rows) == len(got["order"])
    for i, r in enumerate(rows):
        assert (r["sensor"], r["direction"], int(r["order"])) == \
            (got["sensor"][i], got["direction"][i], got["order"][i])
        for key in ("speed_rpm", "amplitude_m", "phase_deg"):
            assert float(r[key]) == got[key][i], (i, key)
    assert got["sensors"]["disk1"] == 0.625
    assert set(got["newton_iterations"]) == {1}


def test_track_recovers_the_orders_of_a_steady_run():
    rotor = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.5, orientation_deg=30.0)
    run = rotor.simulate(duration_s=1.5, speed_rpm=2000.0, damping_ratio=0.05, step_s=5e-5,
                         sample_every=10)
    t = rc.track(run["time_s"], run["angle_rad"], run, revolutions=4, max_order=4)
    o = rotor.orders([2000.0], damping_ratio=0.05)
    last = len(t["order"]) - 3 * 2 * 4          # the last window: 3 sensors, v and w, 4 orders
    for i in range(last, len(t["order"])):
        if t["order"][i] > 3:
            continue
        j = next(j for j in range(len(o["order"]))
                 if (o["sensor"][j], o["direction"][j], o["order"][j])
                 == (t["sensor"][i], t["direction"][i], t["order"][i]))
        x = t["amplitude_m"][i] * np.exp(1j * np.radians(t["phase_deg"][i]))
        y = o["amplitude_m"][j] * np.exp(1j * np.radians(o["phase_deg"][j]))
        assert abs(x - y) < 2e-3 * abs(y), (t["sensor"][i], t["direction"][i], t["order"][i])
    with pytest.raises(ValueError, match="revolutions"):
        rc.track(run["time_s"], run["angle_rad"], run, revolutions=0)


def test_orders_stability_equals_the_cli(cli):
    args = ("orders", "--crack", "0.35:0.8:0", "--damping-ratio", 0.005,
            "--speeds-rpm", "4800:4950:7", "--stability", "--json")
    doc = cli(*args, json_out=True)
    got = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.8, orientation_deg=0.0) \
        .orders(np.linspace(4800, 4950, 7), damping_ratio=0.005, stability=True)
    assert len(got["stability"]) == 7
    for a, b in zip(doc["stability"], got["stability"]):
        assert a["speed_rpm"] == b["speed_rpm"]
        assert a["stable"] == b["stable"]
        assert abs(a["max_floquet_real_1_s"] - b["max_floquet_real_1_s"]) <= \
            1e-9 * max(1.0, abs(a["max_floquet_real_1_s"]))
    assert not all(s["stable"] for s in got["stability"])


def test_identify_orders_equals_the_cli(cli, tmp_path):
    path = tmp_path / "tracks.json"
    cli("orders", "--crack", "0.35:0.3:40", "--speeds-rpm", "1000:3500:40", "--damping-ratio", 0.02,
        "-o", path)
    doc = cli("identify", "--orders", path, "--orders-std-m", 1e-9, "--damping-ratio", 0.02,
              "--json", json_out=True)
    rotor = rc.Rotor.default()
    tracks = rotor.with_crack(position=0.35, depth_ratio=0.3, orientation_deg=40.0) \
        .orders(np.linspace(1000, 3500, 40), damping_ratio=0.02)
    got = rc.identify_orders(rotor, tracks, orders_std_m=1e-9, damping_ratio=0.02)
    from_file = rc.identify_orders(rotor, str(path), orders_std_m=1e-9, damping_ratio=0.02)
    for found in (got, from_file):
        assert len(found["cracks"]) == 1
        a, b = found["cracks"][0], doc["cracks"][0]
        for key in ("position", "depth_ratio"):
            assert abs(a[key] - b[key]) <= 1e-9, key
    c = got["cracks"][0]
    assert abs(c["position"] - 0.35) < 0.005 and abs(c["depth_ratio"] - 0.3) < 0.01
    with pytest.raises(ValueError, match="amplitude_m"):
        rc.identify_orders(rotor, {k: v for k, v in tracks.items() if k != "amplitude_m"})
    with pytest.raises(ValueError, match="max_order"):
        rc.identify_orders(rotor, tracks, max_order=0, orders_std_m=1e-9)
    with pytest.raises(TypeError, match="tracks"):
        rc.identify_orders(rotor, 3.0)


def test_identify_orders_with_standstill_frequencies_equals_the_cli(cli, tmp_path):
    path, peaks = tmp_path / "tracks.json", tmp_path / "peaks.json"
    cracked = rc.Rotor.default().with_crack(position=0.35, depth_ratio=0.3, orientation_deg=40.0)
    measured = {"relative_std": 1e-3, "cracked_hz": list(cracked.modal(modes=6)["frequency_hz"])}
    peaks.write_text(json.dumps(measured))
    cli("orders", "--crack", "0.35:0.3:40", "--speeds-rpm", "1000:3500:40", "--damping-ratio", 0.02,
        "-o", path)
    doc = cli("identify", "--orders", path, "--orders-std-m", 1e-9, "--damping-ratio", 0.02,
              "--measured", peaks, "--standstill-angle-deg", 0, "--json", json_out=True)
    got = rc.identify_orders(rc.Rotor.default(), str(path), orders_std_m=1e-9, damping_ratio=0.02,
                             measured=measured, standstill_angle_deg=0.0)
    assert got["frequencies"] == doc["frequencies"] == 6
    for key in ("position", "depth_ratio"):
        assert abs(got["cracks"][0][key] - doc["cracks"][0][key]) <= 1e-9, key
    with pytest.raises(ValueError, match="standstill_angle_deg"):
        rc.identify_orders(rc.Rotor.default(), str(path), orders_std_m=1e-9,
                           standstill_angle_deg=0.0)
