"""Simulation: the Simulator, named controllers, and the 3D plotter."""

from brim_cli.simulation.controllers import (
    CONTROLLERS, Controller, ControllerError, SignalContext, bind_inputs, controller_from_dict)
from brim_cli.simulation.plotter import Plotter
from brim_cli.simulation.simulator import InitializationError, SimulationResult, Simulator

__all__ = ["CONTROLLERS", "Controller", "ControllerError", "InitializationError",
           "Plotter", "SignalContext", "SimulationResult", "Simulator", "bind_inputs",
           "controller_from_dict"]
