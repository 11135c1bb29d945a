"""The one type every command and feature reads a model file's model from.

A `ModelArtifact` is what a model file becomes: its numeric equations of motion,
the parameter values, the description of every state, input and reaction, the
upright motion (`brim_cli.dynamics.stability.UprightMotion`), the drawing of the
animation once made, and the keys of the caches it came from. It is made in one
of two ways, and the features cannot tell which:

* from a full build (`brim_cli.model_files.derive.derive` of a `BuiltModel`):
  ``built`` then holds the symbolic model (its tree, System and parameter sources),
  for the commands that need it (``brim derive``, ``check``, ``describe-symbols``);
* from a prepared record (`brim_cli.model_files.prepared.read_prepared`): no
  symbolic model is built, ``built`` is None, and everything the features read
  comes from the record.

The choice between the two is made in one place, `brim_cli.pipeline.open_model`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sm

from brim_cli.dynamics import NumericEquationsOfMotion
from brim_cli.model_files.build import BuiltModel
from brim_cli.model_files.loader import LoadedFile

__all__ = ["ModelArtifact"]


@dataclass
class ModelArtifact:
    """Numeric equations of a model file with everything its commands read.

    Attributes
    ----------
    file : LoadedFile
        The model file (its data, path and locations for diagnostics).
    numeric : NumericEquationsOfMotion
        The compiled equations of motion.
    values : dict
        Parameter values. Built: every value the file gives (a `ParameterValues`).
        From a record: the symbols of ``numeric.parameters`` and, for values read only
        by name (metadata, expression controllers, the drawing), plain symbols.
    key : str
        The derivation's cache key (``model_hash`` in metadata.json).
    from_cache : bool
        Whether the equations were read from the cache.
    model_type, model_name : str
        The class and name of the model's root component.
    gravity : sympy.Symbol or None
        The symbol of gravity, None when the file turns gravity off.
    built : BuiltModel or None
        The symbolic model, when it was built (None from a prepared record).
    drawing : dict or None
        The animation's drawing as generated code (`Plotter.drawing_record`): from the
        record, or kept once a run of the built model has drawn it.
    record_key : str or None
        The key of the prepared record this artifact is written as after a success,
        taken when the file was opened (a run may change the file's data later, e.g.
        ``--duration``); None when no record is to be written.
    record_simulation : bool
        Whether that record holds what a simulation needs too (values by name,
        descriptions, the drawing once made), not only the upright motion.
    """

    file: LoadedFile
    numeric: NumericEquationsOfMotion
    values: dict
    key: str
    from_cache: bool
    model_type: str
    model_name: str
    gravity: sm.Basic | None
    timings: dict[str, float] = field(default_factory=dict)
    exports: dict[str, str] = field(default_factory=dict)  # file name -> text
    built: BuiltModel | None = None
    drawing: dict | None = None
    record_key: str | None = None
    record_simulation: bool = False
    descriptions: dict[str, str] = field(default_factory=dict)  # from a record, by name
    _motion: Any = field(default=None, repr=False)  # UprightMotion; of a built model on first use

    @classmethod
    def of_built(cls, built: BuiltModel, numeric: NumericEquationsOfMotion, key: str,
                 from_cache: bool, timings: dict[str, float] | None = None,
                 exports: dict[str, str] | None = None) -> ModelArtifact:
        """The artifact of a model built from its file (`derive`)."""
        return cls(built.file, numeric, built.values, key, from_cache,
                   type(built.root).__name__, built.root.name, built.gravity,
                   dict(timings or {}), dict(exports or {}), built)

    @property
    def motion(self) -> Any:
        """The `UprightMotion` of the model (guess of steady upright motion, indices
        of the forward speed and the roll angle)."""
        if self._motion is None:
            from brim_cli.dynamics.stability import UprightMotion

            self._motion = UprightMotion.of(self.require_built().root, self.numeric)
        return self._motion

    @property
    def section_data(self) -> dict[str, Any]:
        """What each section's check kept of the built model, by section key (e.g. the
        simulation section's animation vectors, resolved); empty from a record, whose
        drawing holds them."""
        return self.built.section_data if self.built is not None else {}

    def require_built(self) -> BuiltModel:
        """The symbolic model; a `RuntimeError` for an artifact read from a record
        (a command that needs the model must open it with ``symbolic=True``)."""
        if self.built is None:
            raise RuntimeError(f"{self.file.path}: the symbolic model was not built (it was "
                               "read from a prepared record)")
        return self.built

    def describe(self, symbol: sm.Basic) -> str:
        """Description of a symbol of the model (states, inputs and reactions from a
        record; every symbol of a built model)."""
        if self.built is not None:
            return self.built.describe(symbol)
        from brim_cli.naming import symbol_name

        return self.descriptions.get(symbol_name(symbol), "")

    def unit(self, symbol: sm.Basic) -> str | None:
        """Unit of a symbol of the model (`brim_cli.core.units.UNITS`), None when the
        model declares none: every symbol of a built model; the parameters, inputs and
        reactions of the equations (``numeric.units``) from a record."""
        if self.built is not None:
            return self.built.unit(symbol)
        from brim_cli.naming import symbol_name

        return self.numeric.units.get(symbol_name(symbol))

    def parameter_vector(self) -> list[float]:
        """Parameter values in the numeric order (missing ones raise)."""
        from brim_cli.dynamics import parameter_vector

        return list(parameter_vector(self.numeric, self.values))
