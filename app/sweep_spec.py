"""Sweep specs: which runs a ``guidesim sweep`` makes. Versioned JSON, validated with
pydantic like scenarios; every problem is one line naming the field::

    {"format": "guidesim-sweep", "version": 1, "name": "robustness",
     "source": "linear",                   # built-in scenario, or a scenario/session file
                                           # (relative to the spec file)
     "duration_s": 3,                      # optional: only the first 3 s of each run
     "inner": ["smc", "computed-torque"],  # names or plug-ins "file.py:Class"
     "realism": ["default"],               # realism profiles
     "seeds": [0, 1],
     "grid": {"realism.mass_error": [0.0, 0.2, 0.4]},          # any `guidesim run --set` key
     "random": {"samples": 4, "seed": 7,                       # uniform samples in [lo, hi]
                "ranges": {"realism.ft_noise_n": [0.0, 2.0]}},
     "closed_loop": true}                  # sessions: replay the hand (false: the forces)

The runs are every combination of realism × inner × grid values × random samples × seeds
(:func:`expand`), each an :class:`app.sweep_run.Case`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from app.jsonfile import Finite, check_version, validate_document
from app.text import UserError

FORMAT = "guidesim-sweep"
VERSIONS = (1,)
MAX_BYTES = 1_000_000
MAX_RUNS = 1_000_000

Value = float | str | list[float]


class SweepSpecError(UserError):
    """A sweep spec is invalid; the message is one line naming the field."""


class RandomModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    samples: int = Field(ge=1, le=100_000)
    seed: int = 0
    ranges: dict[str, tuple[Finite, Finite]] = Field(min_length=1)


class SweepModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    format: Literal["guidesim-sweep"]
    version: int
    name: str = Field(default="sweep", min_length=1, max_length=100)
    description: str = Field(default="", max_length=5000)
    source: str = Field(min_length=1, max_length=1000)
    duration_s: Finite | None = Field(default=None, gt=0, le=3600)
    inner: list[str] = Field(min_length=1, max_length=100)
    realism: list[str] = Field(default_factory=lambda: ["default"], min_length=1)
    seeds: list[int] = Field(default_factory=lambda: [0], min_length=1, max_length=10_000)
    grid: dict[str, list[Value]] = Field(default_factory=dict)
    random: RandomModel | None = None
    closed_loop: bool = True

    @field_validator("version")
    @classmethod
    def _version(cls, v: int) -> int:
        return check_version(v, VERSIONS)


@dataclass
class SweepSpec:
    model: SweepModel
    source_ref: str  # the source as a path the runner can open (resolved against the spec)
    origin: str

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def set_keys(self) -> list[str]:
        keys = list(self.model.grid)
        if self.model.random is not None:
            keys += [k for k in self.model.random.ranges if k not in keys]
        return keys


def _check_setting(where: str, key: str, value: Any) -> None:
    from app.realism import Realism
    from app.settings import apply_overrides
    from controllers import ControllerParams

    try:
        apply_overrides(ControllerParams(), Realism(), {key: value})
    except (UserError, ValueError) as exc:
        raise SweepSpecError(f"{where}: {exc}") from None


def parse_spec(text: str | bytes, origin: str = "<spec>", base_dir: FsPath | None = None):  # type: ignore[no-untyped-def]
    m = validate_document(
        text, origin, max_bytes=MAX_BYTES, error=SweepSpecError, fmt=FORMAT, model=SweepModel
    )
    for key, values in m.grid.items():
        if not values:
            raise SweepSpecError(f"grid.{key}: needs at least one value")
        for i, v in enumerate(values):
            _check_setting(f"grid.{key}[{i}]", key, v)
    if m.random is not None:
        for key, (lo, hi) in m.random.ranges.items():
            if key in m.grid:
                raise SweepSpecError(f"random.ranges.{key}: also in grid (use one of them)")
            if not lo <= hi:
                raise SweepSpecError(f"random.ranges.{key}: needs lo <= hi (got [{lo}, {hi}])")
            _check_setting(f"random.ranges.{key}", key, lo)
            _check_setting(f"random.ranges.{key}", key, hi)
    from app.scenario import BUILTIN_SCENARIOS
    from app.sweep_run import REALISM_PROFILES

    for i, r in enumerate(m.realism):
        if r not in REALISM_PROFILES:
            raise SweepSpecError(
                f"realism[{i}]: unknown profile {r!r} (known: {', '.join(REALISM_PROFILES)})"
            )
    source = m.source
    if source not in BUILTIN_SCENARIOS:
        file = FsPath(source)
        if not file.is_absolute() and base_dir is not None:
            file = base_dir / file
        if not file.is_file():
            raise SweepSpecError(
                f"source: {m.source!r} is neither a built-in scenario "
                f"({', '.join(BUILTIN_SCENARIOS)}) nor an existing file"
            )
        source = str(file)
    spec = SweepSpec(m, source, origin)
    n = n_runs(spec)
    if n > MAX_RUNS:
        raise SweepSpecError(f"{origin}: {n} runs is more than {MAX_RUNS}")
    return spec


def load_spec(file: str) -> SweepSpec:
    p = FsPath(file)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise SweepSpecError(f"{file}: cannot read ({exc.strerror})") from None
    return parse_spec(raw, str(p), p.parent)


def n_runs(spec: SweepSpec) -> int:
    m = spec.model
    n = len(m.realism) * len(m.inner) * len(m.seeds)
    for values in m.grid.values():
        n *= len(values)
    return n * (m.random.samples if m.random is not None else 1)


def random_samples(spec: SweepSpec) -> list[tuple[tuple[str, Any], ...]]:
    """The random part's samples: uniform in each range, from ``random.seed`` (reproducible)."""
    r = spec.model.random
    if r is None:
        return [()]
    rng = np.random.default_rng(r.seed)
    keys = list(r.ranges)
    lo = np.array([r.ranges[k][0] for k in keys])
    hi = np.array([r.ranges[k][1] for k in keys])
    draws = lo + (hi - lo) * rng.random((r.samples, len(keys)))
    return [tuple((k, float(v)) for k, v in zip(keys, row, strict=True)) for row in draws]


def expand(spec: SweepSpec):  # type: ignore[no-untyped-def]
    """The runs of the spec, in a fixed order (the table's row order)."""
    from app.sweep_run import Case, source_of

    source, name, base = source_of(spec.source_ref)
    m = spec.model
    grid_keys = list(m.grid)
    grid = [
        tuple(zip(grid_keys, combo, strict=True)) for combo in itertools.product(*m.grid.values())
    ]
    cases = []
    for realism in m.realism:
        for inner in m.inner:
            for g in grid:
                for rnd in random_samples(spec):
                    for seed in m.seeds:
                        cases.append(
                            Case(
                                source,
                                name,
                                inner=inner,
                                overrides=(*g, *rnd),
                                seed=seed,
                                realism=realism,
                                duration_s=m.duration_s,
                                closed_loop=m.closed_loop,
                                base_dir=base,
                            )
                        )
    return cases
