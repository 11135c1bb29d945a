"""Simulation: the Simulator, named controllers, and the 3D plotter.

Every name loads on first use: the model file's simulation section
(`brim_cli.simulation.section`) is registered by commands that never simulate.
"""

__all__ = ["CONTROLLERS", "Controller", "ControllerError", "InitializationError",
           "Plotter", "SignalContext", "SimulationResult", "Simulator", "bind_inputs",
           "controller_from_dict"]

_LAZY = {**dict.fromkeys(("CONTROLLERS", "Controller", "ControllerError", "SignalContext",
                          "bind_inputs", "controller_from_dict"),
                         "brim_cli.simulation.controllers"),
         "Plotter": "brim_cli.simulation.plotter",
         "InitializationError": "brim_cli.simulation.simulator",
         "SimulationResult": "brim_cli.simulation.simulator",
         "Simulator": "brim_cli.simulation.simulator"}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'brim_cli.simulation' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
