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
    "BicycleParameterError", "MissingMeasurement", "ParameterValues", "benchmark_parameters",
    "bicycle_name", "bottom_bracket_offsets", "gravity", "gravity_given", "hand_grip_offsets", "has_measured",
    "measured_parameters", "missing_values_message", "moore_parameters", "plain",
    "saddle_offsets",
]


class BicycleParameterError(ValueError):
    """The parameter data lack what a component needs."""


class MissingMeasurement(BicycleParameterError):
    """A bicycle's raw measurements lack what a value needs.

    ``bicycle`` is the bicycle's name, ``measurements`` the missing names
    (empty when the bicycle has no raw measurements at all) and ``needed_for``
    what the value is (e.g. "the bottom bracket location").
    """

    def __init__(self, bicycle: str, measurements: list[str], needed_for: str) -> None:
        self.bicycle, self.measurements, self.needed_for = bicycle, list(measurements), \
            needed_for
        source = f"RawData/{bicycle}Measured.txt"
        if measurements:
            have = (f"the measurements of {bicycle} ({source}) have no "
                    f"{', '.join(measurements)}")
        else:
            have = f"{bicycle} has no raw measurements ({source})"
        super().__init__(f"{have}, which {needed_for} needs")


class ParameterValues(dict):
    """Values of symbols (a dict), and why some symbols got none.

    ``unavailable`` maps a symbol that a component could not give a value to
    the reason, e.g. the measurement the data set lacks. Merging two with
    `update` merges the reasons; a reason only matters while the symbol has
    no value.

    Examples
    --------
    >>> import sympy as sm
    >>> values = ParameterValues({sm.Symbol("a"): 1.0})
    >>> values.unavailable[sm.Symbol("b")] = "no data"
    >>> values.why_missing(sm.Symbol("b"))
    'no data'
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.unavailable: dict[Any, str] = {}

    def update(self, other: Any = (), /, **kwargs: Any) -> None:
        super().update(other, **kwargs)
        for symbol, reason in getattr(other, "unavailable", {}).items():
            self.unavailable.setdefault(symbol, reason)

    def copy(self) -> ParameterValues:
        out = ParameterValues(self)
        out.unavailable = dict(self.unavailable)
        return out

    def why_missing(self, symbol: Any) -> str | None:
        """The reason a symbol has no value, or None (it has one, or nobody said)."""
        return None if symbol in self else self.unavailable.get(symbol)

    def set_measured(self, symbols: Any, compute: Any) -> None:
        """Set ``symbols`` to the values ``compute()`` returns, or record why not.

        A `MissingMeasurement` from ``compute`` leaves the symbols without a
        value (only what needs them fails later, with this reason).
        """
        symbols = list(symbols)
        try:
            numbers = compute()
        except MissingMeasurement as exc:
            for symbol in symbols:
                if _is_symbol(symbol):
                    self.unavailable[symbol] = str(exc)
            return
        for symbol, number in zip(symbols, numbers, strict=True):
            if _is_symbol(symbol):
                self[symbol] = float(number)

    def symbols_only(self) -> ParameterValues:
        """Only the entries whose keys are symbols (not numbers a user put in)."""
        out = ParameterValues({k: v for k, v in self.items() if _is_symbol(k)})
        out.unavailable = {k: v for k, v in self.unavailable.items() if _is_symbol(k)}
        return out


def _is_symbol(key: Any) -> bool:
    import sympy as sm

    return isinstance(key, sm.Symbol)


def missing_values_message(symbols: Any, values: Any) -> str:
    """``"a, b"`` with the reason of each symbol that has one."""
    why = getattr(values, "why_missing", lambda symbol: None)
    parts = []
    for symbol in sorted(symbols, key=str):
        reason = why(symbol)
        parts.append(f"{symbol} ({reason})" if reason else str(symbol))
    return ", ".join(parts)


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


def bicycle_name(bicycle: Any) -> str:
    """The name of a ``bicycleparameters.Bicycle`` (or "the bicycle")."""
    return str(getattr(bicycle, "bicycleName", None) or "the bicycle")


def _cache(bicycle: Any) -> dict[str, Any]:
    cache = getattr(bicycle, "_brim_cli_cache", None)
    key = (id(bicycle.parameters.get("Benchmark")), getattr(bicycle, "riderName", None),
           getattr(bicycle, "hasRider", False))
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


def measured_parameters(bicycle: Any, needs: str = "", keys: tuple[str, ...] = ()
                        ) -> dict[str, float]:
    """The raw measurements as floats.

    Raises `MissingMeasurement` naming the bicycle and the measurements when
    there are none, or when any of ``keys`` is missing; ``needs`` says what
    the values are for (e.g. "the saddle location").
    """
    needs = needs or "this value"
    if not has_measured(bicycle):
        raise MissingMeasurement(bicycle_name(bicycle), [], needs)
    meas = _plain_dict(bicycle.parameters["Measured"])
    absent = [k for k in keys if k not in meas]
    if absent:
        raise MissingMeasurement(bicycle_name(bicycle), absent, needs)
    return meas


def gravity_given(bicycle: Any) -> float | None:
    """The gravitational acceleration the data set gives (``g``), or None."""
    par = getattr(bicycle, "parameters", {}).get("Benchmark", {})
    try:
        value = plain(par["g"])
    except (KeyError, TypeError, ValueError):
        return None
    return value if math.isfinite(value) and value > 0 else None


def gravity(bicycle: Any, default: float = 9.81) -> float:
    """The gravitational acceleration the data set gives (``g``), else ``default``.

    Examples
    --------
    >>> from brim_cli.parameters import load_bicycle
    >>> gravity(load_bicycle("Balanceassistv1"))
    9.80665
    """
    given = gravity_given(bicycle)
    return default if given is None else given


_RIDER_KEYS = ("mB", "xB", "yB", "zB", "IBxx", "IByy", "IBzz", "IBxz")


def _without_rider(combined: dict[str, float], rider: dict[str, float]) -> dict[str, float]:
    """The inverse of ``bicycleparameters.inertia.combine_bike_rider``.

    bicycleparameters lumps the rider into the rear frame in place (the
    bicycle's own set is lost); this takes the rider out again, exactly as it
    was put in: the same total mass and centre, the rider's inertia moved by
    the parallel-axis theorem, the bicycle's mass centre at y = 0.
    """
    import numpy as np

    m_total, m_rider = combined["mB"], rider["mB"]
    m_bike = m_total - m_rider
    if not m_bike > 0:
        raise BicycleParameterError("The rider's mass is not smaller than the lumped rear "
                                    "frame's: the rider cannot be taken out of it.")
    c = np.array([combined["xB"], m_rider * rider.get("yB", 0.0) / m_total, combined["zB"]])
    x_bike = (m_total * c[0] - m_rider * rider["xB"]) / m_bike
    z_bike = (m_total * c[2] - m_rider * rider["zB"]) / m_bike

    def tensor(par: dict[str, float]) -> Any:
        return np.array([[par["IBxx"], 0.0, par["IBxz"]], [0.0, par["IByy"], 0.0],
                         [par["IBxz"], 0.0, par["IBzz"]]])

    def shift(mass: float, d: Any) -> Any:
        return mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))

    d_rider = np.array([rider["xB"], rider.get("yB", 0.0), rider["zB"]]) - c
    d_bike = np.array([x_bike - c[0], 0.0, z_bike - c[2]])
    inertia = tensor(combined) - tensor(rider) - shift(m_rider, d_rider) - shift(m_bike, d_bike)
    out = dict(combined)
    out.pop("yB", None)
    out.update(mB=m_bike, xB=x_bike, zB=z_bike, IBxx=inertia[0, 0], IByy=inertia[1, 1],
               IBzz=inertia[2, 2], IBxz=inertia[0, 2])
    return out


def benchmark_parameters(bicycle: Any, include_rider: bool = True) -> dict[str, float]:
    """The benchmark parameter set as floats: one consistent set for every part.

    The set is ``parameters["Benchmark"]`` as bicycleparameters loaded it
    (the bicycle's ``Parameters/<Name>Benchmark.txt``, or, without that file,
    the set it computed from the raw measurements), which is also what
    bicycleparameters' own linear model uses. ``include_rider=True`` gives it
    with a rider that was added lumped into the rear frame, as loaded.
    ``include_rider=False`` gives the bicycle alone: a lumped rider is taken
    out again (the exact inverse of bicycleparameters' lumping), so the
    wheels, front frame and rear frame all come from the same set.
    """
    if not hasattr(bicycle, "parameters") or "Benchmark" not in bicycle.parameters:
        raise BicycleParameterError(
            f"Expected a bicycleparameters.Bicycle with a benchmark parameter set, got "
            f"{bicycle!r}; load one with brim_cli.load_bicycle(name).")
    cache = _cache(bicycle)
    lumped = bool(getattr(bicycle, "hasRider", False))
    key = "bicycle_only" if lumped and not include_rider else "as_loaded"
    if key not in cache:
        par = _plain_dict(bicycle.parameters["Benchmark"])
        if key == "bicycle_only":
            rider = _plain_dict((getattr(bicycle, "riderPar", None) or {}).get("Benchmark")
                                or {})
            absent = [k for k in _RIDER_KEYS if k not in rider and k != "yB"]
            if absent:
                raise BicycleParameterError(
                    f"{bicycle_name(bicycle)} has a rider lumped into its rear frame, but "
                    f"the rider's own parameters (riderPar['Benchmark']) lack "
                    f"{', '.join(absent)}: the bicycle alone cannot be recovered; use "
                    "include_rider=True or load the bicycle without a rider.")
            par = _without_rider(par, rider)
        _check_set(bicycle, par)
        cache[key] = par
    return dict(cache[key])


_BENCHMARK_KEYS = ("w", "c", "lam", "rR", "rF", "mR", "mF", "mB", "mH", "xB", "zB", "xH",
                   "zH", "IRxx", "IRyy", "IFxx", "IFyy", "IBxx", "IByy", "IBzz", "IBxz",
                   "IHxx", "IHyy", "IHzz", "IHxz")


def _check_set(bicycle: Any, par: dict[str, float]) -> None:
    """Every benchmark parameter present and finite, or an error naming them."""
    name = bicycle_name(bicycle)
    absent = [k for k in _BENCHMARK_KEYS if k not in par]
    if absent:
        raise BicycleParameterError(
            f"the benchmark parameter set of {name} has no {', '.join(absent)}")
    bad = [k for k in _BENCHMARK_KEYS if not math.isfinite(par[k])]
    if bad:
        raise BicycleParameterError(
            f"the benchmark parameter set of {name} has values that are not finite "
            f"numbers: {', '.join(f'{k} = {par[k]}' for k in bad)}")


def moore_parameters(bicycle: Any, include_rider: bool = True) -> dict[str, float]:
    """Moore's (2012) parameters, via ``dtk.bicycle.benchmark_to_moore``.

    ``include_rider`` as for `benchmark_parameters`; it only changes the rear
    frame's mass, inertia and mass centre.
    """
    from dtk.bicycle import benchmark_to_moore

    par = benchmark_parameters(bicycle, include_rider=include_rider)
    zero = [k for k in ("rR", "rF") if not par[k] > 0]
    if zero:
        raise BicycleParameterError(
            f"{bicycle_name(bicycle)} has wheel radii {', '.join(f'{k} = {par[k]:g}' for k in zero)}: "
            "the wheels of Moore's Whipple bicycle roll on the ground and need a positive "
            "radius (a bicycle on skates, such as the two-mass-skate Tms, is not a "
            "Whipple bicycle)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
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
    meas = measured_parameters(bicycle, "the bottom bracket location", ("hbb", "lcs"))
    bench = benchmark_parameters(bicycle, include_rider=False)
    z_g = bench["rR"] - meas["hbb"]
    x_g = math.sqrt(meas["lcs"] ** 2 - z_g ** 2)
    return _to_rear_frame(x_g, z_g, _head_tube_angle(bench, meas))


def saddle_offsets(bicycle: Any, include_rider: bool = True) -> tuple[float, float]:
    """Saddle (top of the seat post) from the rear wheel centre, rear-frame x and z.

    The saddle is ``lst + lsp`` up the seat tube, at angle ``lamst`` to the
    ground, from the bottom bracket. The geometry used (wheel radius, steer-axis
    tilt) does not depend on a rider; ``include_rider`` is accepted for
    symmetry with the rear frame.
    """
    meas = measured_parameters(bicycle, "the saddle location",
                               ("hbb", "lcs", "lsp", "lst", "lamst"))
    bench = benchmark_parameters(bicycle, include_rider=False)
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
    meas = measured_parameters(bicycle, "the hand-grip location", ("whb", "LhbR", "LhbF"))
    bench = benchmark_parameters(bicycle, include_rider=False)
    moore = moore_parameters(bicycle, include_rider=False)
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
