"""Probability of detection (PoD) of a transverse crack from natural frequencies, on Dask.

Seeded cracks over depth × position on the embedded paper rotor; each trial adds Gaussian noise
of 0.1 % (one standard deviation, relative) to the lowest six standstill frequencies and asks
``identify --cracks auto`` (0, 1 or 2 cracks, chosen by the Bayesian information criterion)
what it finds. A trial is *detected* when at least one crack is reported and *located* when a
reported crack lies within 2 % of L of the seeded one. The default rotor is symmetric (disk at
midspan, equal bearings), so a crack at x and one at L − x have the same frequencies: no
frequency-based method can tell them apart, and "located" accepts either. Curves are pooled
over the positions; the bands are 95 % Wilson score intervals from the trial counts, and
a90 is where the PoD curve (linear between the grid depths) first reaches 0.9, a90/95 where
its lower 95 % bound does (a per-depth binomial bound, not MIL-HDBK-1823's hit/miss regression).

    python examples/probability_of_detection.py                    # 2 000 identifications
    python examples/probability_of_detection.py --trials 5 --plot pod.png
    python examples/probability_of_detection.py --scheduler tcp://scheduler:8786

Needs the rotorcrack Python package with its ``distributed`` extra (dask, distributed) and
matplotlib for ``--plot``.
"""

import argparse
import json
import math
import sys
import time

import numpy as np

import rotorcrack as rc
from rotorcrack import distributed as rcd

MODES = 6
LOCATED_WITHIN = 0.02  # of L


def wilson(hits, n, z=1.959964):
    """95 % Wilson score interval of a binomial proportion."""
    if n == 0:
        return (0.0, 1.0)
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def first_crossing(depths, values, level=0.9):
    """The depth where `values` (linear between grid depths) first reaches `level`, or None."""
    for i, v in enumerate(values):
        if v >= level:
            if i == 0:
                return depths[0]
            d0, d1, v0 = depths[i - 1], depths[i], values[i - 1]
            return d0 + (d1 - d0) * (level - v0) / (v - v0)
    return None


def measurements(rotor, depths, positions, trials, noise, seed):
    """One noisy measurement per trial, with its seeded crack."""
    rng = np.random.default_rng(seed)
    out = []
    for d in depths:
        for x in positions:
            true_hz = rotor.with_crack(position=x, depth_ratio=d).modal(modes=MODES)["frequency_hz"]
            for _ in range(trials):
                noisy = true_hz * (1.0 + noise * rng.standard_normal(MODES))
                # a measurement does not know which of a close pair is which: sorted
                out.append(((d, x), {"relative_std": noise, "cracked_hz": sorted(noisy.tolist())}))
    return out


def located(result, x):
    return any(min(abs(c["position"] - x), abs(c["position"] - (1.0 - x))) <= LOCATED_WITHIN
               for c in result.get("cracks", []))


def dask_client(scheduler, workers):
    """A client of the scheduler at `scheduler`, or of a LocalCluster of `workers` processes."""
    import distributed

    if scheduler:
        return distributed.Client(scheduler)
    # one identification per worker thread; its own parallel loop kept to one thread too,
    # so that the workers share the cores instead of oversubscribing them
    cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                       processes=True, dashboard_address=None,
                                       env={"RAYON_NUM_THREADS": "1"})
    return distributed.Client(cluster)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--depths", default="0.05,0.1,0.15,0.2,0.25,0.3,0.35,0.4,0.5,0.6",
                        help="seeded depth ratios α/R, comma separated")
    parser.add_argument("--positions", default="0.15,0.25,0.35,0.45",
                        help="seeded positions (fractions of L), comma separated")
    parser.add_argument("--trials", type=int, default=50, help="noisy trials per seeded crack")
    parser.add_argument("--noise", type=float, default=1e-3,
                        help="relative frequency noise (one standard deviation)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    parser.add_argument("--scheduler", help="a Dask scheduler's address instead of a LocalCluster")
    parser.add_argument("--plot", help="draw the PoD curves to this PNG")
    parser.add_argument("--json", help="write the counts and figures to this JSON file")
    a = parser.parse_args()
    depths = [float(v) for v in a.depths.split(",")]
    positions = [float(v) for v in a.positions.split(",")]
    if a.trials < 1:
        parser.error("--trials must be at least 1")

    client = dask_client(a.scheduler, a.workers)
    rotor = rc.Rotor.default()
    seeded = measurements(rotor, depths, positions, a.trials, a.noise, a.seed)
    start = time.perf_counter()
    def progress(done, total):
        if done % 100 == 0 or done == total:
            elapsed = time.perf_counter() - start
            print(f"{done}/{total} identified, {elapsed:.0f} s", file=sys.stderr, flush=True)

    results = rcd.identify_batch(client, rotor, [m for _, m in seeded], cracks="auto",
                                 errors="return", progress=progress)
    wall = time.perf_counter() - start
    client.close()

    failed = sum("error" in r for r in results)
    rows = []
    for d in depths:
        hits = [(r, x) for ((dd, x), _), r in zip(seeded, results) if dd == d and "error" not in r]
        n = len(hits)
        detected = sum(bool(r["cracks"]) for r, _ in hits)
        found = sum(located(r, x) for r, x in hits)
        rows.append({"depth_ratio": d, "trials": n, "detected": detected, "located": found,
                     "pod": detected / n if n else float("nan"),
                     "pod_band": wilson(detected, n), "pol": found / n if n else float("nan"),
                     "pol_band": wilson(found, n)})
    a90 = first_crossing(depths, [r["pod"] for r in rows])
    a90_95 = first_crossing(depths, [r["pod_band"][0] for r in rows])
    l90 = first_crossing(depths, [r["pol"] for r in rows])

    print(f"{len(results)} identifications in {wall:.1f} s "
          f"({wall / len(results) * 1e3:.0f} ms each on the cluster); {failed} failed")
    print(f"noise {a.noise:g} relative, positions {positions} of L, {a.trials} trials each\n")
    print("| depth α/R | trials | detected | PoD (95 % band) | located ±2 % L | PoL (95 % band) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['depth_ratio']:.2f} | {r['trials']} | {r['detected']} | "
              f"{r['pod']:.2f} ({r['pod_band'][0]:.2f}–{r['pod_band'][1]:.2f}) | {r['located']} | "
              f"{r['pol']:.2f} ({r['pol_band'][0]:.2f}–{r['pol_band'][1]:.2f}) |")
    show = lambda v: "not reached" if v is None else f"{v:.3f}"  # noqa: E731
    print(f"\na90 (detection) = {show(a90)}, a90/95 = {show(a90_95)}; "
          f"located within 2 % of L with PoD 0.9 from α/R = {show(l90)}")

    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": rows, "a90": a90, "a90_95": a90_95, "located_a90": l90,
                       "wall_s": wall, "identifications": len(results), "failed": failed,
                       "noise": a.noise, "positions": positions, "trials": a.trials}, f, indent=1)
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=130)
        for key, label, colour, style in [("pod", "detected (a crack reported)", "#0072B2", "o-"),
                                          ("pol", "located within 2 % of L", "#D55E00", "s--")]:
            ax.plot(depths, [r[key] for r in rows], style, color=colour, label=label)
            ax.fill_between(depths, [r[key + "_band"][0] for r in rows],
                            [r[key + "_band"][1] for r in rows], color=colour, alpha=0.18,
                            linewidth=0)
        ax.axhline(0.9, color="0.4", linestyle=":", linewidth=1)
        if a90 is not None:
            ax.axvline(a90, color="#0072B2", linestyle="--", linewidth=1)
            ax.annotate(f"a90 = {a90:.3f}", (a90, 0.05), xytext=(6, 0),
                        textcoords="offset points", color="#0072B2")
        ax.set_xlabel("seeded crack depth α/R [-]")
        ax.set_ylabel("probability [-]")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(f"PoD from 6 standstill frequencies, {a.noise * 100:g} % noise, "
                     f"{rows[0]['trials']} trials per depth (95 % bands)", fontsize=10)
        ax.legend(loc="upper left", frameon=False)
        ax.grid(alpha=0.25)
        fig.tight_layout()
        fig.savefig(a.plot)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
