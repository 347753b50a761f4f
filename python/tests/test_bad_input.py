"""Bad input raises ValueError or TypeError naming the argument, never a crash."""

import math
import pathlib

import pytest

import rotorcrack as rc

ROTOR = rc.Rotor.default()
ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_TOML = (ROOT / "src/model/paper_rotor.toml").read_text()
COMPRESSOR = (ROOT / "examples/models/stepped_compressor.toml").read_text()


@pytest.mark.parametrize("call, error, words", [
    (lambda: ROTOR.modal(speed_rpm=math.nan), ValueError, "speed_rpm"),
    (lambda: ROTOR.modal(speed_rpm=-1.0), ValueError, "speed_rpm"),
    (lambda: ROTOR.modal(modes=0), ValueError, "modes"),
    (lambda: ROTOR.modal(modes=-3), ValueError, "modes"),
    (lambda: ROTOR.modal(solver="lapack"), ValueError, "solver"),
    (lambda: ROTOR.modal(speed_rpm="fast"), TypeError, "real number"),
    (lambda: ROTOR.campbell([0.0, math.inf]), ValueError, "speeds_rpm[1]"),
    (lambda: ROTOR.campbell([]), ValueError, "speeds_rpm"),
    (lambda: ROTOR.campbell([100.0, 50.0]), ValueError, "increasing"),
    (lambda: ROTOR.campbell("0:100:3"), TypeError, "str"),
    (lambda: ROTOR.unbalance([500.0], unbalance_disk=3), ValueError, "unbalance_disk"),
    (lambda: ROTOR.unbalance([500.0], at_nodes=[10_000]), ValueError, "extra_nodes"),
    (lambda: ROTOR.unbalance([500.0], unbalance_kg_m=math.nan), ValueError, "unbalance_kg_m"),
    (lambda: ROTOR.simulate(duration_s=-1.0), ValueError, "duration_s"),
    (lambda: ROTOR.simulate(duration_s=0.1, step_s=0.0), ValueError, "step_s"),
    (lambda: ROTOR.simulate(duration_s=0.1, sample_every=0), ValueError, "sample_every"),
    (lambda: ROTOR.simulate(speed_rpm=100.0, ramp_rpm=(0.0, 100.0)), TypeError, "not both"),
    (lambda: ROTOR.simulate(tap=True, tap_position=1.5), ValueError, "tap_position"),
    (lambda: ROTOR.with_crack(position=0.3, depth_ratio=0.99), ValueError, "depth_ratio"),
    (lambda: ROTOR.with_crack(position=math.nan, depth_ratio=0.3), ValueError, "position"),
    (lambda: ROTOR.with_crack(position=1.3, depth_ratio=0.3), ValueError, "position"),
    (lambda: ROTOR.with_crack(position=0.3), TypeError, "depth_ratio"),
    (lambda: ROTOR.with_crack(depth_ratio=0.3), TypeError, "position"),
    (lambda: rc.Rotor.from_toml("[shaft]\nlength_m = 1\nbogus = 2\n"), ValueError, "bogus"),
    (lambda: rc.Rotor.from_json("{"), ValueError, "model file"),
    (lambda: rc.Rotor.from_file("/no/such/model.toml"), OSError, "/no/such/model.toml"),
    # physical ranges, checked when the rotor is built (the same bounds as every face)
    (lambda: rc.Rotor.from_toml(DEFAULT_TOML.replace("length_m = 1.25", "length_m = 1e-30")),
     ValueError, "shaft.length_m"),
    (lambda: rc.Rotor.from_toml(COMPRESSOR.replace("youngs_modulus_pa = 1.1e11",
                                                   "youngs_modulus_pa = 1e308")),
     ValueError, "1e308"),
    (lambda: rc.sweep(ROTOR, [0.5], [0.2], modes=0), ValueError, "modes"),
    (lambda: rc.sweep(ROTOR, [0.5, math.nan], [0.2]), ValueError, "positions[1]"),
    (lambda: rc.sweep(ROTOR, [0.5], [1.5]), ValueError, "depth"),
    (lambda: rc.identify(ROTOR, {"relative_std": 1e-3}), ValueError, "cracked_hz"),
    (lambda: rc.identify(ROTOR, {"relative_std": 1e-3, "cracked_hz": [80.0, 81.0]},
                         cracks=3), ValueError, "cracks"),
    (lambda: rc.identify(ROTOR, 42), TypeError, "measured"),
    (lambda: rc.identify(ROTOR, {"x": object()}), ValueError, "JSON"),
])
def test_bad_input_is_refused_by_name(call, error, words):
    with pytest.raises(error) as caught:
        call()
    assert words in str(caught.value), str(caught.value)
