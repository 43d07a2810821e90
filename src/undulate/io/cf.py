"""CF conventions for the Datasets undulate writes (NetCDF and Zarr).

Every variable and numeric coordinate gets ``units`` (UDUNITS syntax, parsed by pint and
cf-xarray) and a ``long_name``; index dimensions (``point``, ``segment``, ``rod``,
``unit``, ``step``) get coordinate values; the file gets ``Conventions``, the software
version and the medium's parameters with their units. Names follow the CF guidelines for
non-standard quantities (no ``standard_name`` is claimed).
"""

from __future__ import annotations

#: units and long names of the variables the package writes.
VARIABLES = {
    "body_shape": ("m", "body-frame shape (point 0 the head)"),
    "lab_points": ("m", "lab-frame positions of the body points"),
    "pose_x": ("m", "x of the body-frame origin in the lab"),
    "pose_y": ("m", "y of the body-frame origin in the lab"),
    "pose_theta": ("rad", "orientation of the body frame in the lab"),
    "centroid": ("m", "centroid of the body points in the lab"),
    "step_dx": ("m", "body-frame rigid displacement along x over the step"),
    "step_dy": ("m", "body-frame rigid displacement along y over the step"),
    "step_dtheta": ("rad", "rigid rotation over the step"),
    "residual_force": ("1", "net force relative to the sum of element force magnitudes"),
    "residual_torque": ("1", "net torque relative to the sum of element torque magnitudes"),
    "dissipation": ("J s", "energy dissipated over the step times its duration"),
    "iterations": ("1", "relaxation iterations of the step"),
    "velocity": ("m s-1", "lab velocity of the body-frame origin"),
    "angular_velocity": ("rad s-1", "angular velocity of the body frame"),
    "energy": ("J", "energy dissipated over the step"),
    "power": ("W", "mean power dissipated over the step"),
    "element_force": ("N", "drag force on each segment (lab frame)"),
    "observed_points": ("m", "recorded skeleton points (lab frame)"),
    "predicted_points": ("m", "skeleton points moved by the predicted rigid motion"),
    "observed_centroid": ("m", "recorded centroid"),
    "predicted_centroid": ("m", "predicted centroid"),
    "observed_theta": ("rad", "recorded orientation of the body frame"),
    "predicted_theta": ("rad", "predicted orientation of the body frame"),
    "segment_index": ("1", "index of the valid run of frames (-1 in gaps)"),
    "x": ("m", "x of the rod centre"),
    "y": ("m", "y of the rod centre"),
    "phi": ("rad", "rod angle (dorsal end direction)"),
    "db": ("1", "state of the dorsal B-class neuron (0 or 1)"),
    "vb": ("1", "state of the ventral B-class neuron (0 or 1)"),
    "activation_dorsal": ("1", "dorsal muscle activation"),
    "activation_ventral": ("1", "ventral muscle activation"),
}
#: units and long names of the coordinates.
COORDINATES = {
    "time": ("s", "time"),
    "time_mid": ("s", "time at the middle of the step"),
    "point": ("1", "index of the body point from the head"),
    "segment": ("1", "index of the body segment from the head"),
    "rod": ("1", "index of the rod from the head"),
    "unit": ("1", "index of the neural unit from the head"),
    "step": ("1", "index of the step between frames"),
    "space": (None, "lab or body-frame axis"),
}
#: units of the dataset attributes that are physical parameters.
ATTRIBUTE_UNITS = {
    "c_par": "Pa s",
    "c_perp": "Pa s",
    "C_par_total": "Pa s m",
    "C_perp_total": "Pa s m",
    "K": "1",
    "viscosity": "Pa s",
    "body_length": "m",
    "dt": "s",
    "relay_delay_s": "s",
    "head_frequency_Hz": "Hz",
}


def annotate(ds):
    """A copy of ``ds`` following the CF conventions (see the module docstring)."""
    import numpy as np

    from .._version import __version__

    ds = ds.copy()
    for dim in ("point", "segment", "rod", "unit", "step"):
        if dim in ds.dims and dim not in ds.coords:
            ds = ds.assign_coords({dim: np.arange(ds.sizes[dim])})
    for name, var in {**ds.data_vars, **ds.coords}.items():
        table = COORDINATES if name in ds.coords else VARIABLES
        units, long_name = table.get(name, (None, None))
        if units is not None and var.attrs.get("units") in (None, "frame"):
            var.attrs["units"] = units
        if long_name and "long_name" not in var.attrs:
            var.attrs["long_name"] = long_name
        if "description" in var.attrs and "long_name" not in var.attrs:
            var.attrs["long_name"] = var.attrs["description"]
    if ds.attrs.get("has_time") == 0 and "time" in ds.coords:
        ds["time"].attrs.update(units="1", long_name="frame index (no time given)")
        if "time_mid" in ds.coords:
            ds["time_mid"].attrs.update(units="1", long_name="step midpoint in frames")
    ds.attrs["Conventions"] = "CF-1.10"
    ds.attrs["software"] = "undulate"
    ds.attrs["software_version"] = __version__
    units = {k: u for k, u in ATTRIBUTE_UNITS.items() if k in ds.attrs}
    if units:
        ds.attrs["parameter_units"] = "; ".join(f"{k}: {u}" for k, u in units.items())
    return ds
