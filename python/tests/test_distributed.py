"""rotorcrack.distributed on a two-worker LocalCluster: the same answers as the local calls, in
order, with failing tasks named; the figures of the overhead against the local run."""

import os
import time

import numpy as np
import pytest

import rotorcrack as rc
from conftest import record_figure

distributed = pytest.importorskip("distributed")
from rotorcrack import distributed as rcd  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_sweep_on_the_cluster_equals_the_local_one_bit_for_bit(client):
    rotor = rc.Rotor.default().with_crack(position=0.7, depth_ratio=0.2)
    positions = np.linspace(0.05, 0.95, 13)
    depths = np.linspace(0.1, 0.8, 5)
    local = rc.sweep(rotor, positions, depths, modes=4)
    for chunk in (None, 1, 5, 13):
        remote = rcd.sweep(client, rotor, positions, depths, modes=4, chunk=chunk)
        assert remote.shape == local.shape == (13, 5, 4)
        assert np.array_equal(remote, local), chunk


def test_sweep_failure_names_the_task(client):
    with pytest.raises(ValueError) as caught:
        rcd.sweep(client, rc.Rotor.default(), [0.5], [0.99], chunk=1)
    assert "depth" in str(caught.value) and "positions [0.5]" in str(caught.value)


def test_identify_batch_returns_one_result_per_measurement_in_order(client):
    healthy = rc.Rotor.default()
    seeded = [(0.3, 0.35), (0.62, 0.5), (0.45, 0.25)]
    measurements = [
        {"relative_std": 1e-3,
         "cracked_hz": list(healthy.with_crack(position=x, depth_ratio=d)
                            .modal(modes=6)["frequency_hz"])}
        for x, d in seeded
    ]
    calls = []
    results = rcd.identify_batch(client, healthy, measurements, cracks=1,
                                 progress=lambda done, total: calls.append((done, total)))
    assert len(results) == 3
    assert calls == [(1, 3), (2, 3), (3, 3)]
    for (x, d), result, measured in zip(seeded, results, measurements):
        local = rc.identify(healthy, measured, cracks=1)
        assert result["cracks"] == local["cracks"]
        # the mirror image x ↔ 1 − x fits as well on this symmetric rotor
        assert min(abs(result["cracks"][0]["position"] - x),
                   abs(result["cracks"][0]["position"] - (1 - x))) < 1e-4
        assert abs(result["cracks"][0]["depth_ratio"] - d) < 1e-4
    bad = measurements[:1] + [{"relative_std": 1e-3}] + measurements[2:]
    with pytest.raises(ValueError) as caught:
        rcd.identify_batch(client, healthy, bad)
    assert "measurement 1" in str(caught.value)
    kept = rcd.identify_batch(client, healthy, bad, errors="return")
    assert kept[1]["measurement"] == 1 and "cracked_hz" in kept[1]["error"]
    assert kept[0]["cracks"] == results[0]["cracks"]


def test_fmu_ensemble_runs_each_start_value_set(client):
    fmu = os.environ.get("ROTORCRACK_FMU")
    if not fmu or not os.path.exists(fmu):
        pytest.skip("the FMU is needed (set ROTORCRACK_FMU; `cargo xtask fmu` builds it)")
    import fmpy

    runs = [{"crack1.depth_ratio": d, "crack1.position": 0.35, "crack1.orientation_deg": 180.0,
             "unbalance_kg_m": 1e-4}
            for d in (0.0, 0.3, 0.5)]
    tables = rcd.fmu_ensemble(client, fmu, runs, stop_time=0.05, output_interval=1e-3,
                              outputs=["disk.v_m", "disk.w_m"])
    assert len(tables) == 3
    for values, table in zip(runs, tables):
        local = fmpy.simulate_fmu(fmu, start_values=values, stop_time=0.05,
                                  output_interval=1e-3, output=["disk.v_m", "disk.w_m"])
        assert np.array_equal(table["disk.v_m"], local["disk.v_m"])
        assert np.array_equal(table["time"], local["time"])
    # a deeper (fully open) crack sags more under gravity (v along −Y)
    sag = [t["disk.v_m"][-1] for t in tables]
    assert sag[0] > sag[1] > sag[2]
    with pytest.raises(Exception) as caught:
        rcd.fmu_ensemble(client, fmu, [{"crack1.depth_ratio": 2.0}], 0.01, 1e-3, ["disk.v_m"])
    assert "run 0" in str(caught.value)


def test_figures_overhead_against_the_local_run(client):
    """Benchmark (figures in the summary, no pass/fail on time): a 10 000-point sweep on the
    cluster against the local rayon run, and the Python call overhead of `modal`."""
    rotor = rc.Rotor.default()
    positions = np.linspace(0.01, 0.99, 100)
    depths = np.linspace(0.05, 0.8, 100)
    start = time.perf_counter()
    local = rc.sweep(rotor, positions, depths, modes=4)
    local_s = time.perf_counter() - start
    start = time.perf_counter()
    remote = rcd.sweep(client, rotor, positions, depths, modes=4)
    remote_s = time.perf_counter() - start
    assert np.array_equal(local, remote)
    chunk = -(-100 // (4 * 2))  # distributed.sweep's default: four tasks per worker
    tasks = -(-100 // chunk)
    record_figure(
        f"sweep of 10 000 points: local (rayon, 2 threads) {local_s:.2f} s, "
        f"2-worker LocalCluster {remote_s:.2f} s in {tasks} tasks: "
        f"{100 * local_s / remote_s:.0f} % of the local throughput, "
        f"{1e3 * max(0.0, remote_s - local_s) / tasks:.1f} ms overhead per task")
    rss = client.run(lambda: __import__("psutil").Process().memory_info().rss)
    record_figure("worker memory (RSS) after the sweep: "
                  + ", ".join(f"{v / 2**20:.0f} MiB" for v in rss.values()))
