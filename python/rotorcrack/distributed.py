"""Studies that outgrow one machine, on a Dask cluster (``dask.distributed``).

Every function takes a ``distributed.Client``: a ``LocalCluster`` on one machine, or
``Client("tcp://scheduler:8786")`` for a real cluster; nothing else changes. What travels to
the workers:

* a :class:`rotorcrack.Rotor` as its model text (its pickle: a few kB), scattered once per call
  and shared by all tasks;
* the task's slice of the inputs (crack positions, measurement dicts, start values);
* for :func:`fmu_ensemble`, the FMU file's bytes, once per call; each worker unpacks it once
  into a temporary folder and reuses it for every run it gets.

Each worker needs the ``rotorcrack`` package (and ``fmpy`` for FMU ensembles) installed, at the
same version as the client. A task that fails raises on the client with the task's input named
in the message.
"""

import hashlib
import math
import os
import tempfile

import numpy as np

from . import _native

__all__ = ["sweep", "identify_batch", "fmu_ensemble"]


def _failure(error, what):
    """`error` re-raised with the task's input in its message (same type where possible)."""
    message = f"{error} [task: {what}]"
    try:
        return type(error)(message)
    except Exception:  # an exception type with another constructor
        return RuntimeError(f"{type(error).__name__}: {message}")


def _sweep_task(rotor, positions, depth_ratios, modes, orientation_deg, temperature_rise_k):
    try:
        return _native.sweep(rotor, positions, depth_ratios, modes, orientation_deg,
                             temperature_rise_k)
    except Exception as error:
        raise _failure(error, f"sweep of positions {positions}") from error


def _chunks(items, size):
    return [items[i:i + size] for i in range(0, len(items), size)]


def sweep(client, rotor, positions, depth_ratios, modes=4, chunk=None, orientation_deg=180.0,
          temperature_rise_k=None):
    """:func:`rotorcrack.sweep` on the cluster: the positions are cut into chunks of `chunk`
    (default: enough for four tasks per worker), each chunk one task over every depth ratio.
    The result, an array [position, depth, mode] of frequency ratios, equals the local call's
    bit for bit: every grid point is the same computation wherever it runs."""
    positions = [float(p) for p in positions]
    depth_ratios = [float(d) for d in depth_ratios]
    if not positions or not depth_ratios:
        raise ValueError("invalid value for `positions`/`depth_ratios`: give at least one value")
    if chunk is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunk = max(1, math.ceil(len(positions) / (4 * workers)))
    if not (isinstance(chunk, int) and chunk >= 1):
        raise ValueError(f"invalid value for `chunk`: {chunk!r} (a whole number >= 1)")
    shared = client.scatter(rotor, broadcast=True, hash=False)
    futures = [
        client.submit(_sweep_task, shared, part, depth_ratios, modes, orientation_deg,
                      temperature_rise_k, pure=False)
        for part in _chunks(positions, chunk)
    ]
    return np.concatenate(client.gather(futures), axis=0)


def _identify_task(rotor, index, measured, options, errors):
    try:
        return _native.identify(rotor, measured, **options)
    except Exception as error:
        if errors == "return":
            return {"error": f"{type(error).__name__}: {error}", "measurement": index}
        raise _failure(error, f"measurement {index}") from error


def identify_batch(client, rotor, measurements, cracks=1, errors="raise", progress=None,
                   **options):
    """:func:`rotorcrack.identify` for each of `measurements` (dicts of measurement files, or
    paths the workers can read), one task each: a list of results in the input's order.
    `errors="return"` puts ``{"error": message, "measurement": index}`` in the place of a
    failed one instead of raising; `progress(done, total)` is called as tasks finish; the other
    options (`fit_temperature`, `fit_orientation`, `map`) are those of
    :func:`rotorcrack.identify`."""
    if errors not in ("raise", "return"):
        raise ValueError(f"invalid value for `errors`: {errors!r} (\"raise\" or \"return\")")
    options = dict(options, cracks=cracks)
    shared = client.scatter(rotor, broadcast=True, hash=False)
    futures = [
        client.submit(_identify_task, shared, i, m, options, errors, pure=False)
        for i, m in enumerate(measurements)
    ]
    if progress is not None:
        from distributed import as_completed

        for done, _ in enumerate(as_completed(futures), start=1):
            progress(done, len(futures))
    return client.gather(futures)


_UNPACKED = {}


def _unpacked_fmu(data):
    """The FMU `data` unpacked once per worker process (keyed by its digest)."""
    import fmpy

    key = hashlib.sha256(data).hexdigest()
    if key not in _UNPACKED:
        folder = tempfile.mkdtemp(prefix=f"rotorcrack-fmu-{key[:12]}-")
        path = os.path.join(folder, "model.fmu")
        with open(path, "wb") as f:
            f.write(data)
        _UNPACKED[key] = fmpy.extract(path, unzipdir=os.path.join(folder, "unpacked"))
    return _UNPACKED[key]


def _fmu_task(data, index, start_values, stop_time, output_interval, outputs):
    import fmpy

    try:
        return fmpy.simulate_fmu(_unpacked_fmu(data), start_values=start_values,
                                 stop_time=stop_time, output_interval=output_interval,
                                 output=outputs)
    except Exception as error:
        raise _failure(error, f"run {index} with start values {start_values}") from error


def fmu_ensemble(client, fmu_path, start_values, stop_time, output_interval, outputs):
    """Run the FMU at `fmu_path` once per entry of `start_values` (a list of dicts of variable
    name to value) with fmpy on the workers, from 0 to `stop_time` [s], sampled every
    `output_interval` [s]: a list of result tables (numpy structured arrays with ``time`` and
    the `outputs`), in the input's order."""
    with open(fmu_path, "rb") as f:
        data = f.read()
    shared = client.scatter(data, broadcast=True, hash=False)
    outputs = list(outputs)
    futures = [
        client.submit(_fmu_task, shared, i, dict(values), stop_time, output_interval, outputs,
                      pure=False)
        for i, values in enumerate(start_values)
    ]
    return client.gather(futures)
