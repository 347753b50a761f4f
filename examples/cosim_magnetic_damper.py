"""A coupled co-simulation: fmpy as the master, RotorCrack.fmu as the rotor, a speed profile and
a PD magnetic damper acting on the disk, F = -k_p q - k_d q' in both planes, computed by the
master from the FMU's outputs at every communication point and fed back as the disk force.

    cargo xtask fmu                                   # writes target/fmu/RotorCrack.fmu
    target/fmu-venv/bin/python examples/cosim_magnetic_damper.py [out.png]

The rotor has no structural damping and undamped bearings, so without the damper the spin-up
through the first critical speed (517 rad/s) is limited only by how fast it is crossed. The
loop is explicit (the force is held over each step), which the FMU supports because an input
acts from the instant it is set (no half-step delay) and no output has direct feedthrough
(ModelStructure dependencies=""). The run is repeated at communication steps of 1e-3, 1e-4 and
1e-5 s to show the loop is stable and converged across them (measured: peak 11.8, 10.9 and
10.8 µm against 62.5 µm without the damper, a 5.8x reduction; an explicit loop has its own limit,
k_d·h/m: k_d = 30 000 N s/m diverges at 1e-3 s and is stable at 1e-4 s). Prints the vibration
reduction; draws the amplitude against speed if matplotlib is installed.
"""

import math
import os
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

FMU = os.environ.get("ROTORCRACK_FMU", "target/fmu/RotorCrack.fmu")

# the damper: stiffness [N/m] and damping [N s/m] of the magnetic bearing's PD law
K_P, K_D = 0.0, 10000.0
# the speed profile: a ramp from rest through the first critical speed
ACCEL_RAD_S2, TOP_RAD_S = 2000.0, 800.0


def run(h, damper=True, unzipped=None, md=None, ramp=True, trace=None):
    """Spin-up with a communication step of `h` s; returns (speeds [rad/s], amplitudes [m]).
    `ramp`: the speed as a ramp over each step (its derivative set), else held at the step's
    start value (what a master without input derivatives, e.g. libcosim, does). `trace`: a list
    that receives (v, w) of the disk at every communication point."""
    md = md or read_model_description(FMU)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = unzipped or extract(FMU)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rotor")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["unbalance_kg_m"]], [2e-4])
    fmu.setReal([vr["damping_ratio"]], [0.0])
    # internal steps no longer than the communication step (and 1e-4 s at most)
    fmu.setReal([vr["max_internal_step_s"]], [min(h, 1e-4)])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    out = [vr[n] for n in ("disk.v_m", "disk.w_m", "disk.vdot_m_s", "disk.wdot_m_s")]
    force = [vr["disk.force_v_n"], vr["disk.force_w_n"]]
    speed_vr = vr["speed_rad_s"]
    v0 = fmu.getReal([out[0]])[0]  # static sag under gravity: the damper centres on it
    speeds, amplitudes = [], []
    t, speed = 0.0, 0.0
    steps = int(round(TOP_RAD_S / ACCEL_RAD_S2 / h))
    every = max(1, steps // 2000)
    for k in range(steps):
        v, w, vd, wd = fmu.getReal(out)
        if damper:
            fmu.setReal(force, [-K_P * (v - v0) - K_D * vd, -K_P * w - K_D * wd])
        if trace is not None:
            trace.append((v, w))
        fmu.setReal([speed_vr], [speed])
        if ramp:
            fmu.setRealInputDerivatives([speed_vr], [1], [ACCEL_RAD_S2])
        fmu.doStep(t, h)
        t += h
        speed += ACCEL_RAD_S2 * h
        if k % every == 0:
            speeds.append(speed)
            amplitudes.append(math.hypot(v - v0, w))
    fmu.terminate()
    fmu.freeInstance()
    return speeds, amplitudes


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else None
    md = read_model_description(FMU)
    unzipped = extract(FMU)
    free_s, free_a = run(1e-4, damper=False, unzipped=unzipped, md=md)
    runs = {h: run(h, unzipped=unzipped, md=md) for h in (1e-3, 1e-4, 1e-5)}
    peak_free = max(free_a)
    print(f"without the damper: peak disk amplitude {peak_free * 1e6:.1f} µm")
    for h, (_, a) in runs.items():
        peak = max(a)
        print(f"with the damper, communication step {h:g} s: peak {peak * 1e6:.2f} µm, "
              f"reduction {peak_free / peak:.1f}x")
    if out:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            sys.exit("matplotlib is needed for the plot: target/fmu-venv/bin/pip install matplotlib")
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot([s * 30 / math.pi for s in free_s], [a * 1e6 for a in free_a],
                label="no damper", color="#d55e00")
        for (h, (s, a)), c in zip(runs.items(), ("#0072b2", "#009e73", "#cc79a7")):
            ax.plot([x * 30 / math.pi for x in s], [y * 1e6 for y in a], color=c,
                    label=f"PD damper, step {h:g} s")
        ax.set_xlabel("speed [rpm]")
        ax.set_ylabel("disk amplitude [µm]")
        ax.set_title("Spin-up through the first critical speed: magnetic damper in the loop")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out, dpi=120)
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
