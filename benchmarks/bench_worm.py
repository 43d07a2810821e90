"""Speed of the closed-loop BBC worm: simulated seconds per wall-clock second in water, a
blend (M = 0.3) and on agar, with the automatic splitting step (1 ms in water, 3.9 ms at
M = 0.3, 8 ms on agar) beside the previous fixed 1 ms step in the same run, BDF2, Newton
tolerance 1e-9, with the measured gait of both so the speed is quoted at verified accuracy.
The published C++ code needs about 15 s of CPU per simulated second in water and 0.4 s on
agar (spec section 1.8).

    python benchmarks/bench_worm.py [--duration 10] [--json]
"""

from __future__ import annotations

import argparse
import json
import time

from _common import print_cases


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=14.0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    from undulate.neuromech import simulate_worm, worm_gait

    simulate_worm("agar", 0.05)  # compile
    report = {}
    for medium, published in (("water", 15.0), (0.3, None), ("agar", 0.4)):
        runs = {}
        for label, dt in (("auto", None), ("fixed_1ms", 1e-3)):
            t0 = time.perf_counter()
            ds = simulate_worm(medium, args.duration, dt=dt)
            wall = time.perf_counter() - t0
            runs[label] = (wall / args.duration, worm_gait(ds, 4.0), ds.attrs["dt"])
        (auto, g, dt), (fixed, g1, _) = runs["auto"], runs["fixed_1ms"]
        report[str(medium)] = {
            "dt_auto_s": dt,
            "wall_s_per_simulated_s": auto,
            "wall_s_per_simulated_s_at_1ms": fixed,
            "speedup_over_1ms": fixed / auto,
            "published_cpu_s_per_simulated_s": published,
            "frequency_Hz": g["frequency"],
            "frequency_Hz_at_1ms": g1["frequency"],
            "wavelength_L": g["wavelength"],
            "wavelength_L_at_1ms": g1["wavelength"],
        }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print_cases(report)


if __name__ == "__main__":
    main()
