"""guidesim application: the simulated cell, scenarios, the CLI and (later) the web server.

:class:`Plant` is the only owner of MuJoCo state; :class:`Simulation` wires it to the pure
controllers of :mod:`controllers`; :func:`run_scenario` runs a scenario headless.
"""

from app.plant import Plant, PlantDivergedError
from app.realism import IDEAL, Realism, RealismError
from app.scenario import BUILTIN_SCENARIOS, Scenario, ScenarioError, load_scenario, parse_scenario
from app.settings import SettingError, apply_overrides
from app.simulation import SimConfig, Simulation

__all__ = [
    "BUILTIN_SCENARIOS",
    "IDEAL",
    "Plant",
    "PlantDivergedError",
    "Realism",
    "RealismError",
    "Scenario",
    "ScenarioError",
    "SettingError",
    "SimConfig",
    "Simulation",
    "apply_overrides",
    "load_scenario",
    "parse_scenario",
]
