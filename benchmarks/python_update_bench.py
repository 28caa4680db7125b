"""Cost of quatasc.controller.Controller.update called from Python, against the C++ step.

    build/python/python benchmarks/python_update_bench.py [--samples N] [--microbench PATH]

The same controller as quatasc-controller-microbench's BM_ControllerStep (the e-stop task
compiled in the quaternion representation, weighting paper, default ControllerSettings,
every output position-controlled at its start value) on the same joint trajectory. The C++
figure is that program's median per step (it is run here, filtered to the solver); the
Python figure is the median of perf_counter_ns around each update call, minus the timer's
own cost. Prints both and the difference, the binding overhead. Figures only; no pass/fail."""
import argparse
import json
import pathlib
import subprocess
import time

import numpy as np

import quatasc

ROOT = pathlib.Path(__file__).resolve().parents[1]


def trajectory(q0, k):
    t = 0.004 * (k % 5000)
    return q0 + 0.05 * np.sin(0.5 * t + 0.7 * np.arange(q0.size))


def python_update_us(solver, samples):
    settings = quatasc.controller.ControllerSettings()  # as the microbench: the C++ defaults
    c = quatasc.controller.Controller(quatasc.assembly.default_task_file(), solver=solver, weighting="paper",
                                      settings=settings)
    q0 = c.initial_q
    c.measure(q0, np.zeros(6))
    for name in c.output_names:
        c.set_mode(name, "position")
    c.hold_current()
    qs = [trajectory(q0, k) for k in range(samples)]
    wrench = np.zeros(6)
    for q in qs[:1000]:  # warm-up
        c.update(q, wrench)
    clock = time.perf_counter_ns
    timer = np.empty(samples)
    for k in range(samples):
        t0 = clock()
        timer[k] = clock() - t0
    us = np.empty(samples)
    statuses = set()
    for k, q in enumerate(qs):
        t0 = clock()
        step = c.update(q, wrench)
        us[k] = clock() - t0
        statuses.add(step.qp_status)
    return (us - np.median(timer)) / 1e3, statuses


def cpp_step_us(microbench, solver):
    out = subprocess.run([microbench, f"--benchmark_filter=BM_ControllerStep/{solver}$", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    bench = json.loads(out)["benchmarks"][0]
    return bench["median_us"], bench["p99_us"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=20000)
    parser.add_argument("--solvers", default="active_set,pinv")
    parser.add_argument("--repeat", type=int, default=3, help="alternate C++ and Python this many times")
    parser.add_argument("--microbench", default=str(ROOT / "build" / "benchmarks" / "quatasc-controller-microbench"))
    args = parser.parse_args()
    print(f"quatasc {quatasc.__version__}; {args.samples} updates per Python measurement, {args.repeat} rounds")
    print(f"{'solver':11} {'round':>5} {'C++ step median':>16} {'Python update median':>21} {'p99':>7} {'overhead':>9}")
    for solver in args.solvers.split(","):
        overheads = []
        for r in range(args.repeat):
            cpp_median, _ = cpp_step_us(args.microbench, solver)
            us, statuses = python_update_us(solver, args.samples)
            assert statuses == {"solved"}, statuses
            median = float(np.median(us))
            overheads.append(median - cpp_median)
            print(f"{solver:11} {r + 1:>5} {cpp_median:13.2f} us {median:18.2f} us {np.percentile(us, 99):7.2f} "
                  f"{median - cpp_median:+6.2f} us")
        print(f"{solver:11} overhead median of {args.repeat} rounds: {np.median(overheads):+.2f} us per update")


if __name__ == "__main__":
    main()
