"""JSON summaries: strict values, a units block, one naming rule.

Every ``--json`` output of the command line is a summary dict passed through
:func:`finalize`: non-finite numbers become ``null`` with a warning that names the key
(``NaN`` is not JSON), NumPy scalars and arrays become plain numbers and lists, and a
``units`` block maps every numeric key (nested keys dotted, ``medium.c_par``) to its unit
in UDUNITS syntax (``m s-1``, ``Pa s``, ``1`` for dimensionless), the syntax of the CF
conventions that the NetCDF outputs follow too.

Naming rule: a key names the quantity, never its unit (``body_length``, not
``body_length_m``); the unit lives in the units block.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping

#: Units of the keys that more than one command reports (SI, UDUNITS syntax).
COMMON_UNITS = {
    "K": "1",
    "c_par": "Pa s",
    "c_perp": "Pa s",
    "viscosity": "Pa s",
    "residual_force": "1",
    "residual_torque": "1",
    "frames": "1",
    "frames_used": "1",
    "segments": "1",
    "cycles": "1",
    "frames_per_cycle": "1",
}

#: ``undulate simulate`` (gaits and recordings).
SIMULATE_UNITS = {
    **COMMON_UNITS,
    "speed": "m s-1",
    "mean_velocity": "m s-1",
    "mean_instantaneous_speed": "m s-1",
    "net_displacement": "m",
    "net_rotation": "rad",
    "progression_speed": "m s-1",
    "wave_speed": "m s-1",
    "v_prog_over_v_wave": "1",
    "body_length": "m",
    "body_length_range": "m",
    "duration": "s",
    "dissipated_energy": "J",
    "mean_power": "W",
    "energy_per_cycle": "J",
    "observed_displacement": "m",
    "predicted_displacement": "m",
    "displacement_error": "m",
    "observed_rotation": "rad",
    "predicted_progression": "m",
    "observed_progression": "m",
    "observed_displacement_first_to_last": "m",
    "duration_in_segments": "s",
    "head_tail_swaps_undone": "1",
    "gait.length": "m",
    "gait.n_points": "1",
    "gait.frequency": "Hz",
    "gait.wavelength_x": "m",
    "gait.wave_speed": "m s-1",
    "gait.waves_on_body": "1",
    "gait.amplitude": "m",
    "gait.amplitude_over_wavelength": "1",
    "medium.c_par": "Pa s",
    "medium.c_perp": "Pa s",
    "medium.K": "1",
    "medium.viscosity": "Pa s",
}

#: ``undulate worm``.
WORM_UNITS = {
    **COMMON_UNITS,
    "frequency": "Hz",
    "frequency_fft": "Hz",
    "wavelength": "1",  # body lengths
    "wavelength_centre_line": "1",
    "designed_wavelength": "1",
    "speed": "m s-1",
    "amplitude": "1",  # mid-body curvature x body length
    "speed_over_wave_speed": "1",
    "body_length": "m",
    "transient": "s",
    "duration_analysed": "s",
    # solver counters (neuromech.kernels.COUNTER_NAMES)
    "newton_iterations": "1",
    "jacobian_builds": "1",
    "lu_factorisations": "1",
    "newton_divergences": "1",
    "step_retries": "1",
    "mechanics_steps": "1",
    "relay_delay": "s",  # niebur-erdos
}

#: ``undulate estimate-k``.
ESTIMATE_UNITS = {
    **COMMON_UNITS,
    "ci95": "1",
    "lower_bound": "1",
    "windows": "1",
    "residual": "1",  # RMS per-window misfit / body length
    "explained_fraction": "1",
    "K_range": "1",
    "body_length": "m",
    "denoising.noise_fraction_of_length": "1",
    "denoising.space_window_points": "1",
    "denoising.space_polyorder": "1",
    "denoising.time_window_frames": "1",
    "denoising.time_polyorder": "1",
    "denoising.time_smoothed_frames": "1",
    "denoising.tracker_noise.angle_sd_rad": "rad",
    "denoising.tracker_noise.position_sd_m": "m",
    "denoising.tracker_noise.frame_correlation": "1",
    "denoising.tracker_noise.correlation_time_s": "s",
    "denoising.tracker_noise.white_sd_m": "m",
    "denoising.tracker_noise.processed_angle_sd_rad": "rad",
    "denoising.tracker_noise.samples": "1",
    **{
        f"preprocessing.{key}": "1"
        for key in (
            "points",
            "recorded_points",
            "frames",
            "missing_frames",
            "length_outlier_frames",
            "time_gaps",
            "head_tail_flips_corrected",
            "resolution_correction.points",
            "resolution_correction.coarse_points",
            "resolution_correction.K_coarse",
            "resolution_correction.correction_log_K",
            "resolution_correction.order",
            "resolution_correction.interval_widening_log_K",
            "bias_correction.replicates",
            "bias_correction.anisotropy_factor",
            "bias_correction.anisotropy_factor_se",
            "bias_correction.replicates_off_top",
            "bias_correction.replicate_sd_anisotropy",
            "bias_correction.dispersion",
            "bias_correction.replicate_sd_log_K",
        )
    },
    "preprocessing.body_length.median": "m",
    "preprocessing.body_length.spread_5_95": "%",
    "preprocessing.body_length.tolerance": "%",
}

#: ``undulate swimmer``: lengths in the body's own length unit, a cycle is one time unit.
BODY_LENGTH_UNIT = "L"
SWIMMER_UNITS = {
    **COMMON_UNITS,
    "displacement_per_cycle": BODY_LENGTH_UNIT,
    "solver_displacement_per_cycle": BODY_LENGTH_UNIT,
    "rotation_per_cycle": "rad",
    "solver_rotation_per_cycle": "rad",
    "dissipation_per_cycle": "c_par L3 (links) or mu L3 (spheres) per cycle",
    "distance_per_dissipation": "L per dissipation unit",
    "net_displacement": BODY_LENGTH_UNIT,
    "net_rotation": "rad",
    "link_lengths": BODY_LENGTH_UNIT,
    "lengths": BODY_LENGTH_UNIT,
    "radii": BODY_LENGTH_UNIT,
    "radius": BODY_LENGTH_UNIT,
    "arms": BODY_LENGTH_UNIT,
    "amplitudes": BODY_LENGTH_UNIT,
    "phase": "rad",
    "opening": "rad",
    "opening_fraction": "1",
    "com_disc_centre": BODY_LENGTH_UNIT,
    "com_disc_radius": BODY_LENGTH_UNIT,
    "com_disc_radius_first_cycles": BODY_LENGTH_UNIT,
    "com_disc_radius_last_cycles": BODY_LENGTH_UNIT,
    "com_disc_window_cycles": "1",
    "stroke.amplitude": "rad",
    "stroke.centre": "rad",
    "stroke.loop_area": "rad2",
    "closed_form.value": "as the quantity it predicts",
    "closed_form.relative_error": "1",
}


def _numeric(value) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    return isinstance(value, list) and any(_numeric(v) for v in value)


def plain(value, key: str = "", replaced: list | None = None):
    """``value`` with NumPy types turned into Python ones and non-finite floats into None.

    The dotted key of every replaced value is appended to ``replaced``.
    """
    import numbers

    if isinstance(value, Mapping):
        return {k: plain(v, f"{key}.{k}" if key else str(k), replaced) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v, key, replaced) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return plain(value.tolist(), key, replaced)
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        value = float(value)
        if not math.isfinite(value):
            if replaced is not None and key not in replaced:
                replaced.append(key)
            return None
        return value
    return str(value)


def _leaves(summary: Mapping, prefix: str = ""):
    """``(dotted key, value)`` of every non-mapping entry, nested keys dotted, the
    ``units`` and ``warnings`` blocks left out."""
    for k, v in summary.items():
        if k in ("units", "warnings"):
            continue
        dotted = f"{prefix}{k}"
        if isinstance(v, Mapping):
            yield from _leaves(v, f"{dotted}.")
        else:
            yield dotted, v


def units_block(summary: Mapping, table: Mapping[str, str]) -> dict:
    """Units of the numeric keys of ``summary`` found in ``table`` (dotted for nested; a
    table entry for a mapping's own key covers all its entries, e.g. counts by reason)."""
    block = {}
    for key, value in _leaves(summary):
        if not (_numeric(value) or value is None):
            continue
        unit = table.get(key, table.get(key.split(".", 1)[0]))
        if unit is not None:
            block[key] = unit
    return block


def missing_units(summary: Mapping) -> list[str]:
    """Dotted numeric keys of a finalized summary that its units block does not cover."""
    units = summary.get("units", {})
    return [key for key, value in _leaves(summary) if _numeric(value) and key not in units]


def finalize(summary: Mapping, table: Mapping[str, str] | None = None) -> dict:
    """A strict-JSON summary: plain types, nulls for non-finite values (with a warning per
    key), and a ``units`` block from ``table``."""
    replaced: list[str] = []
    out = plain(dict(summary), "", replaced)
    if replaced:
        warnings = list(out.get("warnings") or [])
        warnings.extend(
            f"{key}: no finite value (reported as null)" for key in replaced if key != "warnings"
        )
        out["warnings"] = warnings
    if table is not None:
        out["units"] = units_block(out, table)
    return out


def dumps(summary: Mapping) -> str:
    """Strict JSON text of a finalized summary (raises ValueError on NaN or infinity)."""
    return json.dumps(summary, indent=2, allow_nan=False)


def human_lines(summary: Mapping, indent: int = 0) -> list[str]:
    """Readable ``key: value`` lines; nested mappings indented below their key, numbers
    with their unit from the summary's units block."""
    units = summary.get("units", {}) if indent == 0 else {}
    return _lines(summary, units, "", indent)


def _format(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_format(v) for v in value) + "]"
    if value is None:
        return "none"
    return str(value)


def _lines(mapping: Mapping, units: Mapping, prefix: str, indent: int) -> list[str]:
    lines = []
    pad = " " * indent
    for key, value in mapping.items():
        if key == "units":
            continue
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping):
            lines.append(f"{pad}{key}:")
            lines.extend(_lines(value, units, f"{dotted}.", indent + 2))
        elif key == "warnings" and isinstance(value, list):
            lines.extend(f"{pad}warning: {w}" for w in value)
        else:
            unit = units.get(dotted)
            suffix = f" {unit}" if unit and unit != "1" and value is not None else ""
            lines.append(f"{pad}{key}: {_format(value)}{suffix}")
    return lines


#: ``undulate bacterium``.
BACTERIUM_UNITS = {
    **COMMON_UNITS,
    "speed": "m s-1",
    "flagellum_rate": "Hz",  # turns per second about the swimming axis
    "body_rate": "Hz",
    "motor_rate": "Hz",
    "motor_torque": "N m",
    "efficiency": "1",
    "efficiency_max": "1",
    "propulsion_matrix.A": "N s m-1",
    "propulsion_matrix.B": "N s",
    "propulsion_matrix.D": "N s m",
    "body_drag.axial_translation": "N s m-1",
    "body_drag.transverse_translation": "N s m-1",
    "body_drag.axial_rotation": "N s m",
    "body_drag.transverse_rotation": "N s m",
    "phases": "1",
    "elements": "1",
    "speed_spread_over_phase": "1",
    "wobble_speed": "m s-1",
    "wobble_angular_speed": "rad s-1",
    "max_residual_force": "1",
    "max_residual_torque": "1",
    "helix.pitch": "m",
    "helix.radius": "m",
    "helix.length": "m",
    "helix.filament_radius": "m",
    "helix.pitch_angle": "rad",
    "body.length": "m",
    "body.width": "m",
}

#: ``undulate sperm``.
SPERM_UNITS = {
    **COMMON_UNITS,
    "speed": "m s-1",
    "wave_speed": "m s-1",
    "speed_over_wave_speed": "1",
    "rotation_per_cycle": "rad",
    "lateral_amplitude_of_head": "m",
    "gray_hancock_prediction": "m s-1",
    "infinite_wave_prediction": "m s-1",
    "elements": "1",
    "max_residual_force": "1",
    "max_residual_torque": "1",
}

#: ``undulate run-tumble``.
RUN_TUMBLE_UNITS = {
    **COMMON_UNITS,
    "effective_diffusivity": "m2 s-1",
    "effective_diffusivity_theory": "m2 s-1",
    "drift_velocity": "m s-1",
    "drift_velocity_stderr": "m s-1",
    "drift_velocity_theory": "m s-1",
    "mean_run_time": "s",
    "mean_tumble_time": "s",
    "tumble_fraction": "1",
    "mean_speed": "m s-1",
    "run_speed": "m s-1",
    "mean_cos": "1",
    "cells": "1",
    "duration": "s",
}

#: ``undulate tracks``.
TRACKS_UNITS = {
    "tracks_used": "1",
    "pieces_used": "1",
    "tracks_rejected": "1",
    "mean_speed": "m s-1",
    "mean_run_time": "s",
    "mean_run_time_ci95": "s",
    "mean_run_time_uncorrected": "s",
    "runs": "1",
    "tumbles_detected": "1",
    "tumbles_estimated": "1",
    "mean_tumble_time": "s",
    "tumble_fraction": "1",
    "mean_tumble_angle": "degree",
    "mean_cos_tumble_angle": "1",
    "effective_diffusivity": "m2 s-1",
    "frame_interval": "s",
    "dimensions": "1",
    "held_frames_dropped": "1",
    "detector.speed_drop": "1",
    "detector.turn_threshold": "1",
    "detector.min_duration": "s",
    "detector.min_speed": "m s-1",
    "detector.smoothing": "1",
    "detector.direction_frames": "1",
    "detector.angle_only": "1",
    "detector.gap_factor": "1",
}


#: ``undulate drag``.
DRAG_UNITS = {
    "body": "1",
    "hydro": "1",
    "nodes": "1",
    "resistance": "N s m-1 | N s | N s m (blocks UU, UO/OU, OO)",
    "force_axial": "N s m-1",
    "force_transverse": "N s m-1",
    "torque_axial": "N s m",
    "torque_transverse": "N s m",
    "exact.force_axial": "N s m-1",
    "exact.force_transverse": "N s m-1",
    "exact.torque_axial": "N s m",
    "exact.torque_transverse": "N s m",
    "viscosity": "Pa s",
}


#: ``undulate flow``.
FLOW_UNITS = {
    "max_speed": "m s-1",
    "body_velocity": "m s-1",
    "grid": "1",
    "hydro.model": "1",
    "hydro.radius": "m",
    "hydro.radius_profile": "1",
    "hydro.wall_distance": "m",
    "hydro.viscosity": "Pa s",
    "time": "s",
    "out": "1",
    "plot": "1",
}


#: ``undulate pump``.
PUMP_UNITS = {
    "anchor": "1",
    "anchor_force": "N",
    "anchor_torque": "N m",
    "power": "W",
    "flow_rate": "m3 s-1",
    **{k: v for k, v in FLOW_UNITS.items() if k.startswith("hydro.")},
    **{k: v for k, v in SIMULATE_UNITS.items() if k.startswith("gait.")},
}

#: ``undulate cilia``.
CILIA_UNITS = {
    "cilia": "1",
    "flow_rate": "m3 s-1",
    "flow_rate_per_width": "m2 s-1",
    "power": "W",
    "efficiency": "1",
}


#: ``undulate sheet`` (all dimensionless).
SHEET_UNITS = {
    "speed_over_wave_speed": "1",
    "taylor": "1",
    "modes": "1",
    "change_from_half_the_modes": "1",
    "residual": "1",
    "amplitude_wavenumber": "1",
}


#: ``undulate gait``.
GAIT_UNITS = {
    "frequency": "Hz",
    "wavelength": "1",  # body lengths
    "amplitude": "1",  # kappa L
    "speed": "m s-1",
    "speed_over_wave_speed": "1",
    "body_length": "m",
    "body_length_px": "1",
    "segments_used": "1",
    "segments_without_gait": "1",
    "duration_analysed": "s",
    "eigenworms.variance_explained": "1",
    "eigenworms.eigenvalues": "rad2",
    "eigenworms.projection_rms": "rad",
    "eigenworms.modes": "1",
}


#: ``undulate oscillator`` (frequency in Hz, or per time constant for the abstract circuits).
OSCILLATOR_UNITS = {
    "frequency": "Hz",
    "left_right_correlation": "1",
    "duty_cycle": "1",
    "phase_lag_per_segment": "1",  # cycles
    "phase_lag_sd": "1",
    "waves_per_body": "1",
}


#: ``undulate lamprey``.
LAMPREY_UNITS = {
    "frequency": "Hz",
    "wavelength": "1",  # body lengths
    "speed": "m s-1",
    "speed_body_lengths_per_cycle": "1",
    "slip": "1",
    "joint_amplitude": "rad",
    "transient": "s",
    "drive": "1",
}
