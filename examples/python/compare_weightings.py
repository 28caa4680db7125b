"""Redundancy weightings compared on the simulated e-stop insertion (the same draws for each).
Usage, from the repository root after the build (build/python/python: the interpreter the module is built for):
    build/python/python examples/python/compare_weightings.py [SEEDS] [WEIGHTING,...]
(default: 2 seeds, all four weightings)"""
import statistics
import sys

import quatasc

seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 2
weightings = sys.argv[2].split(",") if len(sys.argv) > 2 else ["identity", "paper", "inertia", "velocity"]
sweep = quatasc.assembly.compare(solvers=["active_set"], weightings=weightings, representations=["quaternion"],
                                 seeds=seeds)
print(f"{'weighting':10} {'inserted':>8} {'wrist [rad]':>11} {'base [rad]':>10} {'KE [J s]':>9} {'peak [N]':>8}")
for w in weightings:
    runs = [r for r in sweep.runs if r["weighting"] == w]
    ok = [r for r in runs if r["success"]]
    med = lambda key: statistics.median(r[key] for r in ok) if ok else float("nan")  # noqa: E731
    print(f"{w:10} {len(ok):>4}/{len(runs):<3} {med('motion_wrist_rad'):11.3f} {med('motion_base_rad'):10.3f} "
          f"{med('kinetic_energy_J'):9.4f} {med('peak_force_N'):8.1f}")
for p in sweep.paired:
    if p["metric"] in ("motion_wrist_rad", "kinetic_energy_J"):
        print(f"{p['b']} - {p['a']}: {p['metric']} median {p['median_difference']:+.4g} (n {p['n']}, p {p['p_value']:.2g})")
