"""The packaged RotorCrack.fmu checked by a real FMI importer, fmpy (pinned in requirements.txt).

Run by `cargo xtask test`, which builds target/fmu/RotorCrack.fmu and sets ROTORCRACK_FMU and
ROTORCRACK_BIN (the rotorcrack binary, for the Rust master). Every case states what it checks;
none is skipped.
"""

import csv
import math
import os
import shutil
import subprocess
import tempfile
from ctypes import byref, c_void_p

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Error,
    fmi2OK,
)
from fmpy.validation import validate_fmu

FMU = os.environ.get("ROTORCRACK_FMU", "target/fmu/RotorCrack.fmu")
BIN = os.environ.get("ROTORCRACK_BIN", "target/release/rotorcrack")


@pytest.fixture(scope="module")
def unzipped():
    d = extract(FMU)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def md():
    return read_model_description(FMU)


def vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


OUTPUTS = [
    "disk.v_m",
    "disk.w_m",
    "disk.vdot_m_s",
    "disk.wdot_m_s",
    "bearing1.force_v_n",
    "bearing1.force_w_n",
    "bearing2.force_v_n",
    "bearing2.force_w_n",
    "angle_rad",
    "crack1.opening",
    "crack2.opening",
]


# fmpy's native logger proxy (fmpy/logging) keeps ONE global target: the Python logger of the
# callbacks registered last, to which it forwards the messages of every instance, those with
# fmpy's default callbacks included. A recorder that is garbage-collected leaves that target
# dangling, and the next message an FMU logs through the default callbacks crashes the process
# (SIGSEGV in fmpy's proxy, not in the FMU). Recorders therefore live as long as the process.
_RECORDERS = []


class Recorder:
    """Callbacks whose logger keeps the (fmpy-formatted) messages."""

    def __init__(self):
        _RECORDERS.append(self)
        from fmpy import calloc, free
        from fmpy.logging import addLoggerProxy

        self.messages = []

        def log(env, name, status, category, message):
            self.messages.append((status, category.decode() if category else None, message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))

    def text(self):
        return " | ".join(m[2] for m in self.messages)


def slave(unzipped, md, name="rotor", recorder=None):
    s = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    s.instantiate(callbacks=recorder.callbacks if recorder else None)
    return s


def initialise(s, md, reals=None, stop=None):
    s.setupExperiment(startTime=0.0, stopTime=stop)
    for n, v in (reals or {}).items():
        s.setReal([vr(md, n)], [v])
    s.enterInitializationMode()
    s.exitInitializationMode()


def outputs(s, md):
    return s.getReal([vr(md, n) for n in OUTPUTS])


CRACKED = {
    "crack1.depth_ratio": 0.5,
    "crack1.position": 0.35,
    "unbalance_kg_m": 1e-4,
    "damping_ratio": 0.02,
}


def test_fmpy_validation_reports_no_problems():
    assert validate_fmu(FMU) == []


def test_model_description_declares_the_contract(md):
    names = {v.name: v for v in md.modelVariables}
    for n in OUTPUTS + ["speed_rad_s", "disk.force_v_n", "disk.force_w_n", "model_file",
                        "crack2.orientation_deg", "gradient_index", "temperature_rise_k",
                        "gravity", "max_internal_step_s"]:
        assert n in names, n
    assert names["speed_rad_s"].causality == "input" and float(names["speed_rad_s"].start) == 0.0
    assert names["crack1.depth_ratio"].variability == "fixed"
    assert names["disk.v_m"].unit == "m" and names["speed_rad_s"].unit == "rad/s"
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate and not cs.canBeInstantiatedOnlyOncePerProcess
    assert md.defaultExperiment.stopTime == "1.0" or float(md.defaultExperiment.stopTime) == 1.0


def test_results_do_not_depend_on_the_communication_step():
    """Internal steps are max_internal_step_s whatever the communication step, so 1 ms and 2 ms
    communication give the same outputs bit for bit at their common times."""
    inputs = np.array(
        [(0.0, 300.0, 0.0, 0.0), (1.0, 300.0, 0.0, 0.0)],
        dtype=[("time", float), ("speed_rad_s", float), ("disk.force_v_n", float), ("disk.force_w_n", float)],
    )
    common = dict(start_values=dict(CRACKED), stop_time=0.2, input=inputs, output=OUTPUTS)
    a = simulate_fmu(FMU, output_interval=1e-3, **common)
    b = simulate_fmu(FMU, output_interval=2e-3, **common)
    assert len(a) == 201 and len(b) == 101
    for n in OUTPUTS:
        assert np.array_equal(a[n][::2], b[n]), n


def test_python_master_ramps_the_speed_through_the_first_critical(unzipped, md):
    """Spin-up 0 → 800 rad/s in 0.4 s through the first critical speed (≈ 517 rad/s): the
    shaft angle is the sum of the held speeds, and the lateral (w) response peaks in the
    resonance region, far above its level at low speed."""
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    h, t, angle = 1e-3, 0.0, 0.0
    low, resonance = 0.0, 0.0
    for k in range(400):
        speed = 2.0 * k
        s.setReal([vr(md, "speed_rad_s")], [speed])
        s.doStep(t, h)
        t += h
        angle += speed * h  # held input: φ advances by Ω h per step
        o = dict(zip(OUTPUTS, outputs(s, md)))
        assert all(math.isfinite(x) for x in o.values())
        assert 0.0 <= o["crack1.opening"] <= 1.0
        if speed < 300.0:
            low = max(low, abs(o["disk.w_m"]))
        elif 450.0 <= speed <= 650.0:
            resonance = max(resonance, abs(o["disk.w_m"]))
    assert abs(o["angle_rad"] - angle) <= 1e-9 * angle
    assert resonance > 3.0 * low, (low, resonance)
    s.terminate()
    s.freeInstance()


def test_null_arrays_and_pointers_are_refused(unzipped, md):
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    initialise(s, md)
    c = s.component
    expect_error(s.fmi2GetReal, c, None, 3, None)
    assert "NULL" in rec.text()
    s.reset()
    initialise(s, md)
    expect_error(s.fmi2SetReal, c, None, 2, None)
    s.reset()
    initialise(s, md)
    expect_error(s.fmi2GetFMUstate, c, None)
    s.reset()
    initialise(s, md)
    expect_error(s.fmi2SetFMUstate, c, c_void_p(12345))  # not a state of ours
    assert "not created by this instance" in rec.text()
    s.freeInstance()


def test_speed_derivative_makes_a_ramp(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md, {"unbalance_kg_m": 1e-4})
    s.setReal([vr(md, "speed_rad_s")], [100.0])
    s.setRealInputDerivatives([vr(md, "speed_rad_s")], [1], [1000.0])
    s.doStep(0.0, 0.01)
    # Ω: 100 → 110 rad/s linearly: φ = 100·0.01 + ½·1000·0.01² = 1.05 rad
    assert abs(s.getReal([vr(md, "angle_rad")])[0] - 1.05) < 1e-12
    assert abs(s.getReal([vr(md, "speed_rad_s")])[0] - 110.0) < 1e-9
    s.freeInstance()


def run_steps(s, md, n, h=1e-3, t0=0.0, speed=300.0):
    rows = []
    t = t0
    for _ in range(n):
        s.setReal([vr(md, "speed_rad_s")], [speed])
        s.doStep(t, h)
        t += h
        rows.append(outputs(s, md))
    return rows, t


def test_state_rollback_and_serialisation_reproduce_outputs_bit_for_bit(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    _, t = run_steps(s, md, 20)
    state = s.getFMUstate()
    first, _ = run_steps(s, md, 30, t0=t)
    s.setFMUstate(state)
    again, _ = run_steps(s, md, 30, t0=t)
    assert first == again
    blob = s.serializeFMUstate(state)
    s.freeFMUstate(state)
    restored = s.deSerializeFMUstate(blob)
    s.setFMUstate(restored)
    third, _ = run_steps(s, md, 30, t0=t)
    assert first == third
    # a second instance with the same parameters continues a serialised state identically
    other = slave(unzipped, md, "other")
    initialise(other, md, CRACKED)
    st = other.deSerializeFMUstate(blob)
    other.setFMUstate(st)
    fourth, _ = run_steps(other, md, 30, t0=t)
    assert first == fourth
    s.freeFMUstate(restored)
    other.freeFMUstate(st)
    s.freeInstance()
    other.freeInstance()


def test_two_instances_with_different_cracks_interleaved(unzipped, md):
    alone = {}
    for depth in (0.3, 0.6):
        s = slave(unzipped, md)
        initialise(s, md, {**CRACKED, "crack1.depth_ratio": depth})
        alone[depth], _ = run_steps(s, md, 40)
        s.freeInstance()
    a = slave(unzipped, md, "a")
    b = slave(unzipped, md, "b")
    initialise(a, md, {**CRACKED, "crack1.depth_ratio": 0.3})
    initialise(b, md, {**CRACKED, "crack1.depth_ratio": 0.6})
    ra, rb = [], []
    t = 0.0
    for _ in range(40):
        for s, rows in ((a, ra), (b, rb)):
            s.setReal([vr(md, "speed_rad_s")], [300.0])
            s.doStep(t, 1e-3)
            rows.append(outputs(s, md))
        t += 1e-3
    assert ra == alone[0.3] and rb == alone[0.6]
    assert ra != rb
    a.freeInstance()
    b.fmi2FreeInstance(b.component)  # same library: free the instance only


def test_reset_then_rerun_gives_identical_outputs(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    first, _ = run_steps(s, md, 25)
    s.terminate()
    s.reset()
    # start values are back: crack1.depth_ratio is 0 again
    assert s.getReal([vr(md, "crack1.depth_ratio")]) == [0.0]
    initialise(s, md, CRACKED)
    second, _ = run_steps(s, md, 25)
    assert first == second
    s.freeInstance()


def expect_error(call, *args):
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert e.value.status == fmi2Error


@pytest.mark.parametrize(
    "name,value,needle",
    [
        ("crack1.depth_ratio", float("nan"), "must be finite"),
        ("crack1.depth_ratio", float("inf"), "must be finite"),
        ("crack1.depth_ratio", -0.1, "outside"),
        ("crack1.position", 1.5, "outside"),
        ("max_internal_step_s", -1e-4, "outside"),
        ("damping_ratio", 2.0, "outside"),
        ("probe1.position", -0.5, "default place"),
        ("probe2.position", 1.5, "outside"),
    ],
)
def test_bad_parameter_values_are_refused(unzipped, md, name, value, needle):
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    expect_error(s.setReal, [vr(md, name)], [value])
    assert needle in rec.text() and name in rec.text()
    # the instance refuses to go on until reset, and says so
    expect_error(s.enterInitializationMode)
    assert "fmi2Reset" in rec.text()
    s.reset()
    s.setReal([vr(md, name)], [s.getReal([vr(md, name)])[0]])
    s.freeInstance()


def test_invalid_value_reference_and_wrong_type(unzipped, md):
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    expect_error(s.getReal, [999])
    assert "999" in rec.text()
    s.reset()
    expect_error(s.getReal, [vr(md, "gravity")])
    assert "not a Real" in rec.text()
    s.freeInstance()


def test_bad_model_files(unzipped, md, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[shaft]\nlength_m = -1.0\n")
    for path, needle in [("no/such/rotor.toml", "model_file"), (str(bad), "model")]:
        rec = Recorder()
        s = slave(unzipped, md, recorder=rec)
        s.setString([vr(md, "model_file")], [path])
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        expect_error(s.exitInitializationMode)
        assert needle in rec.text()
        s.freeInstance()
    # the packaged rotor by its resource name works
    s = slave(unzipped, md)
    s.setString([vr(md, "model_file")], ["paper_rotor.toml"])
    initialise(s, md)
    s.freeInstance()


def test_bad_steps_and_call_sequences(unzipped, md):
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    expect_error(s.doStep, 0.0, 1e-3)  # before initialisation
    assert "not allowed" in rec.text()
    s.reset()
    initialise(s, md)
    for h in (0.0, -1e-3):
        expect_error(s.doStep, 0.0, h)
        assert "communicationStepSize" in rec.text()
        s.reset()
        initialise(s, md)
    s.doStep(0.0, 1e-3)
    expect_error(s.doStep, 0.5, 1e-3)  # not the end of the last step
    assert "end of the last step" in rec.text()
    # in the error state the outputs can still be read (FMI 2.0 allows getters there)
    assert math.isfinite(s.getReal([vr(md, "disk.v_m")])[0])
    expect_error(s.doStep, 1e-3, 1e-3)  # but stepping is refused
    assert "error state" in rec.text()
    s.reset()
    initialise(s, md)
    depth = s.getReal([vr(md, "crack1.depth_ratio")])[0]
    s.setReal([vr(md, "crack1.depth_ratio")], [depth])  # the value it has: a no-op
    expect_error(s.setReal, [vr(md, "crack1.depth_ratio")], [0.3])  # fixed after init
    assert "fixed parameter" in rec.text() and "stepComplete" in rec.text()
    s.reset()
    initialise(s, md, stop=0.01)
    expect_error(s.doStep, 0.0, 0.5)  # past stopTime
    s.freeInstance()


def test_free_instance_null_and_twice(unzipped, md):
    s = slave(unzipped, md)
    s.fmi2FreeInstance(None)  # ignored
    comp = s.component
    s.fmi2FreeInstance(comp)
    s.fmi2FreeInstance(comp)  # a freed handle is recognised and ignored
    expect_error(s.fmi2DoStep, comp, 0.0, 1e-3, 1)  # refused, no crash
    s.freeLibrary()


def test_unsupported_functions_say_so(unzipped, md):
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    initialise(s, md)
    expect_error(s.fmi2CancelStep, s.component)
    assert "fmi2Pending" in rec.text()
    s.freeInstance()


def test_rust_master_gives_the_same_outputs_as_fmpy(tmp_path):
    out = tmp_path / "cosim.csv"
    speed = 300.0
    sets = [f"--set={k}={v!r}" for k, v in {**CRACKED, "speed_rad_s": speed}.items()]
    subprocess.run(
        [BIN, "cosim", FMU, "--stop-time", "0.1", "--step", "1e-3"] + sets + ["--csv", str(out)],
        check=True,
        capture_output=True,
    )
    with open(out) as f:
        rows = list(csv.DictReader(f))
    inp = np.array(
        [(0.0, speed, 0.0, 0.0), (1.0, speed, 0.0, 0.0)],
        dtype=[("time", float), ("speed_rad_s", float), ("disk.force_v_n", float), ("disk.force_w_n", float)],
    )
    ref = simulate_fmu(FMU, stop_time=0.1, output_interval=1e-3, start_values=dict(CRACKED),
                       input=inp, output=OUTPUTS)
    assert len(rows) == len(ref)
    for n in OUTPUTS:
        # same FMU, same inputs, same steps: the two masters agree bit for bit
        ours = np.array([float(r[n]) for r in rows])
        assert np.array_equal(ours, ref[n]), (n, np.max(np.abs(ours - ref[n])))


def test_messages_with_printf_conversions_reach_the_logger_literally(unzipped, md):
    """The FMU passes its text as the argument of "%s", never as the format: a model_file name
    full of conversions (fmpy's logger proxy formats with vsnprintf) comes back verbatim."""
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    name = "/no/such/%s%s%n%p%d.toml"
    s.setString([vr(md, "model_file")], [name])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    expect_error(s.exitInitializationMode)
    assert name in rec.text()
    s.freeInstance()


def test_outputs_have_no_direct_feedthrough(unzipped):
    """ModelStructure: every output lists dependencies="" (no direct feedthrough, so a master
    coupling an output back to an input finds no algebraic loop); InitialUnknowns keep the
    default (at initialisation the outputs depend on the parameters)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(os.path.join(unzipped, "modelDescription.xml")).getroot()
    outputs = root.find("ModelStructure/Outputs")
    unknowns = list(outputs)
    assert len(unknowns) >= len(OUTPUTS)
    assert all(u.get("dependencies") == "" for u in unknowns)
    assert all(u.get("dependencies") is None for u in root.find("ModelStructure/InitialUnknowns"))


def test_a_speed_set_after_initialisation_equals_its_start_value(unzipped, md):
    """A speed given as a start value and the same speed set right after
    fmi2ExitInitializationMode give the same trajectory (the first step starts from the
    acceleration consistent with the speed it is given), bit for bit."""
    a = slave(unzipped, md, "start")
    initialise(a, md, dict(CRACKED, speed_rad_s=300.0))
    b = slave(unzipped, md, "after")
    initialise(b, md, CRACKED)
    b.setReal([vr(md, "speed_rad_s")], [300.0])
    t = 0.0
    for _ in range(50):
        a.doStep(t, 1e-3)
        b.doStep(t, 1e-3)
        t += 1e-3
    assert outputs(a, md) == outputs(b, md)
    a.freeInstance()
    b.freeInstance()


def test_force_derivatives_make_a_ramp_and_fmpy_interpolates_inputs(unzipped, md):
    """fmi2SetRealInputDerivatives for a force: a ramp from 0 over one step of 0.01 s at
    1e5 N/s gives the same state as the master setting the ramp's values every 0.1 ms with
    their derivative; the input then holds the value the ramp reached. fmpy's
    simulate_fmu(set_input_derivatives=True) no longer meets an fmi2Error from the FMU; it stops in
    fmpy's own buffer sizing instead (see below and docs/guide.md)."""
    fv = vr(md, "disk.force_v_n")
    a = slave(unzipped, md, "ramp")
    initialise(a, md, {})
    a.setRealInputDerivatives([fv], [1], [1e5])
    a.doStep(0.0, 0.01)
    assert abs(a.getReal([fv])[0] - 1e3) < 1e-9
    b = slave(unzipped, md, "fine")
    initialise(b, md, {})
    t = 0.0
    for k in range(100):
        b.setReal([fv], [1e5 * t])
        b.setRealInputDerivatives([fv], [1], [1e5])
        b.doStep(t, 1e-4)
        t += 1e-4
    da, db = outputs(a, md), outputs(b, md)
    # same internal steps (max_internal_step_s = 1e-4), same ramp: equal to rounding
    for x, y in zip(da, db):
        assert abs(x - y) <= 1e-9 * max(abs(x), abs(y), 1e-12), (x, y)
    a.freeInstance()
    b.freeInstance()
    inputs = np.array(
        [(0.0, 300.0, 0.0, 0.0), (0.1, 300.0, 500.0, 0.0), (0.2, 300.0, 0.0, 0.0)],
        dtype=[("time", float), ("speed_rad_s", float), ("disk.force_v_n", float), ("disk.force_w_n", float)],
    )
    # fmpy 0.3.x sizes its derivative buffer for 9 inputs ((c_double * 9)() in
    # fmpy/simulation.py), so with this FMU's 3 Real inputs it fails in Python before calling
    # the FMU; a master that calls fmi2SetRealInputDerivatives itself (above) works. Should
    # fmpy fix its buffer, the run must go through and be finite.
    try:
        r = simulate_fmu(FMU, stop_time=0.2, output_interval=1e-3, input=inputs,
                         set_input_derivatives=True, output=OUTPUTS)
    except ValueError as e:
        assert "same size" in str(e)
    else:
        assert len(r) == 201 and np.all(np.isfinite(r["disk.v_m"]))


def test_bearing_journal_outputs(unzipped, md):
    """bearing1/2 journal displacement and velocity: the force a linear bearing transmits is
    k·v + c·v' of them (the default bearings: k only), so force / displacement is the same
    stiffness at every step."""
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    names = ["bearing1.v_m", "bearing1.w_m", "bearing1.vdot_m_s", "bearing1.wdot_m_s",
             "bearing2.v_m", "bearing1.force_v_n", "bearing2.force_v_n"]
    ratios = []
    t = 0.0
    for _ in range(20):
        s.setReal([vr(md, "speed_rad_s")], [300.0])
        s.doStep(t, 1e-3)
        t += 1e-3
        v1, w1, v1d, w1d, v2, f1, f2 = s.getReal([vr(md, n) for n in names])
        assert all(math.isfinite(x) for x in (v1, w1, v1d, w1d, v2))
        ratios.append(f1 / v1)
    assert max(ratios) - min(ratios) <= 1e-9 * abs(ratios[0]), ratios
    s.freeInstance()


def test_probes_default_to_the_disk_and_bearings_and_read_anywhere(unzipped, md):
    """probe1..4 start at the first disk and the bearings (the embedded rotor has two: probe4
    then sits at midspan, where its disk is) and read those outputs bit for bit; placed at the
    disk's fraction of the length a probe reads the disk, between nodes it interpolates."""
    pairs = [("probe1.v_m", "disk.v_m"), ("probe1.w_m", "disk.w_m"),
             ("probe2.v_m", "bearing1.v_m"), ("probe2.w_m", "bearing1.w_m"),
             ("probe3.v_m", "bearing2.v_m"), ("probe4.v_m", "disk.v_m")]
    placed = slave(unzipped, md, name="placed")
    initialise(placed, md, {**CRACKED, "probe3.position": 0.5, "probe4.position": 0.3})
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    t = 0.0
    for _ in range(20):
        for x in (s, placed):
            x.setReal([vr(md, "speed_rad_s")], [300.0])
            x.doStep(t, 1e-3)
        t += 1e-3
        for probe, place in pairs:
            a, b = s.getReal([vr(md, probe), vr(md, place)])
            assert a == b, (probe, place, a, b)
        at_disk, between, disk = placed.getReal(
            [vr(md, "probe3.v_m"), vr(md, "probe4.v_m"), vr(md, "disk.v_m")])
        assert at_disk == disk
        assert math.isfinite(between) and between != disk
    assert placed.getReal([vr(md, "probe4.position")]) == [0.3]
    s.freeInstance()
    placed.freeInstance()


def test_magnetic_damper_example_is_stable_and_converged():
    """examples/cosim_magnetic_damper.py: the PD damper loop closed by fmpy through the disk
    force input reduces the spin-up's peak amplitude several times, with zero structural
    damping, and the peak converges with the communication step (1e-3, 1e-4, 1e-5 s)."""
    import importlib.util

    path = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "cosim_magnetic_damper.py")
    spec = importlib.util.spec_from_file_location("damper", path)
    damper = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(damper)
    _, free = damper.run(1e-4, damper=False)
    peaks = [max(damper.run(h)[1]) for h in (1e-3, 1e-4, 1e-5)]
    assert max(free) / peaks[1] > 4.0, (max(free), peaks)
    assert abs(peaks[0] / peaks[2] - 1) < 0.15, peaks
    assert abs(peaks[1] / peaks[2] - 1) < 0.01, peaks


def test_an_external_bearing_fmu_side_reproduces_the_models_own(unzipped, md):
    """bearing1.external = true removes the model's bearing 1; the test master plays a linear
    bearing (the model's own stiffness k along Y and Z) and feeds its reaction back through
    bearing1.external_force_v_n/w_n, ramped over each step (input derivatives) and iterated with
    rollback (fmi2Get/SetFMUstate) until the end value settles. The disk and journal motion equal
    those of the model with its own bearing to 1e-9 of the amplitude."""
    k = 1.7513e7  # the default model's bearing stiffness
    h = 1e-4
    own = slave(unzipped, md, "own")
    initialise(own, md, dict(CRACKED, damping_ratio=0.0, max_internal_step_s=h))
    ext = slave(unzipped, md, "external")
    initialise(ext, md, dict(CRACKED, damping_ratio=0.0, max_internal_step_s=h))
    ext.reset()
    ext.setupExperiment(startTime=0.0)
    for n, v in dict(CRACKED, damping_ratio=0.0, max_internal_step_s=h).items():
        ext.setReal([vr(md, n)], [v])
    ext.setBoolean([vr(md, "bearing1.external")], [True])
    ext.enterInitializationMode()
    ext.exitInitializationMode()
    journal = [vr(md, "bearing1.v_m"), vr(md, "bearing1.w_m")]
    fext = [vr(md, "bearing1.external_force_v_n"), vr(md, "bearing1.external_force_w_n")]
    watch = [vr(md, n) for n in ("disk.v_m", "disk.w_m", "bearing1.v_m", "bearing1.w_m")]
    speed = vr(md, "speed_rad_s")
    t, worst, scale = 0.0, 0.0, 0.0
    for _ in range(200):
        own.setReal([speed], [300.0])
        own.doStep(t, h)
        ext.setReal([speed], [300.0])
        q0 = ext.getReal(journal)
        f0 = [-k * q0[0], -k * q0[1]]
        f1 = list(f0)
        start = ext.getFMUstate()
        for _ in range(60):
            ext.setFMUstate(start)
            ext.setReal(fext, f0)
            ext.setRealInputDerivatives(fext, [1, 1], [(f1[0] - f0[0]) / h, (f1[1] - f0[1]) / h])
            ext.doStep(t, h)
            q1 = ext.getReal(journal)
            nxt = [-k * q1[0], -k * q1[1]]
            change = max(abs(nxt[0] - f1[0]), abs(nxt[1] - f1[1]))
            f1 = nxt
            if change <= 1e-13 * max(abs(f1[0]), abs(f1[1]), 1e-9):
                break
        else:
            raise AssertionError("the coupling iteration did not converge")
        ext.freeFMUstate(start)
        t += h
        a, b = own.getReal(watch), ext.getReal(watch)
        worst = max(worst, max(abs(x - y) for x, y in zip(a, b)))
        scale = max(scale, max(abs(x) for x in a))
    print(f"external bearing through the FMU: worst {worst / scale:.2e} of {scale:.3e} m")
    assert worst <= 1e-9 * scale, (worst, scale)
    own.freeInstance()
    ext.freeInstance()


def test_disk_acceleration_and_tilt_outputs(unzipped, md):
    """disk.vddot_m_s2 / wddot_m_s2 are the integrator's accelerations: with one internal step
    per communication step, Newmark's v' update q'_{n+1} = q'_n + h/2 (q''_n + q''_{n+1}) holds
    between consecutive outputs; the tilts respond to a spinning unbalance on a cracked shaft."""
    h = 1e-4
    s = slave(unzipped, md)
    initialise(s, md, dict(CRACKED, max_internal_step_s=h))
    names = ["disk.vdot_m_s", "disk.wdot_m_s", "disk.vddot_m_s2", "disk.wddot_m_s2",
             "disk.beta_rad", "disk.gamma_rad"]
    refs = [vr(md, n) for n in names]
    s.setReal([vr(md, "speed_rad_s")], [300.0])
    t = 0.0
    s.doStep(t, h)
    t += h
    prev = s.getReal(refs)
    tilt = 0.0
    for _ in range(100):
        s.doStep(t, h)
        t += h
        cur = s.getReal(refs)
        for k in (0, 1):
            predicted = prev[k] + 0.5 * h * (prev[2 + k] + cur[2 + k])
            assert abs(cur[k] - predicted) <= 1e-9 * max(abs(cur[k]), 1e-12), (k, cur, prev)
        tilt = max(tilt, abs(cur[4]), abs(cur[5]))
        prev = cur
    assert tilt > 0.0 and math.isfinite(tilt)
    s.freeInstance()


def test_disk_moment_input_tilts_the_disk(unzipped, md):
    """disk.moment_z_n_m bends the V plane: held with heavy damping, the disk's tilt Γ settles
    at a steady value proportional to the moment (twice the moment, twice the tilt), and the
    W-plane tilt β stays zero; the input reads back."""
    tilts = []
    for moment in (50.0, 100.0):
        s = slave(unzipped, md, f"moment{moment}")
        initialise(s, md, {"damping_ratio": 0.3})
        mz = vr(md, "disk.moment_z_n_m")
        s.setReal([mz], [moment])
        t = 0.0
        for _ in range(300):
            s.doStep(t, 1e-3)
            t += 1e-3
        assert s.getReal([mz])[0] == moment
        beta, gamma = s.getReal([vr(md, "disk.beta_rad"), vr(md, "disk.gamma_rad")])
        assert beta == 0.0
        tilts.append(gamma)
        s.freeInstance()
    assert tilts[0] != 0.0 and abs(tilts[1] / tilts[0] - 2.0) < 1e-6, tilts


def test_a_drive_torque_spins_the_rotor_up_and_its_work_is_the_spin_energy(unzipped, md):
    """drive.torque_driven: the spin speed is a state driven by drive_torque_n_m. A balanced,
    gravity-free rotor at rest laterally takes a torque ramp 2 → 6 N m over 0.5 s from
    100 rad/s: the speed is Ω0 + (2t + 4t²)/J exactly, with J = drive.inertia_kg_m2 (the
    rotor's own polar inertia plus drive.added_inertia_kg_m2), and the drive's work ∫TΩ dt
    (trapezoidal over 0.5 ms steps) equals ½J(Ω² − Ω0²) to the rule's error. The prescribed
    speed input cannot be set once the spin is a state."""
    rec = Recorder()
    s = slave(unzipped, md, "drive", recorder=rec)
    s.setupExperiment(startTime=0.0)
    s.setBoolean([vr(md, "drive.torque_driven")], [True])
    for name, value in {
        "drive.added_inertia_kg_m2": 0.01,
        "unbalance_kg_m": 0.0,
        "speed_rad_s": 100.0,
    }.items():
        s.setReal([vr(md, name)], [value])
    s.setBoolean([vr(md, "gravity")], [False])
    s.setBoolean([vr(md, "start_at_rest")], [True])
    s.enterInitializationMode()
    s.exitInitializationMode()
    inertia = s.getReal([vr(md, "drive.inertia_kg_m2")])[0]
    assert inertia > 0.01
    torque, speed = vr(md, "drive_torque_n_m"), vr(md, "spin_speed_rad_s")
    s.setReal([torque], [2.0])
    s.setRealInputDerivatives([torque], [1], [8.0])
    h, t, work = 5e-4, 0.0, 0.0
    omega = s.getReal([speed])[0]
    assert omega == 100.0
    for _ in range(1000):
        t0, w0 = t, omega
        s.doStep(t, h)
        t += h
        omega = s.getReal([speed])[0]
        work += 0.5 * h * ((2.0 + 8.0 * t0) * w0 + (2.0 + 8.0 * t) * omega)
    expected = 100.0 + (2.0 * t + 4.0 * t * t) / inertia
    assert abs(omega - expected) < 1e-9 * expected, (omega, expected)
    assert abs(s.getReal([torque])[0] - 6.0) < 1e-12
    energy = 0.5 * inertia * (omega**2 - 100.0**2)
    assert abs(work - energy) < 1e-6 * energy, (work, energy)
    expect_error(s.setReal, [vr(md, "speed_rad_s")], [50.0])
    assert "the speed is a state" in rec.text(), rec.text()
    s.freeInstance()


def test_a_reduced_model_follows_the_full_one(unzipped, md):
    # the Craig-Bampton model (reduced_modes = 8) against the full one at 900 rad/s with a
    # breathing crack: over the last half second every output within 0.5 % of its swing (the
    # accuracy the reduction promises up to half the 8th natural frequency, 2479 rad/s);
    # measured 8e-7 of the swing
    names = ["disk.v_m", "disk.w_m", "probe2.v_m", "bearing1.force_v_n"]
    start = {**CRACKED, "speed_rad_s": 900.0}
    runs = [
        simulate_fmu(
            FMU,
            stop_time=1.0,
            output_interval=1e-3,
            start_values={**start, "reduced_modes": n},
            output=names,
        )
        for n in (0, 8)
    ]
    for name in names:
        full, reduced = runs[0][name][500:], runs[1][name][500:]
        swing = np.ptp(full)
        assert swing > 0
        assert np.max(np.abs(full - reduced)) < 5e-3 * swing, name
    assert not np.array_equal(runs[0]["disk.v_m"], runs[1]["disk.v_m"])  # two models ran
    rec = Recorder()
    s = slave(unzipped, md, recorder=rec)
    expect_error(s.setReal, [vr(md, "reduced_modes")], [2.5])
    assert "whole number" in rec.text()
    s.reset()
    s.setReal([vr(md, "reduced_modes")], [400.0])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    expect_error(s.exitInitializationMode)  # more modes than the interior has
    assert "interior" in rec.text()
    s.freeInstance()
