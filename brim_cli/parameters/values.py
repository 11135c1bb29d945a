"""From a ``bicycleparameters.Bicycle`` to the numbers the components need.

The benchmark parameter set (Meijaard et al. 2007) is mapped to Moore's
parameters with ``dtk.bicycle.benchmark_to_moore``. Points that only the raw
measurements locate (bottom bracket, saddle, hand grips) are computed here
from the measured geometry, in the benchmark frame (origin at the rear
contact, x forward, z down) and then rotated into the rear frame, which in the
nominal configuration is pitched by the steer-axis tilt ``lam``.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

__all__ = [
    "BicycleParameterError", "benchmark_parameters", "bottom_bracket_offsets",
    "hand_grip_offsets", "has_measured", "measured_parameters", "moore_parameters",
    "plain", "saddle_offsets",
]


class BicycleParameterError(ValueError):
    """The parameter data lack what a component needs."""


def plain(value: Any) -> float:
    """A plain float from a float, numpy scalar or ``uncertainties`` number."""
    return float(getattr(value, "nominal_value", value))


def _plain_dict(par: dict[str, Any]) -> dict[str, float]:
    out = {}
    for key, value in par.items():
        try:
            out[key] = plain(value)
        except (TypeError, ValueError):
            continue
    return out


def _cache(bicycle: Any) -> dict[str, Any]:
    cache = getattr(bicycle, "_brim_cli_cache", None)
    key = (id(bicycle.parameters.get("Benchmark")), getattr(bicycle, "riderName", None))
    if cache is None or cache.get("key") != key:
        cache = {"key": key}
        try:
            bicycle._brim_cli_cache = cache
        except AttributeError:
            pass
    return cache


def has_measured(bicycle: Any) -> bool:
    """Whether the bicycle has raw measurements (``parameters["Measured"]``)."""
    return "Measured" in getattr(bicycle, "parameters", {})


def measured_parameters(bicycle: Any, needs: str = "") -> dict[str, float]:
    """The raw measurements as floats; a clear error if there are none."""
    if not has_measured(bicycle):
        name = getattr(bicycle, "bicycleName", "this bicycle")
        raise BicycleParameterError(
            f"{needs or 'This value'} needs the raw measurements of {name} "
            f"(RawData/{name}Measured.txt), which the parameter data do not have.")
    return _plain_dict(bicycle.parameters["Measured"])


def benchmark_parameters(bicycle: Any, include_rider: bool = True) -> dict[str, float]:
    """The benchmark parameter set as floats.

    ``include_rider=True`` gives ``parameters["Benchmark"]`` as loaded (with
    the rider lumped into the rear frame if one was added; the geometry and
    the wheels and front frame do not depend on the rider). With
    ``include_rider=False`` the set is recomputed from the raw measurements,
    which gives the bicycle without a rider even after ``add_rider``.
    """
    if not hasattr(bicycle, "parameters") or "Benchmark" not in bicycle.parameters:
        raise BicycleParameterError(
            f"Expected a bicycleparameters.Bicycle with a benchmark parameter set, got "
            f"{bicycle!r}; load one with brim_cli.load_bicycle(name).")
    cache = _cache(bicycle)
    if include_rider or not has_measured(bicycle):
        if not include_rider and getattr(bicycle, "hasRider", False):
            raise BicycleParameterError(
                "The rider cannot be separated from the rear frame without the raw "
                "measurements of the bicycle; use include_rider=True.")
        key, source = "benchmark", lambda: bicycle.parameters["Benchmark"]
    else:
        def source() -> Any:
            from bicycleparameters.main import calculate_benchmark_from_measured

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                par = calculate_benchmark_from_measured(bicycle.parameters["Measured"])
            return par[0] if isinstance(par, tuple) else par
        key = "benchmark_bicycle_only"
    if key not in cache:
        cache[key] = _plain_dict(source())
    return dict(cache[key])


def moore_parameters(bicycle: Any, include_rider: bool = True) -> dict[str, float]:
    """Moore's (2012) parameters, via ``dtk.bicycle.benchmark_to_moore``.

    ``include_rider`` as for `benchmark_parameters`; it only changes the rear
    frame's mass, inertia and mass centre (and, by a rounding difference, its
    geometry, which is why the front frame always uses the loaded set).
    """
    from dtk.bicycle import benchmark_to_moore

    par = benchmark_parameters(bicycle, include_rider=include_rider)
    return {k: float(v) for k, v in benchmark_to_moore(par).items()}


def _head_tube_angle(bench: dict[str, float], meas: dict[str, float]) -> float:
    return meas.get("lamht", math.pi / 2 - bench["lam"])


def _to_rear_frame(x: float, z: float, lamht: float) -> tuple[float, float]:
    """Benchmark-frame offsets (x forward, z down) in rear-frame components.

    The rear frame is pitched by lam = pi/2 - lamht about y in the nominal
    configuration, so x_rear = cos(lam) x - sin(lam) z etc.
    """
    return (x * math.sin(lamht) - z * math.cos(lamht),
            x * math.cos(lamht) + z * math.sin(lamht))


def bottom_bracket_offsets(bicycle: Any) -> tuple[float, float]:
    """Bottom bracket from the rear wheel centre along rear-frame x and z."""
    meas = measured_parameters(bicycle, "The bottom bracket location")
    bench = benchmark_parameters(bicycle)
    z_g = bench["rR"] - meas["hbb"]
    x_g = math.sqrt(meas["lcs"] ** 2 - z_g ** 2)
    return _to_rear_frame(x_g, z_g, _head_tube_angle(bench, meas))


def saddle_offsets(bicycle: Any, include_rider: bool = True) -> tuple[float, float]:
    """Saddle (top of the seat post) from the rear wheel centre, rear-frame x and z.

    The saddle is ``lst + lsp`` up the seat tube, at angle ``lamst`` to the
    ground, from the bottom bracket. ``include_rider`` picks the benchmark set
    for the wheel radius and steer-axis tilt as the rear frame does.
    """
    meas = measured_parameters(bicycle, "The saddle location")
    bench = benchmark_parameters(bicycle, include_rider=include_rider)
    x_bb = math.sqrt(meas["lcs"] ** 2 - (bench["rR"] - meas["hbb"]) ** 2)
    length = meas["lsp"] + meas["lst"]
    x = x_bb - length * math.cos(meas["lamst"])
    z = -meas["hbb"] - length * math.sin(meas["lamst"]) + bench["rR"]
    return _to_rear_frame(x, z, _head_tube_angle(bench, meas))


def hand_grip_offsets(bicycle: Any) -> tuple[float, float, float]:
    """The grips in Moore's front-frame parameters ``(d6, d7, d8)``.

    Measured: ``LhbR`` and ``LhbF`` are the distances from the rear and front
    wheel centres to each grip, ``whb`` the distance between the grips. In the
    nominal configuration each grip lies on two circles in the plane ``y =
    +-whb/2``; the upper intersection is the grip. Its offset from the front
    wheel centre, in front-frame axes, plus the wheel centre's offset from the
    steer point (d3, d2) gives d6 and d8.
    """
    meas = measured_parameters(bicycle, "The hand-grip location")
    bench = benchmark_parameters(bicycle)
    moore = moore_parameters(bicycle)
    half = meas["whb"] / 2
    rho_r = math.sqrt(meas["LhbR"] ** 2 - half ** 2)
    rho_f = math.sqrt(meas["LhbF"] ** 2 - half ** 2)
    rear = (0.0, -bench["rR"])
    front = (bench["w"], -bench["rF"])
    dx, dz = front[0] - rear[0], front[1] - rear[1]
    dist = math.hypot(dx, dz)
    along = (rho_r ** 2 - rho_f ** 2 + dist ** 2) / (2 * dist)
    if along ** 2 > rho_r ** 2:
        raise BicycleParameterError("The measured hand-grip distances LhbR, LhbF and whb "
                                    "do not meet in a point.")
    across = math.sqrt(rho_r ** 2 - along ** 2)
    base = (rear[0] + along * dx / dist, rear[1] + along * dz / dist)
    perp = (-dz / dist, dx / dist)
    candidates = [(base[0] + s * across * perp[0], base[1] + s * across * perp[1])
                  for s in (1, -1)]
    grip = min(candidates, key=lambda p: p[1])  # z points down: the upper one
    lamht = _head_tube_angle(bench, meas)
    off_x, off_z = _to_rear_frame(grip[0] - front[0], grip[1] - front[1], lamht)
    return moore["d3"] + off_x, half, moore["d2"] + off_z
