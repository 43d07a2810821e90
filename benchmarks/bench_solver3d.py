"""Throughput of the 3D force/torque kernel against the planar kernel on the same elements,
and of the E. coli element model.

The planar crawl's drag elements are solved by the planar kernel (3x3 per step) and,
embedded in z = 0, by the 3D kernel (6x6 per step); both give the same motion. Prints
element-frames per second (elements x steps solved per second of wall time) and the
ratio, then bacterium solves per second (2000 helix elements + a spheroid, one phase).

    python benchmarks/bench_solver3d.py [--frames 20000] [--points 64] [--json]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from _common import best_time


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20_000)
    parser.add_argument("--points", type=int, default=64)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import numba

    from undulate import gaits
    from undulate.bodies import filament
    from undulate.bodies3d import Body3D, Rigid3D, Slender3D
    from undulate.flagella.bacterium import Bacterium, swim_elements
    from undulate.media import ResistiveMedium
    from undulate.solver import solve_elements
    from undulate.solver.core3d import solve_body3d

    gait = gaits.celegans_crawl(n_points=args.points)
    shapes = gait.shapes(gait.times(args.frames / 100, 100))
    planar = filament(shapes, ResistiveMedium.from_K(10.0))

    def embed(x):
        return np.ascontiguousarray(np.concatenate([x, np.zeros((*x.shape[:-1], 1))], -1))

    body = Body3D(
        Slender3D(
            embed(planar.positions),
            embed(planar.displacements),
            embed(planar.tangents),
            planar.a,
            planar.n,
            np.full(planar.a.shape[1], -1),
        ),
        Rigid3D.empty(planar.steps),
    )
    solve_elements(planar)  # compile / load the cache
    solve_body3d(body)
    element_frames = planar.steps * planar.a.shape[1]
    t_planar = best_time(lambda: solve_elements(planar), args.repeats)
    t_3d = best_time(lambda: solve_body3d(body), args.repeats)
    cell = Bacterium()
    swim_elements(cell, 2000, 1)
    t_cell = best_time(lambda: swim_elements(cell, 2000, 64), args.repeats) / 64
    result = {
        "planar_element_frames_per_s": element_frames / t_planar,
        "3d_element_frames_per_s": element_frames / t_3d,
        "planar_over_3d": t_3d / t_planar,
        "bacterium_phases_per_s": 1.0 / t_cell,
        "elements": planar.a.shape[1],
        "frames": planar.steps,
        "threads": numba.get_num_threads(),
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{planar.steps} steps x {planar.a.shape[1]} elements, {result['threads']} threads")
    print(f"  planar kernel: {result['planar_element_frames_per_s']:.3e} element-frames/s")
    print(f"      3D kernel: {result['3d_element_frames_per_s']:.3e} element-frames/s")
    print(f"  3D time / planar time = {result['planar_over_3d']:.2f}")
    print(f"  E. coli, 2000 helix elements: {result['bacterium_phases_per_s']:.0f} phases/s")


if __name__ == "__main__":
    main()
