"""``undulate oscillator``: the circuits of the review's CPG figure, run and measured."""

from __future__ import annotations

import click

from ._common import POSITIVE, Number, emit, run_guarded


@click.command("oscillator")
@click.argument(
    "circuit", type=click.Choice(["half-centre", "nematode", "lamprey-segment", "lamprey-chain"])
)
@click.option(
    "--drive",
    type=POSITIVE,
    help="Tonic drive s (half-centre, nematode; default 1), brainstem drive b "
    "(lamprey-segment; default 0.5) or the chain's frequency in Hz (lamprey-chain; 1).",
)
@click.option(
    "--segments",
    type=Number(low=2, high=1000, integer=True),
    default=100,
    show_default=True,
    help="Segments of the lamprey chain.",
)
@click.option("--duration", type=POSITIVE, help="Simulated time (default per circuit).")
@click.option("--json", "as_json", is_flag=True, help="Print the measures as JSON.")
def command(circuit, **o):
    """Run a CPG circuit and measure its rhythm.

    half-centre: two units inhibiting each other, released by adaptation (Matsuoka
    1985). nematode: excitatory units driving inhibitory ones that inhibit the opposite
    excitatory unit (oscillates only with enough adaptation). lamprey-segment: one
    segment of Ekeberg's (1993) network (tables recalled, unverified). lamprey-chain:
    phase oscillators with a fixed lag per segment (Cohen, Holmes & Rand 1982).

    \b
      undulate oscillator half-centre --json
      undulate oscillator lamprey-segment --drive 0.7 --json
      undulate oscillator lamprey-chain --segments 100 --json

    --json keys: frequency (Hz; per tau unit for the two abstract circuits),
    left_right_correlation, duty_cycle, phase_lag_per_segment (cycles, chains only),
    oscillates and reason (why not, when it does not).
    """
    run_guarded(lambda: _run(circuit, o))


def _run(circuit, o):
    from ..neuromech.circuits import run
    from ..summary import OSCILLATOR_UNITS

    default = 0.5 if circuit == "lamprey-segment" else 1.0
    result = run(circuit, o["drive"] or default, int(o["segments"]), o["duration"])
    result.pop("traces")
    result["circuit"] = circuit
    emit(result, o["as_json"], OSCILLATOR_UNITS)
