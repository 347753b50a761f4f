"""The magnetic-damper system of `cosim_magnetic_damper.py` in a second master: libcosim (the
Open Simulation Platform's co-simulation library, through libcosimpy), compared with fmpy.

    cargo xtask fmu                                   # writes target/fmu/RotorCrack.fmu
    target/fmu-venv/bin/python examples/cosim_magnetic_damper_libcosim.py

libcosim steps the FMU at a fixed communication step; an override manipulator sets the disk
force of the PD damper (F = -k_p q - k_d q', from the outputs a last-value observer read at the
previous communication point) and the speed of the spin-up profile, and the FMU's parameters are
given as initial values. libcosim has no input derivatives, so the speed is held over each step
at its value at the step's start; the fmpy run it is compared with does the same (ramp=False).
Prints the largest difference of the disk's v and w between the two masters over the spin-up
(measured: 2.7e-17 m of a 10.9 µm peak: round-off, libcosim reads its first point after one
step at rest) and the peak amplitude.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cosim_magnetic_damper as damper  # noqa: E402

from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402


def run_libcosim(h):
    """The spin-up with the damper in libcosim at communication step `h` [s]; returns the disk's
    (v, w) at every communication point before each step, as fmpy's `trace` holds them."""
    log_output_level(CosimLogLevel.WARNING)
    step_ns = int(round(h * 1e9))
    if abs(step_ns * 1e-9 - h) > 1e-15:
        raise ValueError(f"libcosim steps in whole nanoseconds: {h} s is not one")
    execution = CosimExecution.from_step_size(step_size=step_ns)
    rotor = execution.add_local_slave(
        CosimLocalSlave(fmu_path=os.path.abspath(damper.FMU), instance_name="rotor"))
    ref = {v.name.decode(): v.reference for v in execution.slave_variables(rotor)}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    for name, value in (("unbalance_kg_m", 2e-4), ("damping_ratio", 0.0),
                        ("max_internal_step_s", min(h, 1e-4))):
        execution.real_initial_value(rotor, ref[name], value)
    out = [ref[n] for n in ("disk.v_m", "disk.w_m", "disk.vdot_m_s", "disk.wdot_m_s")]
    force = [ref["disk.force_v_n"], ref["disk.force_w_n"]]
    steps = int(round(damper.TOP_RAD_S / damper.ACCEL_RAD_S2 / h))
    # the first step initialises the FMU and steps with the start values: speed 0 and no
    # force, which is what the damper asks for at the static start (v = v0, v' = 0)
    if not execution.step():
        raise RuntimeError("libcosim could not initialise or step the FMU")
    trace = [None]
    v0 = None
    for k in range(1, steps):
        v, w, vd, wd = observer.last_real_values(rotor, out)
        if v0 is None:
            # the static sag the damper centres on: the value at t = 0, which the first step
            # (at rest, no force, from the static equilibrium) keeps to round-off
            v0 = v
        trace.append((v, w))
        manipulator.slave_real_values(
            rotor, force, [-damper.K_P * (v - v0) - damper.K_D * vd, -damper.K_P * w - damper.K_D * wd])
        manipulator.slave_real_values(rotor, [ref["speed_rad_s"]], [damper.ACCEL_RAD_S2 * k * h])
        if not execution.step():
            raise RuntimeError(f"libcosim step {k} failed")
    return trace


def main():
    h = 1e-4
    fmpy_trace = []
    damper.run(h, ramp=False, trace=fmpy_trace)
    cosim_trace = run_libcosim(h)
    # the first point is the start state (libcosim initialises inside its first step)
    pairs = list(zip(fmpy_trace[1:], cosim_trace[1:]))
    diff = max(max(abs(a[0] - b[0]), abs(a[1] - b[1])) for a, b in pairs)
    v0 = fmpy_trace[0][0]
    peak = max(math.hypot(v - v0, w) for v, w in fmpy_trace)
    largest = max(max(abs(v), abs(w)) for v, w in fmpy_trace)
    print(f"libcosim vs fmpy, {len(pairs)} communication points of {h:g} s: largest difference "
          f"of the disk's v, w {diff:.3e} m; peak amplitude {peak * 1e6:.2f} µm")
    return diff, peak, largest


if __name__ == "__main__":
    main()
