"""fmpy drives RotorCrack.fmu through a spin-up past the first critical speed with a breathing
crack, and draws the disk's vibration amplitude against speed.

    cargo xtask fmu                                   # writes target/fmu/RotorCrack.fmu
    target/fmu-venv/bin/pip install matplotlib==3.10.8  # the venv `cargo xtask test` made
    target/fmu-venv/bin/python examples/fmpy_cosim.py [out.png]

The master sets the speed and its first derivative every 1 ms communication step (a ramp of
1500 rad/s² from 0 to 900 rad/s, 0.6 s), so the FMU integrates the angular-acceleration terms
of the gyroscopic and unbalance forces too. Amplitude is the distance of the disk centre from
its static (gravity) position.
"""

import math
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

FMU = "target/fmu/RotorCrack.fmu"
out = sys.argv[1] if len(sys.argv) > 1 else "fmpy_spinup.png"

md = read_model_description(FMU)
vr = {v.name: v.valueReference for v in md.modelVariables}
unzipped = extract(FMU)
fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                modelIdentifier=md.coSimulation.modelIdentifier, instanceName="spinup")
fmu.instantiate()
fmu.setupExperiment(startTime=0.0)
params = {
    "crack1.depth_ratio": 0.5,       # α/R
    "crack1.position": 0.35,         # fraction of the length
    "crack1.orientation_deg": 0.0,   # closed by gravity at t = 0
    "unbalance_kg_m": 2e-4,
    "damping_ratio": 0.02,
}
for name, value in params.items():
    fmu.setReal([vr[name]], [value])
fmu.enterInitializationMode()
fmu.exitInitializationMode()
v0 = fmu.getReal([vr["disk.v_m"]])[0]

h, accel, top = 1e-3, 1500.0, 900.0
speeds, amplitudes, openings = [], [], []
t, speed = 0.0, 0.0
start = time.perf_counter()
while speed < top:
    fmu.setReal([vr["speed_rad_s"]], [speed])
    fmu.setRealInputDerivatives([vr["speed_rad_s"]], [1], [accel])
    fmu.doStep(t, h)
    t += h
    speed = fmu.getReal([vr["speed_rad_s"]])[0]   # the ramp's end value
    v, w, opening = fmu.getReal([vr["disk.v_m"], vr["disk.w_m"], vr["crack1.opening"]])
    speeds.append(speed * 30 / math.pi)
    amplitudes.append(math.hypot(v - v0, w) * 1e6)
    openings.append(opening)
wall = time.perf_counter() - start
fmu.terminate()
fmu.freeInstance()

steps = len(speeds)
print(f"{steps} steps of {h} s in {wall:.3f} s: {wall / steps * 1e6:.0f} µs per fmi2DoStep "
      f"of 1 ms (10 internal steps) plus the Python calls")
peak = max(range(steps), key=lambda i: amplitudes[i])
print(f"largest amplitude {amplitudes[peak]:.1f} µm at {speeds[peak]:.0f} rpm")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("matplotlib is needed for the plot: target/fmu-venv/bin/pip install matplotlib")

fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
a1.plot(speeds, amplitudes)
a1.set_ylabel("disk amplitude [µm]")
a1.set_title("Spin-up through the first critical speed, breathing crack α/R = 0.5 (fmpy)")
a2.plot(speeds, openings)
a2.set_ylabel("crack opening [-]")
a2.set_xlabel("speed [rpm]")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")
