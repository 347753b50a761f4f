"""A mutation fuzz of the Python face with a time bound (the twin of tests/fuzz_faces.rs).

The shipped model files and measurement files get one to three changes each (a number set to
an extreme, a key removed, a value's type changed, an array entry dropped or repeated) and go
through Rotor.from_json and then modal, campbell, unbalance, simulate or identify, in a worker
process. Every case must end within the bound, with a result whose numbers are finite or with
ValueError or TypeError. Any other exception, a crash of the worker or a timeout fails.

ROTORCRACK_FUZZ_CASES=N runs N cases (default 60) and prints the classes of outcome;
ROTORCRACK_FUZZ_SEED picks another reproducible set.
"""

import json
import math
import multiprocessing
import os
import pathlib
import random
import tomllib
from collections import Counter

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCES = [
    ("paper", ROOT / "src/model/paper_rotor.toml",
     ROOT / "examples/measurements/offset_disk_two_cracks.json"),
    ("offset_disk", ROOT / "examples/models/paper_rotor_offset_disk.toml",
     ROOT / "examples/measurements/offset_disk_two_cracks.json"),
    ("compressor", ROOT / "examples/models/stepped_compressor.toml",
     ROOT / "examples/measurements/stepped_compressor_crack.json"),
]
FACES = ["modal", "campbell", "unbalance", "simulate", "identify"]
EXTREMES = [0.0, -0.0, -1.0, 1e-300, -1e-300, 1e-30, 1e-12, 1e-6, 1e6, 1e12, 1e30, 1e308,
            -1e308, math.inf, -math.inf, math.nan]
EXTREME_INTEGERS = [0, -1, 1, 2, 1_000_000, 1 << 40, 2**63 - 1, -2**63]
BOUND_S = 10.0
# an identification is hundreds of eigen-solves (9 s at 1.5 rpm, where the whirl pairs are
# nearly double; see tests/fuzz_faces.rs)
IDENTIFY_BOUND_S = 40.0


def _places(doc, numbers_only, path=()):
    """Paths to the numbers (numbers_only) or to the keyed values of a document."""
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            here = path + (k,)
            if not numbers_only or (isinstance(v, (int, float)) and not isinstance(v, bool)):
                out.append(here)
            out.extend(_places(v, numbers_only, here))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            here = path + (i,)
            if numbers_only and isinstance(v, (int, float)) and not isinstance(v, bool):
                out.append(here)
            out.extend(_places(v, numbers_only, here))
    return out


def _arrays(doc, path=()):
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.extend(_arrays(v, path + (k,)))
    elif isinstance(doc, list):
        if doc:
            out.append(path)
        for i, v in enumerate(doc):
            out.extend(_arrays(v, path + (i,)))
    return out


def _parent(doc, path):
    for step in path[:-1]:
        doc = doc[step]
    return doc


def mutate(doc, rng):
    """One change to doc, in place; returns what it did."""
    kind = rng.choices(["extreme", "scale", "remove", "type", "array"], [4, 2, 1, 1, 1])[0]
    if kind in ("extreme", "scale"):
        places = _places(doc, True)
        if not places:
            return "nothing"
        path = rng.choice(places)
        parent = _parent(doc, path)
        old = parent[path[-1]]
        if kind == "extreme":
            new = (rng.choice(EXTREME_INTEGERS) if isinstance(old, int)
                   else rng.choice(EXTREMES))
        else:
            power = rng.randint(-40, 40)
            new = -1 if old == 0 else (old * 10 ** max(power, 0) if isinstance(old, int)
                                       else old * 10.0 ** power)
        parent[path[-1]] = new
        return f"{path} = {new}"
    if kind in ("remove", "type"):
        places = _places(doc, False)
        path = rng.choice(places)
        parent = _parent(doc, path)
        if kind == "remove":
            del parent[path[-1]]
            return f"{path} removed"
        new = rng.choice(["x", True, [], {}, 1.5, None])
        parent[path[-1]] = new
        return f"{path} = {new!r}"
    arrays = _arrays(doc)
    if not arrays:
        return "nothing"
    path = rng.choice(arrays)
    items = _parent(doc, path + (0,))
    i = rng.randrange(len(items))
    if rng.random() < 0.5:
        items.insert(i, json.loads(json.dumps(items[i])))
        return f"{path}[{i}] repeated"
    del items[i]
    return f"{path}[{i}] removed"


def _finite(value):
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite(v) for v in value)
    if hasattr(value, "dtype") and value.dtype.kind in "fc":
        import numpy
        return bool(numpy.isfinite(value).all())
    return True


def run_case(face, model_json, measured_json):
    """In the worker: one case; returns the outcome's class and a detail."""
    import rotorcrack as rc
    try:
        rotor = rc.Rotor.from_json(model_json)
        if face == "modal":
            result = rotor.modal(modes=4)
        elif face == "campbell":
            result = rotor.campbell([0.0, 2000.0, 4000.0, 6000.0], modes=4)
        elif face == "unbalance":
            result = rotor.unbalance([500.0 + 366.0 * i for i in range(16)])
        elif face == "simulate":
            result = rotor.simulate(duration_s=0.02, speed_rpm=3000.0)
        else:
            result = rc.identify(rotor, json.loads(measured_json))
    except (ValueError, TypeError) as e:
        return "error", f"{type(e).__name__}: {str(e)[:200]}"
    except BaseException as e:  # noqa: BLE001 - the fuzz reports every other kind
        return "other exception", f"{type(e).__name__}: {str(e)[:400]}"
    if not _finite(result):
        return "non-finite", str(result)[:300]
    return "finite", ""


def _cases(count, seed):
    rng = random.Random(seed)
    for _ in range(count):
        name, model_path, measured_path = rng.choice(SOURCES)
        model = tomllib.loads(model_path.read_text())
        measured = json.loads(measured_path.read_text())
        face = rng.choice(FACES)
        target = measured if face == "identify" and rng.random() < 0.5 else model
        changes = [mutate(target, rng) for _ in range(rng.randint(1, 3))]
        what = f"{face} on {name} ({'measurement' if target is measured else 'model'}): " \
               + ", ".join(changes)
        yield face, json.dumps(model), json.dumps(measured), what


def test_mutated_models_end_within_the_bound_with_a_result_or_a_value_error():
    count = int(os.environ.get("ROTORCRACK_FUZZ_CASES", "60"))
    seed = int(os.environ.get("ROTORCRACK_FUZZ_SEED", "33"))
    context = multiprocessing.get_context("spawn")
    tally, failures = Counter(), []
    pool = context.Pool(1)
    try:
        for face, model, measured, what in _cases(count, seed):
            job = pool.apply_async(run_case, (face, model, measured))
            try:
                bound = IDENTIFY_BOUND_S if face == "identify" else BOUND_S
                outcome, detail = job.get(timeout=bound)
            except multiprocessing.TimeoutError:
                outcome, detail = "timeout", f"> {bound} s"
                pool.terminate()
                pool = context.Pool(1)
            except Exception as e:  # the worker died
                outcome, detail = "worker crashed", repr(e)
                pool.terminate()
                pool = context.Pool(1)
            tally[(outcome, face)] += 1
            if outcome not in ("finite", "error"):
                failures.append(f"{outcome}: {what}\n    {detail}")
    finally:
        pool.terminate()
    if count > 60:
        for (outcome, face), n in sorted(tally.items()):
            print(f"{outcome} {face}: {n}")
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize("seed", range(3))
def test_the_mutator_changes_the_document(seed):
    rng = random.Random(seed)
    doc = tomllib.loads(SOURCES[0][1].read_text())
    before = json.dumps(doc, sort_keys=True)
    for _ in range(5):
        mutate(doc, rng)
    assert json.dumps(doc, sort_keys=True) != before
