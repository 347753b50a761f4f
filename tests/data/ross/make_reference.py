"""Reference rotors and their modes from ROSS 2.3 (ross-rotordynamics on PyPI), for
`tests/ross_import.rs`. Not run by the tests: the saved files and numbers it writes are
committed. Re-create them with

    python3 -m venv /tmp/rossvenv
    /tmp/rossvenv/bin/pip install "ross-rotordynamics==2.3.*" "plotly<6" "numpy<2.3"
    /tmp/rossvenv/bin/python tests/data/ross/make_reference.py

Each rotor is saved with `Rotor.save` (TOML) and its lateral modes (ROSS's mode_type
"Lateral", dense solve) are written as damped frequencies [rad/s] and log decrements at a few
speeds into `<name>_modes.json`.
"""

import json
from pathlib import Path

import numpy as np
import ross as rs

HERE = Path(__file__).parent
SPEEDS = [0.0, 500.0, 1000.0]  # rad/s
MODES = 8
CONE_PARTS = 8


def steel():
    return rs.Material(name="steel", rho=7810.0, E=2.05e11, G_s=7.94e10)


def bronze():
    return rs.Material(name="bronze", rho=8800.0, E=1.1e11, G_s=4.1e10)


def hub():
    # a heavy soft hub layer (ROSS users model impeller hubs this way)
    return rs.Material(name="hub", rho=7800.0, E=2.0e9, G_s=2.0e9)


def stepped_hollow():
    """Journals, seats, a hollow body, two materials, a layered hub, three disks, speed-dependent
    cross-coupled bearings and a seal."""
    st, br = steel(), bronze()
    pieces = [  # (L, idl, odl, idr, odr, material)
        (0.05, 0.0, 0.06, 0.0, 0.06, st),
        (0.05, 0.0, 0.06, 0.0, 0.06, st),
        (0.06, 0.0, 0.08, 0.0, 0.08, st),
        (0.08, 0.03, 0.10, 0.03, 0.10, st),
        (0.08, 0.03, 0.10, 0.03, 0.10, st),
        (0.08, 0.03, 0.10, 0.03, 0.10, st),
        (0.08, 0.03, 0.10, 0.03, 0.10, st),
        (0.06, 0.0, 0.08, 0.0, 0.08, br),
    ]
    # the cone from 0.08 to 0.06 m as CONE_PARTS tapered elements: ROSS's single tapered
    # element over it is 0.18 % off its own converged value in the fifth mode (measured with
    # 1, 2, 4, 8, 16 elements: 5854.1, 5847.1, 5844.7, 5844.1, 5843.9 rad/s)
    for j in range(CONE_PARTS):
        a, b = 0.08 - 0.02 * j / CONE_PARTS, 0.08 - 0.02 * (j + 1) / CONE_PARTS
        pieces.append((0.06 / CONE_PARTS, 0.0, a, 0.0, b, st))
    pieces += [
        (0.05, 0.0, 0.06, 0.0, 0.06, st),
        (0.05, 0.0, 0.06, 0.0, 0.06, st),
    ]
    right_journal = len(pieces) - 1
    shaft = [
        rs.ShaftElement(L=L, idl=a, odl=b, idr=c, odr=d, material=m, n=i,
                        shear_effects=True, rotary_inertia=True, gyroscopic=True)
        for i, (L, a, b, c, d, m) in enumerate(pieces)
    ]
    # the hub: a second element on the node pair of element 4
    shaft.append(rs.ShaftElement(L=0.08, idl=0.10, odl=0.16, material=hub(), n=4,
                                 shear_effects=True, rotary_inertia=True, gyroscopic=True))
    disks = [
        rs.DiskElement(n=3, m=4.0, Id=0.02, Ip=0.035),
        rs.DiskElement(n=6, m=6.0, Id=0.04, Ip=0.07),
        rs.DiskElement(n=8 + CONE_PARTS, m=2.5, Id=0.008, Ip=0.014),
    ]
    freq = np.array([0.0, 300.0, 700.0, 1200.0])
    kxx = np.array([5.0e7, 5.6e7, 6.5e7, 7.6e7])
    kyy = np.array([7.0e7, 7.7e7, 8.7e7, 1.0e8])
    kxy = np.array([0.0, 2.0e6, 5.0e6, 9.0e6])
    cxx = np.array([2.0e4, 1.8e4, 1.6e4, 1.5e4])
    bearings = [
        rs.BearingElement(n=1, kxx=kxx, kyy=kyy, kxy=kxy, kyx=-kxy, cxx=cxx, cyy=1.2 * cxx,
                          frequency=freq, tag="journal left"),
        rs.BearingElement(n=right_journal, kxx=kxx * 0.9, kyy=kyy * 0.9, kxy=kxy, kyx=-kxy, cxx=cxx,
                          cyy=1.2 * cxx, frequency=freq, tag="journal right"),
        rs.SealElement(n=5, kxx=[2.0e6, 2.1e6, 2.3e6], kyy=[2.0e6, 2.1e6, 2.3e6],
                       kxy=[3.0e5, 6.0e5, 9.0e5], kyx=[-3.0e5, -6.0e5, -9.0e5],
                       cxx=[900.0, 880.0, 860.0], cyy=[900.0, 880.0, 860.0],
                       frequency=[100.0, 600.0, 1100.0], tag="seal"),
    ]
    return rs.Rotor(shaft, disks, bearings)


def uniform():
    """A plain solid shaft on constant bearings (the simplest file)."""
    st = steel()
    shaft = [rs.ShaftElement(L=0.1, idl=0.0, odl=0.05, material=st, n=i) for i in range(10)]
    disks = [rs.DiskElement(n=5, m=8.0, Id=0.03, Ip=0.06)]
    bearings = [rs.BearingElement(n=0, kxx=1e7, kyy=1.5e7, cxx=500.0),
                rs.BearingElement(n=10, kxx=1e7, kyy=1.5e7, cxx=500.0)]
    return rs.Rotor(shaft, disks, bearings)


def lateral(rotor, speed):
    m = rotor.run_modal(speed, sparse=False)
    out = []
    for k in range(len(m.wd)):
        if m.shapes[k].mode_type == "Lateral" and m.wd[k] > 1e-3:
            out.append((float(m.wd[k]), float(m.log_dec[k])))
    out.sort()
    return out[:MODES]


def main():
    for name, build in [("stepped_hollow", stepped_hollow), ("uniform", uniform)]:
        rotor = build()
        rotor.save(HERE / f"{name}.toml")
        modes = {str(s): lateral(rotor, s) for s in SPEEDS}
        doc = {
            "source": f"ROSS {rs.__version__}, Rotor.run_modal(speed, sparse=False), lateral modes",
            "speeds_rad_s": SPEEDS,
            "frequency_rad_s": {s: [w for w, _ in v] for s, v in modes.items()},
            "log_dec": {s: [d for _, d in v] for s, v in modes.items()},
        }
        (HERE / f"{name}_modes.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(name, modes["0.0"][:4])


if __name__ == "__main__":
    main()
