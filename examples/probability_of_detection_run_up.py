"""Probability of detection (PoD) of a transverse crack from one run-up's order tracks, on Dask.

The companion of ``probability_of_detection.py`` (standstill frequencies): each trial here is one
simulated run-up of a machine the identification model did not make, tracked and fitted as a
monitoring system's data would be:

* the machine: the embedded rotor on a mesh twice as fine (50 elements), each bearing's
  stiffness off the model's by a random 5 % (one standard deviation), an unbalance of unknown
  size (0.5–1.5e-4 kg m at the disk) and a seeded crack of random orientation (so its angle to
  the unbalance is random too); 2 % damping;
* the record: the time core's run-up 1200 → 3000 rpm in 12 s (it crosses ω₁/2, where 2X
  resonates), six displacement channels (disk and both bearings, v and w) at 2 kHz with white
  noise ``--noise-db`` below the largest swing;
* the analysis: ``rc.track`` (4-revolution windows, orders 1–3), then ``rc.identify_orders`` on the
  healthy 25-element model with ``cracks="auto"`` (none or one, by BIC) and ``fit_bearings=True``.

A trial is *detected* when a crack is reported and *located* when it lies within 2 % of L of the
seeded one (no mirror accepted: the bearings' and the disk's orders tell the two halves apart)
and its depth within 0.03. Healthy machines (``--healthy`` of them) measure the false-call rate.
Bands are 95 % Wilson intervals. ``--standstill FILE`` draws the standstill study's curves (its
``--json`` output) in the same figure.

    python examples/probability_of_detection_run_up.py --plot pod_run_up.png --json pod_run_up.json \\
        --standstill examples/measurements/pod_standstill.json

Needs the rotorcrack Python package with its ``distributed`` extra and matplotlib for ``--plot``.
"""

import argparse
import json
import sys
import time

import numpy as np

import rotorcrack as rc
# the standstill study's interval and crossing, beside this file
from probability_of_detection import dask_client, first_crossing, wilson

LOCATED_WITHIN = 0.02  # of L
SIZED_WITHIN = 0.03  # in α/R


def trial(model_json, position, depth, seed, noise_db):
    """One machine, one run-up, one identification: the seeded crack and what was found."""
    rng = np.random.default_rng(seed)
    doc = json.loads(model_json)
    doc["shaft"]["elements"] = 50
    scales = []
    for b in doc["bearing"]:
        s = 1.0 + 0.05 * rng.standard_normal()
        scales.append(s)
        b["kvv_n_m"] *= s
        b["kww_n_m"] *= s
    machine = rc.Rotor.from_json(json.dumps(doc))
    orientation = float(rng.uniform(0.0, 360.0))
    if depth > 0:
        machine = machine.with_crack(position=position, depth_ratio=depth,
                                     orientation_deg=orientation)
    run = machine.simulate(duration_s=12.0, ramp_rpm=(1200.0, 3000.0), step_s=1e-4,
                           damping_ratio=0.02, unbalance_kg_m=1e-4 * rng.uniform(0.5, 1.5),
                           sample_every=5)
    channels = {k: np.asarray(v) for k, v in run.items() if k.endswith(("_v_m", "_w_m"))}
    swing = max(np.max(np.abs(v - v.mean())) for v in channels.values())
    sigma = swing * 10 ** (-noise_db / 20)
    noisy = {k: v + sigma * rng.standard_normal(v.size) for k, v in channels.items()}
    tracks = rc.track(run["time_s"], run["angle_rad"], noisy, revolutions=4, max_order=3)
    found = rc.identify_orders(rc.Rotor.from_json(model_json), tracks, cracks="auto",
                               damping_ratio=0.02, fit_bearings=True)
    return {"position": position, "depth_ratio": depth, "orientation_deg": orientation,
            "bearing_scales": scales, "cracks": found["cracks"], "chi2": found["chi2"],
            "residuals": found["residuals"], "wall_s": found["wall_s"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--depths", default="0.05,0.1,0.15,0.2,0.3",
                        help="seeded depth ratios α/R, comma separated")
    parser.add_argument("--positions", default="0.15,0.25,0.35,0.45",
                        help="seeded positions (fractions of L), comma separated")
    parser.add_argument("--trials", type=int, default=4, help="run-ups per seeded crack")
    parser.add_argument("--healthy", type=int, default=20, help="healthy run-ups")
    parser.add_argument("--noise-db", type=float, default=60.0,
                        help="sensor noise below the largest swing [dB]")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    parser.add_argument("--scheduler", help="a Dask scheduler's address instead of a LocalCluster")
    parser.add_argument("--plot", help="draw the PoD curves to this PNG")
    parser.add_argument("--json", help="write the counts and figures to this JSON file")
    parser.add_argument("--standstill", help="the standstill study's --json, drawn alongside")
    a = parser.parse_args()
    depths = [float(v) for v in a.depths.split(",")]
    positions = [float(v) for v in a.positions.split(",")]
    if a.trials < 1 or a.healthy < 0:
        parser.error("--trials must be at least 1 and --healthy at least 0")

    client = dask_client(a.scheduler, a.workers)
    model_json = rc.Rotor.default().to_json()
    tasks = [(x, d) for d in depths for x in positions for _ in range(a.trials)]
    tasks += [(0.0, 0.0)] * a.healthy
    seeds = [a.seed * 100_003 + i for i in range(len(tasks))]
    start = time.perf_counter()
    futures = client.map(trial, [model_json] * len(tasks), [t[0] for t in tasks],
                         [t[1] for t in tasks], seeds, [a.noise_db] * len(tasks), pure=False)
    results = []
    for i, f in enumerate(distributed.as_completed(futures), 1):
        results.append(f.result())
        if i % 10 == 0 or i == len(tasks):
            print(f"{i}/{len(tasks)} run-ups, {time.perf_counter() - start:.0f} s",
                  file=sys.stderr, flush=True)
    wall = time.perf_counter() - start
    client.close()

    def located(r):
        return any(abs(c["position"] - r["position"]) <= LOCATED_WITHIN
                   and abs(c["depth_ratio"] - r["depth_ratio"]) <= SIZED_WITHIN
                   for c in r["cracks"])

    rows = []
    for d in depths:
        hits = [r for r in results if r["depth_ratio"] == d]
        n = len(hits)
        detected = sum(bool(r["cracks"]) for r in hits)
        found = sum(located(r) for r in hits)
        errors = [abs(r["cracks"][0]["position"] - r["position"]) for r in hits if r["cracks"]]
        rows.append({"depth_ratio": d, "trials": n, "detected": detected, "located": found,
                     "pod": detected / n, "pod_band": wilson(detected, n), "pol": found / n,
                     "pol_band": wilson(found, n),
                     "median_position_error": float(np.median(errors)) if errors else None})
    healthy = [r for r in results if r["depth_ratio"] == 0.0]
    false_calls = sum(bool(r["cracks"]) for r in healthy)
    a90 = first_crossing(depths, [r["pod"] for r in rows])
    l90 = first_crossing(depths, [r["pol"] for r in rows])

    print(f"{len(results)} run-ups simulated, tracked and identified in {wall:.0f} s "
          f"({wall / len(results):.1f} s each on the cluster)")
    print(f"noise {a.noise_db:g} dB below the largest swing, positions {positions} of L, "
          f"{a.trials} run-ups each\n")
    print("| depth α/R | run-ups | detected | PoD (95 % band) | located ±2 % L, ±0.03 | "
          "PoL (95 % band) | median position error [L] |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        med = "—" if r["median_position_error"] is None else f"{r['median_position_error']:.4f}"
        print(f"| {r['depth_ratio']:.2f} | {r['trials']} | {r['detected']} | "
              f"{r['pod']:.2f} ({r['pod_band'][0]:.2f}–{r['pod_band'][1]:.2f}) | {r['located']} | "
              f"{r['pol']:.2f} ({r['pol_band'][0]:.2f}–{r['pol_band'][1]:.2f}) | {med} |")
    if healthy:
        lo, hi = wilson(false_calls, len(healthy))
        print(f"\nhealthy run-ups: {false_calls} of {len(healthy)} reported a crack "
              f"(false-call rate {false_calls / len(healthy):.2f}, 95 % band {lo:.2f}–{hi:.2f})")
    show = lambda v: "not reached" if v is None else f"{v:.3f}"  # noqa: E731
    print(f"a90 (detection) = {show(a90)}; located with PoD 0.9 from α/R = {show(l90)}")

    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": rows, "a90": a90, "located_a90": l90, "wall_s": wall,
                       "healthy": len(healthy), "false_calls": false_calls,
                       "noise_db": a.noise_db, "positions": positions, "trials": a.trials,
                       "results": results}, f, indent=1)
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=130)
        if a.standstill:
            with open(a.standstill) as f:
                still = json.load(f)
            sd = [r["depth_ratio"] for r in still["rows"]]
            for key, label, style in [("pod", "standstill: detected", "o:"),
                                      ("pol", "standstill: located ±2 % L", "s:")]:
                ax.plot(sd, [r[key] for r in still["rows"]], style, color="0.45", label=label,
                        markersize=4)
        for key, label, colour, style in [("pod", "run-up: detected", "#0072B2", "o-"),
                                          ("pol", "run-up: located ±2 % L, ±0.03 α/R",
                                           "#D55E00", "s--")]:
            ax.plot(depths, [r[key] for r in rows], style, color=colour, label=label)
            ax.fill_between(depths, [r[key + "_band"][0] for r in rows],
                            [r[key + "_band"][1] for r in rows], color=colour, alpha=0.18,
                            linewidth=0)
        ax.axhline(0.9, color="0.4", linestyle=":", linewidth=1)
        ax.set_xlabel("seeded crack depth α/R [-]")
        ax.set_ylabel("probability [-]")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlim(0.0, max(depths + ([r["depth_ratio"] for r in still["rows"]]
                                       if a.standstill else [])) + 0.02)
        title = (f"PoD from one run-up (1X–3X, {a.noise_db:g} dB noise, {a.trials * len(positions)}"
                 f" per depth) vs six standstill frequencies")
        if healthy:
            title += f"\nhealthy run-ups reported cracked: {false_calls} of {len(healthy)}"
        ax.set_title(title, fontsize=9)
        ax.legend(loc="lower right", frameon=False, fontsize=8)
        ax.grid(alpha=0.25)
        fig.tight_layout()
        fig.savefig(a.plot)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
