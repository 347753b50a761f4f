"""Benchmark: the Python call overhead of `modal` over the Rust call alone (figures in the
summary; speed targets are reported, never asserted). What it asserts: every timed call gives
the same frequencies, bit for bit."""

import time

import rotorcrack as rc
from conftest import record_figure


def python_median_s(rotor, repeats, reference=None):
    """Median time of `repeats` calls; every call must give `reference`'s frequencies."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        m = rotor.modal(speed_rpm=0.0, modes=8)
        times.append(time.perf_counter() - start)
        if reference is not None:
            assert (m["frequency_hz"] == reference).all(), "repeated calls differ"
    times.sort()
    return times[len(times) // 2]


def test_figures_modal_call_overhead():
    rotor = rc.Rotor.default()
    reference = rotor.modal(speed_rpm=0.0, modes=8)["frequency_hz"]
    python_median_s(rotor, 50)  # warm caches and the allocator
    rust, python = [], []
    # interleaved rounds, so that a change of machine load hits both alike
    for _ in range(5):
        rust.append(rc._native.time_modal_in_rust(rotor, 0.0, 8, 200))
        python.append(python_median_s(rotor, 200, reference))
    rust_s, python_s = sorted(rust)[2], sorted(python)[2]
    record_figure(f"modal on the embedded rotor: Rust alone {1e6 * rust_s:.1f} µs, called from "
                  f"Python {1e6 * python_s:.1f} µs (medians of 5 × 200 calls): overhead "
                  f"{1e6 * (python_s - rust_s):.1f} µs")
