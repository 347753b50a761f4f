"""rotorcrack: cracked functionally graded rotor-bearing systems, in-process from Python.

The numbers come from the same Rust library as the ``rotorcrack`` command line, with the
interpreter released during every analysis::

    import numpy as np, rotorcrack as rc
    rotor = rc.Rotor.default()                       # or Rotor.from_file("model.toml")
    cracked = rotor.with_crack(position=0.3, depth_ratio=0.5)
    m = cracked.modal(speed_rpm=0.0, modes=8)        # dict of arrays over the modes
    c = rotor.campbell(speeds_rpm=np.linspace(0, 10000, 50))
    ratios = rc.sweep(rotor, positions=np.linspace(0.05, 0.95, 19),
                      depth_ratios=np.linspace(0.1, 0.8, 8), modes=4)
    o = cracked.orders(np.linspace(1000, 3500, 50), damping_ratio=0.02)  # 1X, 2X, 3X … tracks
    run = cracked.simulate(duration_s=2.0, speed_rpm=2470.0, damping_ratio=0.02)
    t = rc.track(run["time_s"], run["angle_rad"], run)        # order tracking of signals
    found = rc.identify_orders(rotor, o, orders_std_m=1e-9, damping_ratio=0.02)  # the crack back

SI units, except speeds in rpm where an argument says ``_rpm``; positions are fractions of the
shaft length unless they say ``_m``. Bad input raises ``ValueError`` (or ``TypeError`` for a
wrong type) naming the argument; a file that cannot be read raises ``OSError``; a numerical
failure ``RuntimeError``. ``rotorcrack.distributed`` runs studies on a Dask cluster.
"""

from ._native import (
    MAX_DEPTH_RATIO,
    Rotor,
    __version__,
    identify,
    identify_orders,
    sweep,
    track,
)

__all__ = ["MAX_DEPTH_RATIO", "Rotor", "identify", "identify_orders", "sweep", "track", "__version__"]
