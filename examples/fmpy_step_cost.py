"""Cost of one fmi2DoStep of 1 ms through fmpy, as measured for docs/performance.md.

Usage: target/fmu-venv/bin/python examples/fmpy_step_cost.py [path/to/RotorCrack.fmu]

For the full model and for `reduced_modes = 8`, with the speed held and with the speed set
anew before every step: a crack of depth ratio 0.5, 258.7 rad/s, best of 5 runs of 1000 steps.
"""
import shutil
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/RotorCrack.fmu"
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
unzipped = extract(fmu)
try:
    for reduced in (0, 8):
        for changing in (False, True):
            s = FMU2Slave(
                guid=md.guid,
                unzipDirectory=unzipped,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName="cost",
            )
            s.instantiate()
            s.setReal([vr["crack1.depth_ratio"], vr["reduced_modes"]], [0.5, float(reduced)])
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.exitInitializationMode()
            t, best = 0.0, float("inf")
            for _ in range(5):
                start = time.perf_counter()
                for k in range(1000):
                    speed = 258.7 + (0.01 * k if changing else 0.0)
                    s.setReal([vr["speed_rad_s"]], [speed])
                    s.doStep(t, 1e-3)
                    t += 1e-3
                best = min(best, (time.perf_counter() - start) / 1000)
            how = "speed set anew every step" if changing else "speed held"
            print(f"reduced_modes = {reduced}, {how}: {best * 1e6:.1f} µs per doStep")
            s.terminate()
            s.freeInstance()
finally:
    shutil.rmtree(unzipped, ignore_errors=True)
