"""Scenario files: a path, a scripted human, parameter overrides and a duration.

Versioned JSON validated with pydantic; every problem is one line naming the field::

    {"format": "guidesim-scenario", "version": 1, "name": "helix-cvf",
     "description": "...",
     "path": "paper-helix",                 # a built-in name, a path file, or an inline spec
     "duration_s": 50,
     "set": {"admittance.f_v": 40},         # same keys as `guidesim run --set`
     "pushes": [{"start_s": 30, "end_s": 34, "frame": "tnb", "direction": [-1, 0, 0],
                 "magnitude_n": 30, "ramp_s": 0.5, "tremor_n": 0.5,
                 "at": [0, 0, -0.08]}],          # optional: point in the tool frame [m]
     "checks": {"z_push_windows": [[59.5, 63.5]]}}   # optional, for the report
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path as FsPath
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from app.forces import ForceSchedule, Push
from app.jsonfile import Finite, check_version, validate_document
from app.text import UserError
from paths import Path

FORMAT = "guidesim-scenario"
VERSIONS = (1,)
MAX_BYTES = 1_000_000


class ScenarioError(UserError):
    """A scenario file or name is invalid; the message is one line naming the problem."""


class PushModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    start_s: Finite = Field(ge=0)
    end_s: Finite = Field(ge=0)
    direction: tuple[Finite, Finite, Finite]
    magnitude_n: Finite = Field(ge=0, le=2000)
    frame: Literal["base", "tnb"] = "base"
    ramp_s: Finite = Field(default=0.3, ge=0, le=60)
    tremor_n: Finite = Field(default=0.0, ge=0, le=200)
    # application point: tool frame, relative to the TCP [m] (where the hand holds the tool)
    at: tuple[Finite, Finite, Finite] = (0.0, 0.0, 0.0)

    @field_validator("at")
    @classmethod
    def _near_tool(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if math.sqrt(sum(x * x for x in v)) > 1.0:
            raise ValueError("must be within 1 m of the TCP")
        return v

    @field_validator("direction")
    @classmethod
    def _nonzero(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if math.sqrt(sum(x * x for x in v)) < 1e-9:
            raise ValueError("must not be the zero vector")
        return v


class ScenarioModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    format: Literal["guidesim-scenario"]
    version: int
    name: str = Field(min_length=1, max_length=100)
    description: str = Field(default="", max_length=5000)
    path: str | dict[str, Any]
    duration_s: Finite = Field(gt=0, le=3600)
    set: dict[str, float | str | list[float]] = Field(default_factory=dict)
    pushes: list[PushModel] = Field(default_factory=list, max_length=1000)
    checks: dict[str, list[list[Finite]]] = Field(default_factory=dict)

    @field_validator("version")
    @classmethod
    def _version(cls, v: int) -> int:
        return check_version(v, VERSIONS)


class Scenario:
    """A loaded scenario: the path object, the force schedule and the overrides."""

    def __init__(self, spec: ScenarioModel, path: Path, source: str) -> None:
        self.spec = spec
        self.name = spec.name
        self.path = path
        self.source = source
        self.duration_s = float(spec.duration_s)
        self.overrides: dict[str, Any] = dict(spec.set)
        for i, p in enumerate(spec.pushes):
            if p.end_s <= p.start_s:
                raise ScenarioError(f"pushes.{i}.end_s: must be > start_s")
        self.pushes = [Push(**p.model_dump()) for p in spec.pushes]

    def schedule(self, seed: int) -> ForceSchedule:
        return ForceSchedule(self.pushes, seed)


def resolve_path(ref: str | dict[str, Any], base_dir: FsPath | None) -> Path:
    """A path reference in a scenario: built-in name, file (relative to the scenario) or spec."""
    from app.pathref import resolve_path_ref

    return resolve_path_ref(ref, base_dir=base_dir)


def parse_scenario(text: str | bytes, source: str = "<text>", base_dir=None) -> Scenario:
    spec = validate_document(
        text, source, max_bytes=MAX_BYTES, error=ScenarioError, fmt=FORMAT, model=ScenarioModel
    )
    return Scenario(spec, resolve_path(spec.path, base_dir), source)


BUILTIN_SCENARIOS = ("linear", "helix-fm", "helix-fam", "helix-cvf")


def builtin_scenario_text(name: str) -> str:
    return resources.files("app.scenarios").joinpath(f"{name}.json").read_text("utf-8")


def load_scenario(ref: str) -> Scenario:
    """A built-in scenario name or a scenario file path."""
    if ref in BUILTIN_SCENARIOS:
        return parse_scenario(builtin_scenario_text(ref), f"builtin:{ref}")
    file = FsPath(ref)
    if not file.is_file():
        raise ScenarioError(
            f"scenario {ref!r}: not a built-in ({', '.join(BUILTIN_SCENARIOS)}) nor a file"
        )
    try:
        raw = file.read_bytes()
    except OSError as exc:
        raise ScenarioError(f"{ref}: cannot read ({exc.strerror})") from None
    return parse_scenario(raw, str(file), file.parent)
