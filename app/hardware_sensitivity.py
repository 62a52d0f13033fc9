"""How Table 2 and Table 3 under ``hardware`` move when one setting moves.

    python -m app.hardware_sensitivity reference.k_pos,reference.k_rot 1 2 5 40
    python -m app.hardware_sensitivity "realism.joint_stiffness_nm_rad[5]" 6000 12000 20000

For each value, the linear test and the three helix tests run under ``--realism hardware``
with that one override (``KEY=VALUE``, exactly what ``guidesim run ... --realism hardware
--set KEY=VALUE`` runs; several keys joined by commas all get the value; ``KEY[j]`` changes
joint j (1-6) of a six-value key and keeps the profile's other five). Nothing is refitted:
every other value is the profile's. One row per value: the worst ratio to the paper's Table 2
and the values outside 0.5x-2x, as the summary reports them (link-side angles, true TCP) and
from the encoders (as the paper measured), then Table 3's differences both ways.

This is how the assets README's "Routes tried for Table 3" were measured: a diagnostic of
what the helix differences rest on, not a calibration (that is ``app.calibrate_hardware``).
"""

from __future__ import annotations

import argparse
import re
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from app.calibrate_hardware import (
    BAND,
    PAPER_CART_MM,
    PAPER_FM_CVF_MM,
    PAPER_FM_FAM_MM,
    PAPER_JOINT_MRAD,
)
from app.hardware_effects import hardware_summary
from app.realism_profiles import HARDWARE
from app.runner import make_config
from app.scenario import load_scenario

SCENARIOS = ("linear", "helix-fm", "helix-fam", "helix-cvf")
TABLE2_LABELS = ("j1", "j2", "j3", "j4", "j5", "j6", "x", "y", "z")
_INDEXED = re.compile(r"^realism\.(\w+)\[([1-6])\]$")


def overrides_for(keys: str, value: str) -> dict[str, str]:
    """The ``--set`` overrides that put ``value`` into every key of ``keys`` (comma-joined)."""
    out: dict[str, str] = {}
    for key in keys.split(","):
        m = _INDEXED.match(key.strip())
        if m is None:
            out[key.strip()] = value
            continue
        name, joint = m.group(1), int(m.group(2))
        base = getattr(HARDWARE, name, None)
        if not isinstance(base, tuple) or len(base) != 6:
            raise ValueError(f"{key}: realism.{name} is not a six-value key of the profile")
        vec = list(base)
        vec[joint - 1] = float(value)
        out[f"realism.{name}"] = ",".join(f"{x:g}" for x in vec)
    return out


def table2_ratios(summary: dict[str, Any]) -> np.ndarray:
    """(9,) ours / paper for joints 1-6 and x, y, z of one linear-test summary (or its
    ``measured`` block)."""
    ours = np.r_[summary["rmse_joint_mrad"], summary["rmse_cart_mm"]]
    return ours / np.r_[PAPER_JOINT_MRAD, PAPER_CART_MM]


def _table2_cell(ratios: np.ndarray) -> str:
    worst = int(np.argmax(np.abs(np.log(ratios))))
    out = [
        f"{TABLE2_LABELS[i]} {r:.2f}" for i, r in enumerate(ratios) if not BAND[0] <= r <= BAND[1]
    ]
    return f"{ratios[worst]:.2f}× ({TABLE2_LABELS[worst]}); outside: {', '.join(out) or 'none'}"


def _diff_cell(d: float, paper: float) -> str:
    ratio = d / paper
    return f"{d:.4f} ({ratio:.2f}×{'' if BAND[0] <= ratio <= BAND[1] else ', outside'})"


def row(value: str, res: dict[str, dict[str, Any]]) -> str:
    """One markdown row of the table for the four summaries of one value."""
    lin = res["linear"]
    fm, fam, cvf = (res[n]["rmse_path_mm"] for n in SCENARIOS[1:])
    efm, efam, ecvf = (res[n]["measured"]["rmse_path_mm"] for n in SCENARIOS[1:])
    return (
        f"| {value} | {_table2_cell(table2_ratios(lin))} "
        f"| {_table2_cell(table2_ratios(lin['measured']))} "
        f"| {_diff_cell(abs(fm - fam), PAPER_FM_FAM_MM)} "
        f"| {_diff_cell(abs(fm - cvf), PAPER_FM_CVF_MM)} "
        f"| {_diff_cell(abs(efm - efam), PAPER_FM_FAM_MM)} "
        f"| {_diff_cell(abs(efm - ecvf), PAPER_FM_CVF_MM)} |"
    )


HEADER = (
    "| {keys} | Table 2 worst, true (summary) | Table 2 worst, from the encoders "
    "| \\|FM − FAM\\| true | \\|FM − CVF\\| true | \\|FM − FAM\\| encoders "
    "| \\|FM − CVF\\| encoders |\n|---|---|---|---|---|---|---|"
)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m app.hardware_sensitivity", description=__doc__)
    p.add_argument("keys", help="KEY, KEY,KEY or realism.KEY[j] (joint j of a six-value key)")
    p.add_argument("values", nargs="+", help="the values to try")
    p.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    args = p.parse_args(argv)
    try:
        sets = {v: overrides_for(args.keys, v) for v in args.values}
        for ov in sets.values():  # every override checked before anything runs
            make_config(load_scenario("linear"), profile_name="hardware", overrides=ov)
    except ValueError as exc:  # a bad key or value (SettingError, RealismError): one line
        p.error(str(exc))
    jobs = [(v, n) for v in args.values for n in SCENARIOS]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        out = list(pool.map(hardware_summary, [n for _, n in jobs], [sets[v] for v, _ in jobs]))
    res: dict[str, dict[str, dict[str, Any]]] = {}
    for (v, n), s in zip(jobs, out, strict=True):
        res.setdefault(v, {})[n] = s
    print(
        f"--realism hardware with {args.keys} changed (paper: Table 2; Table 3 |FM - FAM| "
        f"{PAPER_FM_FAM_MM}, |FM - CVF| {PAPER_FM_CVF_MM} mm); band {BAND[0]}x-{BAND[1]}x"
    )
    print(HEADER.format(keys=args.keys))
    for v in args.values:
        print(row(v, res[v]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
