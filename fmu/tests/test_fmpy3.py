"""The packaged RotorCrack-fmi3.fmu (FMI 3.0 Co-Simulation) checked by fmpy's FMI 3.0 path.

Run by `cargo xtask test`, which builds target/fmu/RotorCrack-fmi3.fmu and target/fmu/RotorCrack.fmu
(the same library) and sets ROTORCRACK_FMU3 and ROTORCRACK_FMU. The FMI 2.0 checks that matter
for a master (rollback, two instances, reset, bad calls) are repeated here through the FMI 3.0
functions, and the two FMUs are compared output for output.
"""

import ctypes
import math
import os
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3Error
from fmpy.validation import validate_fmu

FMU3 = os.environ.get("ROTORCRACK_FMU3", "target/fmu/RotorCrack-fmi3.fmu")
FMU2 = os.environ.get("ROTORCRACK_FMU", "target/fmu/RotorCrack.fmu")

OUTPUTS = [
    "disk.v_m",
    "disk.w_m",
    "disk.vdot_m_s",
    "bearing1.force_v_n",
    "bearing2.force_w_n",
    "angle_rad",
    "crack1.opening",
    "probe1.v_m",
    "probe2.w_m",
]

CRACKED = {
    "crack1.depth_ratio": 0.5,
    "crack1.position": 0.35,
    "unbalance_kg_m": 1e-4,
    "damping_ratio": 0.02,
}


@pytest.fixture(scope="module")
def unzipped():
    d = extract(FMU3)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def md():
    return read_model_description(FMU3)


def vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


class Log:
    """A logMessage callback that keeps the messages."""

    def __init__(self):
        self.messages = []

    def __call__(self, env, status, category, message):
        self.messages.append((status, message.decode()))

    def text(self):
        return " | ".join(m for _, m in self.messages)


def slave(unzipped, md, name="rotor", log=None, **kwargs):
    s = FMU3Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    s.instantiate(logMessage=log or Log(), **kwargs)
    return s


def initialise(s, md, reals=None, stop=None):
    for n, v in (reals or {}).items():
        s.setFloat64([vr(md, n)], [v])
    s.enterInitializationMode(startTime=0.0, stopTime=stop)
    s.exitInitializationMode()


def run_steps(s, md, n, t0=0.0, h=1e-3, speed=300.0):
    rows, t = [], t0
    for _ in range(n):
        s.setFloat64([vr(md, "speed_rad_s")], [speed])
        flags = s.doStep(t, h)
        assert flags[:3] == (False, False, False)
        t += h
        assert flags[3] == pytest.approx(t, abs=1e-15)
        rows.append(s.getFloat64([vr(md, o) for o in OUTPUTS]))
    return rows, t


def expect_error(call, *args):
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert e.value.status == fmi3Error


def test_fmpy_validation_reports_no_problems():
    assert validate_fmu(FMU3) == []


def test_description_has_the_fmi2_variables_as_typed_variables(md):
    md2 = read_model_description(FMU2)
    assert md.fmiVersion == "3.0" and md2.fmiVersion == "2.0"
    assert md.guid != md2.guid  # the token identifies the FMI 3.0 description
    xml = zipfile.ZipFile(FMU3).read("modelDescription.xml").decode()
    for flag in ('canGetAndSetFMUState="true"', 'canSerializeFMUState="true"', 'hasEventMode="false"'):
        assert flag in xml
    assert zipfile.ZipFile(FMU3).getinfo("binaries/x86_64-linux/RotorCrack.so").file_size > 0
    ours = {v.name: v for v in md.modelVariables}
    time = ours.pop("time")
    assert time.causality == "independent" and time.type == "Float64"
    types = {"Real": "Float64", "Boolean": "Boolean", "String": "String"}
    assert len(ours) == len(md2.modelVariables)
    for v2 in md2.modelVariables:
        v3 = ours[v2.name]
        assert (v3.valueReference, v3.causality, v3.type) == (
            v2.valueReference,
            v2.causality,
            types[v2.type],
        ), v2.name
        assert v3.start == v2.start and v3.unit == v2.unit, v2.name
    assert sorted(o.variable.name for o in md.outputs) == sorted(
        o.variable.name for o in md2.outputs
    )


def test_identical_inputs_give_outputs_identical_to_the_fmi2_fmu():
    kwargs = dict(
        stop_time=0.2,
        output_interval=1e-3,
        start_values={**CRACKED, "speed_rad_s": 250.0},
        output=OUTPUTS,
    )
    r3 = simulate_fmu(FMU3, **kwargs)
    r2 = simulate_fmu(FMU2, **kwargs)
    assert len(r3) == len(r2) == 201
    for name in ["time"] + OUTPUTS:
        assert np.array_equal(r3[name], r2[name]), name  # bit for bit
    assert np.ptp(r3["crack1.opening"]) > 0  # the crack breathes: the check is not vacuous


def test_time_reads_the_communication_time(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md)
    run_steps(s, md, 7, h=2.5e-3)
    assert s.getFloat64([vr(md, "time")]) == [pytest.approx(0.0175, abs=1e-15)]
    s.freeInstance()


def test_state_rollback_and_serialisation_reproduce_outputs_bit_for_bit(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    _, t = run_steps(s, md, 20)
    state = s.getFMUState()
    first, _ = run_steps(s, md, 30, t0=t)
    s.setFMUState(state)
    again, _ = run_steps(s, md, 30, t0=t)
    assert first == again
    blob = s.serializeFMUState(state)
    s.freeFMUState(state)
    restored = s.deserializeFMUState(blob)
    s.setFMUState(restored)
    third, _ = run_steps(s, md, 30, t0=t)
    assert first == third
    # a fresh instance, not initialised and with other parameters, adopts the state's
    # parameters and continues identically
    other = slave(unzipped, md, "other")
    other.setFloat64([vr(md, "crack1.depth_ratio")], [0.1])
    st = other.deserializeFMUState(blob)
    other.setFMUState(st)
    assert other.getFloat64([vr(md, "crack1.depth_ratio")]) == [0.5]
    fourth, _ = run_steps(other, md, 30, t0=t)
    assert first == fourth
    s.freeFMUState(restored)
    other.freeFMUState(st)
    s.freeInstance()
    other.freeInstance()


def test_a_state_serialised_by_the_fmi2_fmu_continues_in_the_fmi3_fmu(unzipped, md):
    from fmpy.fmi2 import FMU2Slave

    md2 = read_model_description(FMU2)
    d2 = extract(FMU2)
    try:
        s2 = FMU2Slave(
            guid=md2.guid,
            unzipDirectory=d2,
            modelIdentifier=md2.coSimulation.modelIdentifier,
            instanceName="fmi2",
        )
        s2.instantiate()
        s2.setupExperiment(startTime=0.0)
        for n, v in CRACKED.items():
            s2.setReal([vr(md2, n)], [v])
        s2.enterInitializationMode()
        s2.exitInitializationMode()
        t = 0.0
        for _ in range(15):
            s2.setReal([vr(md2, "speed_rad_s")], [300.0])
            s2.doStep(t, 1e-3)
            t += 1e-3
        blob = s2.serializeFMUstate(s2.getFMUstate())
        rows2 = []
        for _ in range(10):
            s2.setReal([vr(md2, "speed_rad_s")], [300.0])
            s2.doStep(t, 1e-3)
            t += 1e-3
            rows2.append(s2.getReal([vr(md2, o) for o in OUTPUTS]))
        s2.terminate()
        s2.freeInstance()
    finally:
        shutil.rmtree(d2, ignore_errors=True)
    s3 = slave(unzipped, md)
    st = s3.deserializeFMUState(blob)
    s3.setFMUState(st)
    rows3, _ = run_steps(s3, md, 10, t0=0.015)
    assert rows3 == rows2
    s3.freeFMUState(st)
    s3.freeInstance()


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
            s.setFloat64([vr(md, "speed_rad_s")], [300.0])
            s.doStep(t, 1e-3)
            rows.append(s.getFloat64([vr(md, o) for o in OUTPUTS]))
        t += 1e-3
    assert ra == alone[0.3] and rb == alone[0.6]
    assert ra != rb
    a.freeInstance()
    b.fmi3FreeInstance(b.component)  # same library: free the instance only


def test_reset_then_rerun_gives_identical_outputs(unzipped, md):
    s = slave(unzipped, md)
    initialise(s, md, CRACKED)
    first, _ = run_steps(s, md, 25)
    s.terminate()
    s.reset()
    assert s.getFloat64([vr(md, "crack1.depth_ratio")]) == [0.0]
    initialise(s, md, CRACKED)
    second, _ = run_steps(s, md, 25)
    assert first == second
    s.freeInstance()


@pytest.mark.parametrize(
    "name,value,needle",
    [
        ("crack1.depth_ratio", float("nan"), "must be finite"),
        ("crack1.depth_ratio", -0.1, "outside"),
        ("crack1.position", 1.5, "outside"),
        ("probe2.position", 1.5, "outside"),
    ],
)
def test_bad_parameter_values_are_refused(unzipped, md, name, value, needle):
    log = Log()
    s = slave(unzipped, md, log=log)
    expect_error(s.setFloat64, [vr(md, name)], [value])
    assert needle in log.text() and name in log.text()
    expect_error(s.enterInitializationMode)
    assert "fmi3Reset" in log.text() and "fmi2" not in log.text()
    s.reset()
    initialise(s, md)
    s.freeInstance()


def test_bad_steps_and_call_sequences(unzipped, md):
    log = Log()
    s = slave(unzipped, md, log=log)
    expect_error(s.doStep, 0.0, 1e-3)  # before initialisation
    assert "fmi3DoStep is not allowed in the Instantiated state" in log.text()
    s.reset()
    initialise(s, md)
    for h in (0.0, -1e-3, float("nan")):
        expect_error(s.doStep, 0.0, h)
        assert "communicationStepSize" in log.text()
        s.reset()
        initialise(s, md)
    s.doStep(0.0, 1e-300)  # a legal tiny step
    s.doStep(1e-300, 1e-3)
    expect_error(s.doStep, 0.5, 1e-3)  # not the end of the last step
    assert "end of the last step" in log.text()
    assert math.isfinite(s.getFloat64([vr(md, "disk.v_m")])[0])  # getters answer in Error
    s.reset()
    initialise(s, md)
    depth = s.getFloat64([vr(md, "crack1.depth_ratio")])[0]
    s.setFloat64([vr(md, "crack1.depth_ratio")], [depth])  # the value it has: a no-op
    expect_error(s.setFloat64, [vr(md, "crack1.depth_ratio")], [0.3])  # fixed after init
    assert "fixed parameter" in log.text() and "Step Mode" in log.text()
    s.reset()
    initialise(s, md, stop=0.01)
    expect_error(s.doStep, 0.0, 0.5)  # past stopTime
    s.reset()
    expect_error(s.getFloat64, [vr(md, "crack1.depth_ratio"), 999])
    assert "999" in log.text()
    s.reset()
    expect_error(s.getFloat64, [vr(md, "gravity")])
    assert "not a Real" in log.text()
    s.reset()
    # two references, one value: the model has no arrays
    values = (ctypes.c_double * 1)()
    refs = (ctypes.c_uint32 * 2)(vr(md, "crack1.depth_ratio"), vr(md, "crack1.position"))
    status = s.dll.fmi3GetFloat64(s.component, refs, 2, values, 1)
    assert status == fmi3Error and "nValues = 1" in log.text()
    s.freeInstance()


def test_booleans_and_strings(unzipped, md):
    s = slave(unzipped, md)
    assert s.getBoolean([vr(md, "gravity")]) == [True]
    s.setBoolean([vr(md, "gravity")], [False])
    assert s.getBoolean([vr(md, "gravity")]) == [False]
    s.setString([vr(md, "model_file")], ["paper_rotor.toml"])
    assert s.getString([vr(md, "model_file")]) == [b"paper_rotor.toml"] or s.getString(
        [vr(md, "model_file")]
    ) == ["paper_rotor.toml"]
    initialise(s, md)  # the packaged rotor by its resource name, from a native resourcePath
    run_steps(s, md, 3)
    s.freeInstance()


def test_unsupported_functions_answer_error_and_say_why(unzipped, md):
    log = Log()
    s = slave(unzipped, md, log=log)
    initialise(s, md)
    checks = [
        (lambda: s.enterEventMode(), "no Event Mode"),
        (lambda: s.enterStepMode(), "no Event Mode"),
        (lambda: s.fmi3EnterConfigurationMode(s.component), "structural parameters"),
        (lambda: s.getInt32([vr(md, "crack1.depth_ratio")]), "no Int32 variables"),
        (lambda: s.getClock([1]), "no clocks"),
        (lambda: s.getOutputDerivatives([vr(md, "disk.v_m")], [1]), "output derivatives"),
        (
            lambda: s.getDirectionalDerivative([vr(md, "disk.v_m")], [20], [1.0]),
            "partial derivatives",
        ),
        (lambda: s.fmi3EnterContinuousTimeMode(s.component), "no Model Exchange"),
    ]
    for call, needle in checks:
        expect_error(call)
        assert needle in log.messages[-1][1], log.messages[-1]
        s.reset()
        initialise(s, md)
    assert s.getInt32([]) == []  # an empty request is fine
    s.freeInstance()


def test_instantiation_is_refused_cleanly(unzipped, md):
    for kwargs, token, needle in [
        ({}, "{00000000-0000-0000-0000-000000000000}", "does not match"),
        ({"eventModeUsed": True}, None, "no Event Mode"),
        ({"requiredIntermediateVariables": [30]}, None, "intermediate update"),
    ]:
        log = Log()
        s = FMU3Slave(
            guid=token or md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="refused",
        )
        with pytest.raises(Exception, match="Failed to instantiate"):
            s.instantiate(logMessage=log, **kwargs)
        assert needle in log.text()
        s.freeLibrary()


def test_an_fmi3_instance_refuses_fmi2_calls_and_frees_once(unzipped, md):
    log = Log()
    s = slave(unzipped, md, log=log)
    initialise(s, md)
    dll = s.dll
    dll.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    assert dll.fmi2DoStep(s.component, 0.0, 1e-3, 1) == fmi3Error
    assert "FMI 3.0 entry points" in log.text()
    dll.fmi2FreeInstance.argtypes = [ctypes.c_void_p]
    dll.fmi2FreeInstance(s.component)  # ignored: not an FMI 2.0 instance
    run_steps(s, md, 2)  # still alive
    comp = s.component
    s.fmi3FreeInstance(comp)
    s.fmi3FreeInstance(comp)  # a freed handle is recognised and ignored
    with pytest.raises(FMICallException):
        s.doStep(0.002, 1e-3)
    s.freeLibrary()
