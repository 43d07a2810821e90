"""The reproduction report: what each figure shows, the claim it tests, the number
measured beside its reference, and a pass or fail mark, as ``report.json`` and a
self-contained ``index.html`` (figures beside it, no network).

A claim is checked by one of four tests on the figure's summary (``kind``):
``relative`` ``|measured / reference - 1| <= tolerance``, ``absolute`` ``|measured -
reference| <= tolerance``, ``below`` ``measured <= reference`` and ``above``
``measured >= reference``. Claims live in :data:`CLAIMS`, one function per figure
from its summary to its claims; a figure with none is reported as such, not passed.
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np


def claim(text, section, measured, reference, source, tolerance=0.0, kind="relative") -> dict:
    """One checked claim (see the module docstring); a missing measurement fails."""
    value = None if measured is None else float(measured)
    ref = float(reference)
    if value is None or not np.isfinite(value):
        passed = False
    elif kind == "relative":
        passed = abs(value / ref - 1) <= tolerance
    elif kind == "absolute":
        passed = abs(value - ref) <= tolerance
    elif kind == "below":
        passed = value <= ref
    elif kind == "above":
        passed = value >= ref
    else:
        raise ValueError(f"unknown claim kind {kind!r}")
    return {
        "claim": text,
        "section": section,
        "measured": value,
        "reference": ref,
        "source": source,
        "tolerance": {"kind": kind, "value": tolerance},
        "pass": bool(passed),
    }


def _truth(text, section, value, source) -> dict:
    """A yes/no claim: measured 1 when ``value`` holds."""
    return claim(text, section, 1.0 if value else 0.0, 1.0, source, 0.0, "absolute")


def _effect_of_k(s):
    v = s["v_prog_over_v_wave"]
    return [
        claim(
            "at K = 1 a wave gives no motion",
            "Drag anisotropy",
            v["1.0"],
            0.0,
            "closed form: RFT with K = 1 is isotropic",
            1e-3,
            "absolute",
        ),
        claim(
            "K < 1: the body moves with the wave (v_prog < 0)",
            "Drag anisotropy",
            v["0.5"],
            0.0,
            "RFT sign rule",
            0.0,
            "below",
        ),
        claim(
            "K > 1: the body moves against the wave (v_prog > 0)",
            "Drag anisotropy",
            v["4.0"],
            0.0,
            "RFT sign rule",
            0.0,
            "above",
        ),
    ]


def _gray_hancock(s):
    e = s["max_relative_error_vs_gray_hancock"]
    first = next(iter(e.values()))
    return [
        claim(
            "small-amplitude sinusoid: Gray-Hancock's formula holds",
            "Resistive-force theory",
            first,
            0.05,
            "Gray & Hancock (1955), (B+1)/(KB+1)",
            0.0,
            "below",
        )
    ]


def _k_estimation(s):
    truth = "the K that made them (continuous-RFT generator, not the estimator's solver)"
    return [
        claim(
            "K recovered from independent recordings, K <= 10 (largest error)",
            "Estimating the medium",
            s["max_relative_error_K_up_to_10"],
            0.05,
            truth,
            0.0,
            "below",
        ),
        claim(
            "no systematic error: median relative error over all K (|median|)",
            "Estimating the medium",
            abs(s["median_relative_error"]),
            0.01,
            truth,
            0.0,
            "below",
        ),
        claim(
            "95% intervals cover the true K",
            "Estimating the medium",
            s["covered"] / max(s["estimates"], 1),
            0.9,
            "nominal coverage 95%",
            0.0,
            "above",
        ),
    ]


def _gait(s):
    f, lam = s["frequency"], s["wavelength"]
    water, agar = f[min(f, key=float)], f[max(f, key=float)]
    return [
        claim(
            "swimming frequency in water",
            "Swim-crawl transition",
            water,
            1.85,
            "Berri et al. 2009 / Fang-Yen et al. 2010: 1.7-2 Hz",
            0.12,
        ),
        claim(
            "crawling frequency on agar",
            "Swim-crawl transition",
            agar,
            0.4,
            "Berri et al. 2009: 0.3-0.5 Hz",
            0.25,
        ),
        claim(
            "swimming wavelength (body lengths)",
            "Swim-crawl transition",
            lam[min(lam, key=float)],
            1.5,
            "Fang-Yen et al. 2010: about 1.5 L",
            0.2,
        ),
        claim(
            "crawling wavelength (body lengths)",
            "Swim-crawl transition",
            lam[max(lam, key=float)],
            0.65,
            "Fang-Yen et al. 2010: 0.6-0.7 L",
            0.15,
        ),
        _truth(
            "the wave runs head to tail at every blend",
            "Swim-crawl transition",
            s["all_head_to_tail"],
            "observation (Berri et al. 2009)",
        ),
    ]


def _geometric_phase(s):
    return [
        claim(
            "small-loop motion = area x curvature, error falls as radius^2",
            "Geometric mechanics",
            s["small_loop_order"],
            2.0,
            "Stokes's theorem on the local connection",
            0.2,
            "absolute",
        ),
        claim(
            "frame-by-frame solver converges to the path-ordered integral",
            "Geometric mechanics",
            s["solver_vs_path_ordered"]["max_difference"][-1],
            1e-3,
            "path-ordered exponential (Hatton & Choset)",
            0.0,
            "below",
        ),
    ]


def _minimum_dissipation(s):
    cases = [v for v in s.values() if isinstance(v, dict) and "agrees_within_one_step" in v]
    return [
        _truth(
            "the force-free motion minimises dissipation over rigid motions",
            "Minimum dissipation",
            all(c["agrees_within_one_step"] for c in cases),
            "Helmholtz-Korteweg minimum dissipation, swept landscape",
        )
    ]


def _scallops(s):
    return [
        claim(
            "a reciprocal scallop goes nowhere",
            "Scallop theorem",
            s["scallop_max_displacement"],
            1e-9,
            "Purcell (1977): zero net motion",
            0.0,
            "below",
        ),
        claim(
            "the rotating scallop's excursions stay in a disc",
            "Scallop theorem",
            s["com_disc_radius_last_cycles"],
            s["com_disc_radius_first_cycles"],
            "bounded petals (no drift)",
            0.05,
        ),
    ]


def _sphere_swimmers(s):
    e = s["relative_error_at_smallest_radius"]
    return [
        claim(
            "push-me-pull-you without interaction: exact displacement",
            "Sphere swimmers",
            e["pushmepullyou:none"],
            1e-9,
            "Avron, Kenneth & Oaknin (2005) closed form",
            0.0,
            "below",
        ),
        claim(
            "three-sphere swimmer approaches Golestanian's V0",
            "Sphere swimmers",
            max(e["three-sphere:oseen"], e["three-sphere:rpy"]),
            0.05,
            "Najafi & Golestanian (2004)",
            0.0,
            "below",
        ),
    ]


def _bacterium(s):
    return [
        claim(
            "E. coli swimming speed at its operating point",
            "Flagellar propulsion",
            s["speed_at_operating_point"],
            29e-6,
            "Darnton et al. (2007): about 29 um/s",
            0.35,
        ),
        claim(
            "element model vs axial (Purcell) model",
            "Flagellar propulsion",
            s["max_elements_vs_axial"],
            0.05,
            "Purcell (1997) propulsion matrix",
            0.0,
            "below",
        ),
    ]


def _tilted_rod(s):
    return [
        claim(
            "element forces = the tilted-rod closed form",
            "Flagellar propulsion",
            s["max_relative_error_axial"],
            1e-6,
            "closed form (tilted rod)",
            0.0,
            "below",
        )
    ]


def _sperm(s):
    return [
        claim(
            "held tail = infinite-wave speed",
            "Flagellar propulsion",
            s["held_vs_infinite_wave_max_error"],
            0.02,
            "exact infinite-wave RFT",
            0.0,
            "below",
        ),
        claim(
            "sea-urchin sperm speed",
            "Flagellar propulsion",
            s["speed_with_1um_head"],
            s["observed_speed"],
            "Gray (1955): about 190 um/s",
            0.5,
        ),
    ]


def _run_and_tumble(s):
    return [
        claim(
            "effective diffusivity",
            "Bacterial motility",
            s["effective_diffusivity"],
            s["effective_diffusivity_theory"],
            "Lovely & Dahlquist (1975), extended",
            0.05,
        ),
        claim(
            "chemotactic drift within 3 standard errors of the formula",
            "Bacterial motility",
            s["max_drift_error_in_standard_errors"],
            3.0,
            "de Gennes (2004) linear response",
            0.0,
            "below",
        ),
    ]


def _tumble_detector(s):
    return [
        claim(
            "tumble recall at 15 Hz",
            "Bacterial motility",
            s["recall_at_15_Hz"],
            0.8,
            "synthetic tracks with known tumbles",
            0.0,
            "above",
        ),
        claim(
            "tumble precision at 15 Hz",
            "Bacterial motility",
            s["precision_at_15_Hz"],
            0.8,
            "synthetic tracks with known tumbles",
            0.0,
            "above",
        ),
        claim(
            "mean run time recovered",
            "Bacterial motility",
            s["run_time_over_true_at_15_Hz"],
            1.0,
            "synthetic truth",
            0.15,
        ),
        claim(
            "mean tumble angle bias (deg)",
            "Bacterial motility",
            s["angle_bias_at_15_Hz_deg"],
            0.0,
            "synthetic truth",
            10.0,
            "absolute",
        ),
    ]


def _niebur_erdos(s):
    v = {float(k): x for k, x in s["speed_over_wave_speed"].items() if x is not None}
    low, high = v[min(v)], v[max(v)]
    return [
        claim(
            "in a stiff groove, speed approaches the wave speed",
            "Niebur-Erdos",
            high,
            0.8,
            "review: v -> v_wave as K grows",
            0.0,
            "above",
        ),
        _truth("speed over wave speed rises with K", "Niebur-Erdos", high > low, "review"),
        _truth(
            "no travelling undulation at K = 1.5",
            "Niebur-Erdos",
            not s["water_like_travelling_wave"],
            "review: the model fails in a water-like medium",
        ),
        claim(
            "designed wavelengths reproduced within 10% (of 4)",
            "Niebur-Erdos",
            s["wavelength_within_10_percent"],
            3,
            "issue: at least three settings",
            0.0,
            "above",
        ),
    ]


def _flow_fields(s):
    return [
        claim(
            "a force-free swimmer's far field decays as 1/r^2",
            "Beyond local drag",
            s["worm_far_field_ratio_4L_over_8L"],
            4.0,
            "force dipole (no net force)",
            0.05,
        ),
        claim(
            "sperm swimming speed (regularized Stokeslets)",
            "Beyond local drag",
            s["sperm_body_speed"],
            190e-6,
            "Gray (1955): about 190 um/s",
            0.35,
        ),
    ]


def _rft_error(s):
    return [
        claim(
            "local drag is good for slender bodies with one wave",
            "Beyond local drag",
            abs(s["consistent_error_slender_one_wave"]),
            0.1,
            "slender-body theory (Johnson 1980)",
            0.0,
            "below",
        ),
        claim(
            "local drag degrades with thick bodies and short waves",
            "Beyond local drag",
            s["consistent_error_thick_many_waves"],
            0.2,
            "slender-body theory (Johnson 1980)",
            0.0,
            "above",
        ),
    ]


def _tethered_worm(s):
    return [
        claim(
            "no pull on the anchor without anisotropy (K = 1)",
            "Pumps",
            s["anchor_force_at_K_1"],
            1e-12,
            "RFT with K = 1",
            0.0,
            "below",
        ),
        claim(
            "clamped anchor force = R(t) x free twist",
            "Pumps",
            max(s["clamped_force_vs_R_xi_relative_error"].values()),
            1e-6,
            "linearity of Stokes flow",
            0.0,
            "below",
        ),
    ]


def _cilia(s):
    return [
        claim(
            "a reciprocal beat pumps nothing (residual / asymmetric flow)",
            "Pumps and cilia",
            s["reciprocal_over_asymmetric_flow"],
            0.05,
            "scallop theorem",
            0.0,
            "below",
        ),
        _truth(
            "the flow grows with the beat's asymmetry",
            "Pumps and cilia",
            s["flow_grows_with_asymmetry"],
            "review: effective and recovery strokes",
        ),
    ]


def _peristalsis(s):
    return [
        claim(
            "lubrication closed form = quadrature",
            "Pumps and cilia",
            s["closed_form_vs_quadrature_max_error"],
            1e-9,
            "Shapiro, Jaffrin & Weinberg (1969)",
            0.0,
            "below",
        ),
        claim(
            "free pumping at phi = 0.5 (Q / 2ca)",
            "Pumps and cilia",
            s["free_pumping_at_phi_0_5"],
            1 / 3,
            "3 phi^2 / (2 + phi^2)",
            1e-12,
        ),
    ]


def _cpg(s):
    return [
        _truth(
            "the nematode circuit does not oscillate without adaptation",
            "Central pattern generators",
            not s["nematode_oscillates_without_adaptation"],
            "review: its role as a CPG is questioned",
        ),
        _truth(
            "lamprey segment frequency rises with drive",
            "Central pattern generators",
            s["lamprey_frequency_rises_with_drive"],
            "Ekeberg (1993)",
        ),
        claim(
            "lamprey chain lag per segment (cycles)",
            "Central pattern generators",
            s["chain_lag_per_segment"],
            0.01,
            "about 1% of a cycle per segment (lamprey)",
            0.05,
        ),
    ]


def _lamprey(s):
    return [
        _truth(
            "the lamprey swims forward, its wave travelling head to tail",
            "Central pattern generators",
            s["all_forward_head_to_tail"],
            "Ekeberg (1993)",
        ),
        _truth(
            "swimming speed rises with brainstem drive",
            "Central pattern generators",
            s["speed_rises_with_drive"] and s["frequency_rises_with_drive"],
            "Ekeberg (1993): brainstem drive sets the speed",
        ),
        claim(
            "about one wave on the body",
            "Central pattern generators",
            s["wavelength_at_0_5"],
            1.0,
            "lamprey: 1% of a cycle per segment, ~100 segments",
            0.25,
        ),
    ]


#: Claims of each figure, from its summary.
CLAIMS = {
    "effect-of-k": _effect_of_k,
    "gray-hancock": _gray_hancock,
    "k-estimation": _k_estimation,
    "gait": _gait,
    "geometric-phase": _geometric_phase,
    "minimum-dissipation": _minimum_dissipation,
    "scallops": _scallops,
    "sphere-swimmers": _sphere_swimmers,
    "bacterium": _bacterium,
    "tilted-rod": _tilted_rod,
    "sperm": _sperm,
    "run-and-tumble": _run_and_tumble,
    "tumble-detector": _tumble_detector,
    "niebur-erdos": _niebur_erdos,
    "flow-fields": _flow_fields,
    "rft-error": _rft_error,
    "tethered-worm": _tethered_worm,
    "cilia": _cilia,
    "peristalsis": _peristalsis,
    "cpg": _cpg,
    "lamprey": _lamprey,
}


def figure_claims(name: str, summary: dict) -> list[dict]:
    """The claims of figure ``name`` checked on its ``summary`` (none if undeclared; a
    summary missing a key fails that figure's claims with the reason)."""
    make = CLAIMS.get(name)
    if make is None:
        return []
    try:
        return make(summary)
    except (KeyError, TypeError, StopIteration) as exc:
        return [
            {
                "claim": "the figure's claims could be evaluated",
                "section": "",
                "measured": None,
                "reference": None,
                "source": f"summary lacks {exc!r}",
                "tolerance": None,
                "pass": False,
            }
        ]


def figure_notes(summary: dict) -> list[str]:
    """What a figure left out and why (summary values that say ``skipped: ...``, such
    as a recorded-worm row without a recordings folder)."""
    return [
        f"{key}: {value}"
        for key, value in summary.items()
        if isinstance(value, str) and value.startswith("skipped")
    ]


def build_report(made: dict, command: str, seconds: float) -> dict:
    """``report.json``'s content from the figures made (name -> summary)."""
    import platform
    import time

    from . import __version__, figures

    entries = []
    for name, summary in made.items():
        module = figures.load(name)
        entries.append(
            {
                "name": name,
                "title": module.TITLE,
                "caption": (module.__doc__ or "").strip(),
                "files": summary.get("files", []),
                "seconds": summary.get("seconds"),
                "claims": figure_claims(name, summary),
                "notes": figure_notes(summary),
            }
        )
    return {
        "figures": entries,
        "command": command,
        "version": __version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "machine": f"{platform.node()} ({platform.machine()}, {platform.system()}, "
        f"Python {platform.python_version()})",
        "seconds": seconds,
        "claims_passed": sum(c["pass"] for e in entries for c in e["claims"]),
        "claims_total": sum(len(e["claims"]) for e in entries),
    }


def _number(x) -> str:
    return "—" if x is None else f"{x:.4g}"


STYLE = """
body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}
table{border-collapse:collapse;width:100%;margin:.5em 0 2em}
td,th{border:1px solid #ccc;padding:4px;font-size:13px}
.pass{color:#080;font-weight:bold}.fail{color:#b00;font-weight:bold}img{max-width:100%}
figcaption{white-space:pre-wrap;font-size:13px;color:#333}
"""

#: Marks each figure image with data-loaded="yes" or "no" once the page has loaded (for
#: the browser test; no network, no library).
LOADED_SCRIPT = (
    "<script>window.addEventListener('load',function(){"
    "document.querySelectorAll('img.figure').forEach(function(i){"
    "i.dataset.loaded=(i.complete&&i.naturalWidth>0)?'yes':'no';});"
    "document.body.dataset.ready='yes';});</script>"
)

HEADER = "<tr><th>claim</th><th>section</th><th>measured</th><th>reference</th>"
HEADER += "<th>source</th><th>tolerance</th><th>mark</th></tr>"


def _claim_row(c: dict) -> str:
    e = html.escape
    tol = c["tolerance"] or {}
    mark = "pass" if c["pass"] else "fail"
    cells = [
        e(c["claim"]),
        e(c["section"]),
        f"<span class='measured'>{_number(c['measured'])}</span>",
        _number(c["reference"]),
        e(str(c["source"])),
        f"{e(str(tol.get('kind', '')))} {_number(tol.get('value'))}",
        f"<span class='{mark}'>{mark}</span>",
    ]
    return "<tr class='claim'>" + "".join(f"<td>{x}</td>" for x in cells) + "</tr>"


def _section(entry: dict) -> list[str]:
    e = html.escape
    png = next((Path(f).name for f in entry["files"] if str(f).endswith(".png")), None)
    out = [f"<section data-figure='{e(entry['name'])}'><h2>{e(entry['title'])}</h2>"]
    if png:
        out.append(f"<figure><img class='figure' src='{e(png)}' alt='{e(entry['name'])}'>")
        out.append(f"<figcaption>{e(entry['caption'])}</figcaption></figure>")
    out += [f"<p class='note'>{e(note)}</p>" for note in entry.get("notes", [])]
    if entry["claims"]:
        out += ["<table>", HEADER, *map(_claim_row, entry["claims"]), "</table>"]
    else:
        out.append("<p class='claims-none'>No claim is checked for this figure yet.</p>")
    return [*out, "</section>"]


def render_html(report: dict, out_dir: Path) -> str:
    """The report as one HTML page; figures are the PNG files beside it (relative
    links), so the folder is self-contained and needs no network."""
    e = html.escape
    summary = (
        f"<p><code>{e(report['command'])}</code> — version {e(report['version'])}, "
        f"{e(report['date'])}, {e(report['machine'])}, {report['seconds']:.0f} s; claims "
        f"passed: <b id='passed'>{report['claims_passed']} / {report['claims_total']}</b></p>"
    )
    parts = [
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>undulate reproduction report</title><style>{STYLE}</style></head><body>",
        "<h1>undulate: reproduction report</h1>",
        summary,
    ]
    for entry in report["figures"]:
        parts += _section(entry)
    parts.append(LOADED_SCRIPT)
    parts.append("</body></html>")
    path = Path(out_dir) / "index.html"
    path.write_text("\n".join(parts), encoding="utf-8")
    return str(path)


def write_report(made: dict, out_dir, command: str, seconds: float) -> dict:
    """Write ``report.json`` and ``index.html`` into ``out_dir``; returns their paths."""
    from .summary import plain

    report = build_report(made, command, seconds)
    json_path = Path(out_dir) / "report.json"
    json_path.write_text(json.dumps(plain(report), indent=1, allow_nan=False), encoding="utf-8")
    return {
        "report": str(json_path),
        "index": render_html(report, out_dir),
        "claims_passed": report["claims_passed"],
        "claims_total": report["claims_total"],
    }
