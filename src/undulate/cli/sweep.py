"""``undulate sweep``: many points of any command, on Dask, into a resumable Zarr store."""

from __future__ import annotations

import click

from ._common import Fail, Number, emit, run_guarded


@click.command("sweep")
@click.argument("spec", required=False, type=click.Path(dir_okay=False))
@click.option("--store", type=click.Path(), help="The Zarr store to fill (OUT.zarr).")
@click.option(
    "--workers",
    type=Number(low=1, high=1024, integer=True),
    help="Local worker processes (default: the core count), one thread each.",
)
@click.option("--scheduler", help="Address of a running Dask scheduler (tcp://HOST:PORT).")
@click.option("--overwrite", is_flag=True, help="Start again in a store of another spec.")
@click.option("--status", "status_of", type=click.Path(), help="Summarise a store and stop.")
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    help="With --status: write the store's table as CSV.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def command(spec, **o):
    """Run a sweep: every point of a spec through one command, in parallel, resumable.

    SPEC is TOML: the command, [fixed] options, and a [grid] (every combination) or
    [zip] (paired lists), option names as on the command line without the dashes; a
    glob under file, skeletons or path runs one point per recording:

    \b
      command = "simulate"
      [fixed]
      gait = "sinusoid"
      [grid]
      K = [0.5, 1, 2, 4, 10]
      frames-per-cycle = [50, 100]

    \b
      undulate sweep spec.toml --store out.zarr               # local cluster
      undulate sweep spec.toml --store out.zarr --scheduler tcp://10.0.0.5:8786
      undulate sweep --status out.zarr --csv table.csv

    Running the same command again computes only the points not yet in the store; a
    failed point keeps its one-line error and does not stop the sweep. Open the result
    with xarray.open_zarr("out.zarr").
    """
    run_guarded(lambda: _run(spec, o))


def _run(spec, o):
    import sys

    from ..sweep import run, status

    if o["status_of"]:
        if spec or o["store"]:
            raise Fail("--status takes the store alone")
        summary = status(o["status_of"])
        if o["csv_path"]:
            summary["csv"] = _write_csv(o["status_of"], o["csv_path"])
        emit(
            summary,
            o["as_json"],
            {"points": "1", "done": "1", "failed": "1", "pending": "1", "errors": "1"},
        )
        return
    if not spec or not o["store"]:
        raise Fail("give a SPEC file and --store OUT.zarr (or --status OUT.zarr)")
    if o["csv_path"]:
        raise Fail("--csv goes with --status")
    if o["scheduler"] and o["workers"]:
        raise Fail("--workers is for the local cluster; the scheduler has its own")
    run(
        spec,
        o["store"],
        scheduler=o["scheduler"],
        workers=o["workers"],
        overwrite=o["overwrite"],
        progress=sys.stderr.isatty(),
    )
    emit(
        status(o["store"]),
        o["as_json"],
        {"points": "1", "done": "1", "failed": "1", "pending": "1", "errors": "1"},
    )


def _write_csv(store, path) -> str:
    from ..io.output import atomic_path
    from ..sweep import SweepStore

    table = SweepStore(store).table()
    with atomic_path(path) as temp:
        table.to_csv(temp, index=False)
    return str(path)
