"""The FMU in libcosim (through libcosimpy), a master nobody here wrote: the magnetic-damper
system of examples/cosim_magnetic_damper_libcosim.py gives the same trajectory as fmpy."""

import importlib.util
import os
import sys

import pytest

pytest.importorskip(
    "libcosimpy",
    reason="libcosimpy 0.0.6 (fmu/tests/requirements.txt) ships wheels for CPython 3.11 only",
)


def test_libcosim_and_fmpy_give_the_same_damped_spin_up():
    """libcosim steps the FMU with an override manipulator setting the damper's force and the
    speed profile, fmpy with the same values: the disk's v and w agree at every one of the
    3999 communication points to round-off. Measured 2.7e-17 m, i.e. 6e-13 of the disk's
    displacement (43 µm of static sag plus a 10.9 µm vibration peak): libcosim reads its first
    point after one step at rest, whose round-off the damper feeds back."""
    examples = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
    sys.path.insert(0, os.path.abspath(examples))
    path = os.path.join(examples, "cosim_magnetic_damper_libcosim.py")
    spec = importlib.util.spec_from_file_location("damper_libcosim", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    diff, peak, largest = module.main()
    assert peak > 5e-6, peak
    # measured 5.6e-13 of the largest displacement: round-off, with a few times that as margin
    assert diff <= 4e-12 * largest, (diff, largest)
