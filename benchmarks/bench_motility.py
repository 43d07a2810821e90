"""Speed of the run-and-tumble simulator (cell-steps per second) and of the tumble
detector (tracks analysed per second), with the accuracy they reach in the same run.

The simulator runs the Berg-Brown population (10^4 cells, 200 s at dt = 0.01 s) with a
chemotactic gradient on, so the filters and the rate are exercised; the detector reads
550 synthetic 30 s tracks at 15 Hz (the spec's case T1).

    python benchmarks/bench_motility.py [--cells 10000] [--duration 200] [--json]
"""

from __future__ import annotations

import argparse
import json
import time

from _common import print_cases


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=10_000)
    parser.add_argument("--duration", type=float, default=200.0)
    parser.add_argument("--tracks", type=int, default=550)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import numba

    from undulate.motility import (
        Field,
        RunTumble,
        analyse_tracks,
        population_summary,
        simulate_population,
        synthetic_tracks,
    )

    model = RunTumble(gain=0.5)
    field = Field.linear(1e3)
    simulate_population(model, 10, 1.0, field=field)  # compile / load the cache
    t0 = time.perf_counter()
    ds = simulate_population(model, args.cells, args.duration, field=field, seed=1)
    wall = time.perf_counter() - t0
    steps = round(args.duration / 0.01)
    summary = population_summary(ds, model, 1e3)
    truth_model = RunTumble(speed=20e-6)
    tracks, _ = synthetic_tracks(truth_model, args.tracks, 30.0, 15.0, 0.2e-6, seed=0)
    analyse_tracks(tracks[:5])
    t0 = time.perf_counter()
    found = analyse_tracks(tracks)
    wall_tracks = time.perf_counter() - t0
    report = {
        "simulator": {
            "cell_steps_per_s": args.cells * steps / wall,
            "wall_s": wall,
            "effective_diffusivity_over_theory": summary["effective_diffusivity"]
            / summary["effective_diffusivity_theory"],
            "threads": numba.get_num_threads(),
        },
        "detector": {
            "tracks_per_s": args.tracks / wall_tracks,
            "frames_per_s": args.tracks * 450 / wall_tracks,
            "run_time_over_truth": found["mean_run_time"] / truth_model.run_time,
            "speed_over_truth": found["mean_speed"] / truth_model.speed,
        },
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print_cases(report)


if __name__ == "__main__":
    main()
