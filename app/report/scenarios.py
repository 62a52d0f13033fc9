"""The scenarios a report runs: the built-ins, or their quick (time-scaled) variants.

Full mode uses the built-in scenarios unchanged (``guidesim run linear`` etc.). Quick mode
halves every time (push windows, ramps, duration, region checks) and the path length, so
the robot's speeds, the forces and the order of events stay those of the full run at half
the cost: the line ends half way to B, the helix has one turn instead of two (same radius
and rise per turn). The report also has scenarios of its own (:data:`REPORT_SCENARIOS`,
JSON files beside this module). Quick variants and report scenarios are written to
``DIR/scenarios/*.json`` so that ``guidesim run DIR/scenarios/NAME.json`` reproduces any
run of the report (except the fixed-mass admittance runs).
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

from app.scenario import (
    BUILTIN_SCENARIOS,
    Scenario,
    builtin_scenario_text,
    load_scenario,
    parse_scenario,
)

QUICK_FACTOR = 0.5  # time and path-length scale of quick mode [-]


def _scaled_path(ref: str | dict[str, Any], k: float) -> dict[str, Any]:
    """The path spec of a built-in path shortened to fraction ``k`` of its length."""
    from app.scenario import resolve_path

    spec = resolve_path(ref, None).to_spec()
    params = dict(spec["params"])
    if spec["type"] == "line":
        a, b = params["start"], params["end"]
        params["end"] = [ai + k * (bi - ai) for ai, bi in zip(a, b, strict=True)]
    elif spec["type"] == "helix":
        params["turns"] = params["turns"] * k
    else:
        raise ValueError(f"quick mode cannot shorten a {spec['type']!r} path")
    spec["params"] = params
    spec["name"] = f"{spec['name']}-quick"
    return spec


REPORT_SCENARIOS = ("admittance-fam",)  # scenarios of this package (JSON beside this file)


def scenario_text(name: str) -> str:
    """JSON text of a built-in scenario or of one of :data:`REPORT_SCENARIOS`."""
    if name in REPORT_SCENARIOS:
        return resources.files("app.report").joinpath(f"{name}.json").read_text("utf-8")
    if name in BUILTIN_SCENARIOS:
        return builtin_scenario_text(name)
    raise ValueError(f"not a built-in or report scenario: {name!r}")


def quick_variant_text(name: str, k: float = QUICK_FACTOR) -> str:
    """JSON text of the quick variant of scenario ``name`` (times and length × k)."""
    data = json.loads(scenario_text(name))
    data["name"] = f"{name}-quick"
    data["description"] = (
        f"QUICK variant of {name!r} (guidesim report --quick): all times and the path length "
        f"scaled by {k:g}. " + data.get("description", "")
    )
    data["path"] = _scaled_path(data["path"], k)
    data["duration_s"] = round(data["duration_s"] * k, 6)
    for p in data.get("pushes", []):
        for key in ("start_s", "end_s", "ramp_s"):
            if key in p:
                p[key] = round(p[key] * k, 6)
    data["checks"] = {
        key: [[round(x * k, 6) for x in w] for w in windows]
        for key, windows in data.get("checks", {}).items()
    }
    return json.dumps(data, indent=2) + "\n"


def scenario_source(name: str, quick: bool) -> str:
    """What an :class:`~app.report.experiments.Experiment` carries: a built-in name (full
    mode) or a scenario's JSON text (quick variants, the report's own scenarios)."""
    if quick:
        return quick_variant_text(name)
    return name if name in BUILTIN_SCENARIOS else scenario_text(name)


def load_source(source: str) -> Scenario:
    """Inverse of :func:`scenario_source`."""
    if source.lstrip().startswith("{"):
        return parse_scenario(source, "report:quick")
    return load_scenario(source)


def source_name(source: str) -> str:
    """The scenario's name without parsing the whole thing."""
    if source.lstrip().startswith("{"):
        return str(json.loads(source)["name"])
    return source
