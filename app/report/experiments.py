"""What a report runs: one :class:`Experiment` per closed-loop run, and the plan of them.

Each experiment is exactly a ``guidesim run`` (same :func:`app.runner.make_config` and
:func:`app.runner.run_scenario`); ``inner`` and ``admittance`` are registered names or
``file.py:Class`` plug-in specs (:mod:`controllers.registry`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from app.realism_profiles import profile
from app.report.scenarios import scenario_source, source_name

INNER_COMPARISON = ("smc", "pd-gravity", "computed-torque", "fosmc", "fosmc-bl")
ROBUST_INNERS = ("smc", "computed-torque")
CONSTANT_C = 750.0  # constant damping of the admittance comparison [N s/m] (mid-range)
MASS_LEVELS_FULL = (0.0, 0.05, 0.1, 0.2, 0.4, 0.6, 0.8)
NOISE_LEVELS_FULL = (0.1, 0.5, 1.0, 2.0)
MASS_LEVELS_QUICK = (0.05, 0.4)  # 0.05: the default run, shared
NOISE_LEVELS_QUICK = (0.1, 2.0)
# Realism profiles of the sections on the switches (app/report/switches.py); the quick
# report runs them under "default" only (its time budget).
SWITCH_PROFILES: tuple[str, ...] = ("default", "hardware")


@dataclass(frozen=True)
class Experiment:
    """One run. ``source`` is a built-in scenario name or a scenario's JSON text."""

    source: str
    inner: str = "smc"
    overrides: tuple[tuple[str, Any], ...] = ()
    seed: int = 0
    admittance: str = "paper"  # an admittance law (controllers.registry.ADMITTANCE_LAWS)
    keep_rows: bool = False
    realism: str = "default"  # a realism profile name (app/realism_profiles.py)

    @property
    def scenario_name(self) -> str:
        return source_name(self.source)

    @property
    def key(self) -> str:
        """Unique, file-name safe id, e.g. ``helix-cvf__smc__realism.mass_error=0.2``."""
        parts = [self.scenario_name, _safe(self.inner)]
        parts += [f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in self.overrides]
        if self.admittance != "paper":
            parts.append(f"admittance-{_safe(self.admittance)}")
        if self.realism != "default":
            parts.append(f"realism-{self.realism}")
        if self.seed:
            parts.append(f"seed{self.seed}")
        return "__".join(parts)

    @property
    def cost(self) -> float:
        """Rough cost: the simulated duration [s] (for scheduling and the progress bar)."""
        from app.report.scenarios import load_source

        return load_source(self.source).duration_s

    def command(self, scenario_ref: str) -> str:
        """The ``guidesim run`` command line that reproduces this run (None if none can)."""
        sets = " ".join(f"--set {k}={_text(v)}" for k, v in self.overrides)
        cmd = f"guidesim run {scenario_ref} --out OUT --inner {self.inner} --seed {self.seed}"
        if self.realism != "default":
            cmd += f" --realism {self.realism}"
        if self.admittance != "paper":
            cmd += f" --admittance {self.admittance}"
        return f"{cmd} {sets}".rstrip()


def _safe(ref: str) -> str:
    """A plug-in spec /dir/file.py:Class as a file-name safe ``file.py-Class``."""
    return re.sub(r"[^A-Za-z0-9._=-]+", "-", ref.rsplit("/", 1)[-1])


def _text(value: Any) -> str:
    """A ``--set`` value as typed: numbers with %g, booleans as true/false."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float | int):
        return f"{value:g}"
    return str(value)


def _with(exp: Experiment, **kw: Any) -> Experiment:
    return Experiment(**{**exp.__dict__, **kw})


def _realism_override(
    key: str, value: float, realism: str = "default"
) -> tuple[tuple[str, Any], ...]:
    """Nothing if ``value`` is the profile's (so that run is shared, not repeated)."""
    default = getattr(profile(realism), key)
    return () if value == default else ((f"realism.{key}", float(value)),)


@dataclass
class Plan:
    """The experiments of a report, by role."""

    quick: bool
    seed: int
    linear: Experiment
    helix: dict[str, Experiment]  # "FM", "FAM", "CVF"
    inner: dict[str, Experiment]  # inner-loop name -> run on helix CVF
    admittance: dict[str, Experiment]  # variant label -> run on admittance-fam
    mass: dict[tuple[str, float], Experiment]  # (inner, mass_error) -> run on helix CVF
    noise: dict[tuple[str, float], Experiment]  # (inner, ft_noise_n) -> run on helix CVF
    mass_levels: tuple[float, ...] = field(default=())
    noise_levels: tuple[float, ...] = field(default=())
    # (profile, noise_aware_threshold, ft_noise_n) -> helix FM run (app/report/switches.py)
    thresholds: dict[tuple[str, bool, float], Experiment] = field(default_factory=dict)
    # (profile, case, push_feedforward) -> run; case "linear", "FM", "FAM", "CVF"
    laws: dict[tuple[str, str, bool], Experiment] = field(default_factory=dict)
    profiles: tuple[str, ...] = field(default=())
    threshold_levels: tuple[float, ...] = field(default=())
    # (profile, case) -> run; case "linear", "FM", "FAM", "CVF" (app/report/profiles.py)
    profile_runs: dict[tuple[str, str], Experiment] = field(default_factory=dict)
    # inner-loop name -> the inner-comparison run under "hardware" (full report only)
    inner_hardware: dict[str, Experiment] = field(default_factory=dict)
    # (case, label) -> helix run under "hardware" on the tool's shaking (app/report/switches.py)
    shakes: dict[tuple[str, str], Experiment] = field(default_factory=dict)

    def unique(self) -> list[Experiment]:
        """All distinct experiments, most expensive first."""
        seen: dict[str, Experiment] = {}
        groups = [
            [self.linear],
            self.helix.values(),
            self.inner.values(),
            self.admittance.values(),
            self.mass.values(),
            self.noise.values(),
            self.thresholds.values(),
            self.laws.values(),
            self.profile_runs.values(),
            self.inner_hardware.values(),
            self.shakes.values(),
        ]
        for group in groups:
            for exp in group:
                old = seen.get(exp.key)
                if old is None or (exp.keep_rows and not old.keep_rows):
                    seen[exp.key] = exp
        return sorted(seen.values(), key=lambda e: -e.cost)


def make_plan(
    quick: bool = False,
    seed: int = 0,
    profiles: tuple[str, ...] | None = None,
    inners: tuple[str, ...] = (),
    admittances: tuple[str, ...] = (),
    realism: str = "default",
) -> Plan:
    """The report's runs, under the realism profile ``realism``; ``inners``/``admittances``
    (plug-in specs or registered names) join the inner-loop and the admittance-law
    comparisons; ``profiles`` are the realism profiles of the switch sections (default:
    SWITCH_PROFILES, the quick report: "default")."""
    if profiles is None:
        profiles = ("default",) if quick else SWITCH_PROFILES
    src = {name: scenario_source(name, quick) for name in ("linear", "helix-fm", "helix-fam")}
    src["helix-cvf"] = scenario_source("helix-cvf", quick)
    r = realism
    base = Experiment(source=src["helix-cvf"], seed=seed, realism=r)
    helix = {
        "FM": Experiment(source=src["helix-fm"], seed=seed, keep_rows=True, realism=r),
        "FAM": Experiment(source=src["helix-fam"], seed=seed, keep_rows=True, realism=r),
        "CVF": _with(base, keep_rows=True),
    }
    from controllers.registry import resolve_admittance, resolve_inner

    inner = {name: _with(base, inner=name, keep_rows=True) for name in INNER_COMPARISON}
    for ref in inners:  # listed by their label (a plug-in: "Class (file.py)")
        entry = resolve_inner(ref)
        if entry.name not in INNER_COMPARISON:
            inner[entry.label] = _with(base, inner=entry.name, keep_rows=True)
    fam = Experiment(
        source=scenario_source("admittance-fam", quick), seed=seed, keep_rows=True, realism=r
    )
    c = CONSTANT_C
    admittance = {
        "constant damping": _with(
            fam, admittance="constant-damping", overrides=(("constant_damping.c", c),)
        ),
        "adaptive damping, fixed mass": _with(fam, admittance="fixed-mass"),
        "adaptive damping, fixed m/c (paper)": fam,
    }
    for ref in admittances:
        law = resolve_admittance(ref)
        if law.name not in ("paper", "fixed-mass", "constant-damping"):
            admittance.setdefault(law.label, _with(fam, admittance=law.name))
    mass_levels = MASS_LEVELS_QUICK if quick else MASS_LEVELS_FULL
    noise_levels = NOISE_LEVELS_QUICK if quick else NOISE_LEVELS_FULL
    mass = {
        (i, m): _with(base, inner=i, overrides=_realism_override("mass_error", m, r))
        for i in ROBUST_INNERS
        for m in mass_levels
    }
    noise = {
        (i, n): _with(base, inner=i, overrides=_realism_override("ft_noise_n", n, r))
        for i in ROBUST_INNERS
        for n in noise_levels
    }
    from app.report.switches import law_runs, shake_runs, threshold_runs

    thresholds, threshold_levels = threshold_runs(src, quick, seed, profiles)
    laws = law_runs(src, seed, profiles)
    from app.report.profiles import inner_hardware_runs, profile_runs

    # the quick report: the profile section on the quick scenarios; the hardware inner-loop
    # comparison only in the full report (its cost; the section says so)
    inner_hardware = {} if quick else inner_hardware_runs(inner)
    return Plan(
        profile_runs=profile_runs(src, seed),
        inner_hardware=inner_hardware,
        thresholds=thresholds,
        shakes=shake_runs(src, seed, profiles),
        laws=laws,
        profiles=profiles,
        threshold_levels=threshold_levels,
        quick=quick,
        seed=seed,
        linear=Experiment(source=src["linear"], seed=seed, keep_rows=True, realism=r),
        helix=helix,
        inner=inner,
        admittance=admittance,
        mass=mass,
        noise=noise,
        mass_levels=mass_levels,
        noise_levels=noise_levels,
    )
