"""What RotorCrack's FMU costs per communication step beyond what fmpy itself costs.

Usage: target/fmu-venv/bin/python examples/fmpy_floor.py [path/to/RotorCrack.fmu]

The floor is the smallest FMU there is (examples/floor_fmu: dx/dt = -k x, one Euler step per
doStep), built here with the C compiler against fmpy's own copy of the FMI headers. Both FMUs
are run by `fmpy.simulate_fmu` for 1 s in 1000 communication steps of 1 ms, and in one step of
1 s (which leaves the FMU's computing and the set-up, with one output row), in turn, best of
`ROUNDS` runs each. RotorCrack runs the embedded rotor at 3000 rpm with 1e-4 kg m of
unbalance, internal steps of 1e-4 s, full model. A run's cost per communication step is
(t(1000 steps) - t(1 step)) / 999: the master's loop, the FMU's doStep bookkeeping and the
recording of every output, without the computing both runs share. RotorCrack is also run with
one output recorded (`output=["disk.v_m"]`), as the floor records its one: the difference is
what fmpy spends recording the other 32 of RotorCrack's 33 outputs at every step.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

import fmpy
from fmpy import simulate_fmu

ROUNDS = 7
HERE = os.path.dirname(os.path.abspath(__file__))


def build_floor(folder):
    """examples/floor_fmu compiled and zipped into FOLDER/Dahlquist.fmu."""
    headers = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    tree = os.path.join(folder, "tree")
    os.makedirs(os.path.join(tree, "binaries", "linux64"))
    shutil.copy(os.path.join(HERE, "floor_fmu", "modelDescription.xml"), tree)
    subprocess.run(
        ["cc", "-O2", "-shared", "-fPIC", "-I", headers,
         os.path.join(HERE, "floor_fmu", "dahlquist.c"),
         "-o", os.path.join(tree, "binaries", "linux64", "dahlquist.so")],
        check=True,
    )
    fmu = os.path.join(folder, "Dahlquist.fmu")
    with zipfile.ZipFile(fmu, "w") as z:
        for root, _, files in os.walk(tree):
            for f in files:
                path = os.path.join(root, f)
                z.write(path, os.path.relpath(path, tree))
    return fmu


def timed(unzipped, interval, start_values, output):
    start = time.perf_counter()
    simulate_fmu(unzipped, stop_time=1.0, output_interval=interval, start_values=start_values,
                 output=output, fmi_type="CoSimulation")
    return time.perf_counter() - start


def main():
    rotorcrack = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/RotorCrack.fmu"
    work = tempfile.mkdtemp()
    try:
        floor = build_floor(work)
        values = {"speed_rad_s": 314.159, "unbalance_kg_m": 1e-4, "max_internal_step_s": 1e-4}
        unzipped = fmpy.extract(rotorcrack)
        # (unzipped FMU, start values, recorded outputs: None = every output, as by default)
        runs = {
            "floor": (fmpy.extract(floor), {}, None),
            "rotorcrack": (unzipped, values, None),
            "rotorcrack, one output recorded": (unzipped, values, ["disk.v_m"]),
        }
        best = {(name, n): float("inf") for name in runs for n in (1000, 1)}
        for _ in range(ROUNDS):
            for name, (folder, start_values, output) in runs.items():
                for n in (1000, 1):
                    t = timed(folder, 1.0 / n, start_values, output)
                    best[name, n] = min(best[name, n], t)
        per_step = {name: (best[name, 1000] - best[name, 1]) / 999 for name in runs}
        for name in runs:
            print(f"{name:>31}: 1000 steps {best[name, 1000] * 1e3:7.1f} ms, one step "
                  f"{best[name, 1] * 1e3:6.1f} ms, per communication step "
                  f"{per_step[name] * 1e6:6.1f} µs")
        for name in list(runs)[1:]:
            print(f"{name}: per communication step {per_step[name] / per_step['floor']:.2f}× "
                  f"the floor's; whole run {best[name, 1000] / best['floor', 1000]:.2f}× the floor's")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
