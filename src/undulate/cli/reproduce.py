"""``undulate reproduce``: the review's figures, with the numbers behind them."""

from __future__ import annotations

import click

from ._common import Fail, run_guarded


@click.command("reproduce")
@click.argument("names", nargs=-1)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False),
    default="reproduce",
    show_default=True,
    help="Folder for the PNG, SVG and CSV files (created if missing).",
)
@click.option("--list", "list_only", is_flag=True, help="List the figures and exit.")
@click.option("--json", "as_json", is_flag=True, help="Print what was made (or listed) as JSON.")
def command(names, out_dir, list_only, as_json):
    """Reproduce the review's figures (PNG and SVG, with the numbers behind them as CSV).

    NAMES picks figures (default: all); --list shows them.
    """
    run_guarded(lambda: _run(names, out_dir, list_only, as_json))


def _run(names, out_dir, list_only, as_json):
    import sys
    from pathlib import Path

    from .. import figures
    from ..summary import dumps, plain

    known = figures.available()
    if list_only:
        titles = {name: figures.load(name).TITLE for name in known}
        if as_json:
            click.echo(dumps({"figures": titles}))
        else:
            for name, title in titles.items():
                click.echo(f"{name:>20}  {title}")
        return
    unknown = sorted(set(names) - set(known))
    if unknown:
        raise Fail(f"unknown figure(s) {unknown}; known: {sorted(known)}")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise Fail(f"--out {out_dir}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    from tqdm import tqdm

    made = {}
    chosen = list(names) or list(known)
    bar = tqdm(chosen, desc="figures", unit="fig", file=sys.stderr, disable=not sys.stderr.isatty())
    for name in bar:
        bar.set_postfix_str(name)
        made[name] = figures.load(name).make(out_dir)
        if not as_json:
            bar.write(f"{name}: {', '.join(made[name]['files'])}", file=sys.stdout)
    if as_json:
        click.echo(dumps(plain(made)))
