"""Report sections on what the results rest on: the extensions' switches, per realism profile.

- **Where the threshold breaks**: helix FM (the virtual force alone should carry the robot to
  the goal) at rising F/T noise, with ``conditioning.noise_aware_threshold`` off and on: does
  it reach the goal, and how many idle ticks does the mode select (14) take for a push?
- **The paper's law and the extension**: the linear test and the three helix cases with
  ``smc.push_feedforward`` off (eq. (4) as written) and on (the default).
- **The tool shaken by its drives** (under ``hardware``): helix FM and CVF with the torque
  ripple off and with a slower force filter, against the profile as it is: the sensor also
  feels the tool's vibration, which the tare (taken at rest) cannot see.

Every run is an ordinary ``guidesim run`` (the report's run table gives the command); the
realism profiles are a parameter (:data:`app.report.experiments.SWITCH_PROFILES`).
"""

from __future__ import annotations

from typing import Any

from app.realism_profiles import profile as realism_profile
from app.report import tables
from app.report.execute import ExperimentResult
from app.report.experiments import Experiment

THRESHOLD_LEVELS_FULL = (0.1, 0.5, 1.0, 2.0, 4.0)  # realism.ft_noise_n [N]
THRESHOLD_LEVELS_QUICK = (0.1, 2.0)
LAW_CASES = {"linear": "linear", "FM": "helix-fm", "FAM": "helix-fam", "CVF": "helix-cvf"}
OPTION = "conditioning.noise_aware_threshold"
FEEDFORWARD = "smc.push_feedforward"
# label -> overrides of the shake runs (helix FM and CVF under hardware)
SHAKE_CASES: dict[str, tuple[tuple[str, Any], ...]] = {
    "the profile as it is": (),
    "torque ripple off": (("realism.torque_ripple", 0.0),),
    "force low-pass at 10 Hz": (("conditioning.cutoff_hz", 10.0),),
}
SHAKE_SCENARIOS = {"FM": "helix-fm", "CVF": "helix-cvf"}


def threshold_runs(
    src: dict[str, str], quick: bool, seed: int, profiles: tuple[str, ...]
) -> tuple[dict[tuple[str, bool, float], Experiment], tuple[float, ...]]:
    """(profile, option, noise) -> helix FM run; the profile's own values (option off, the
    profile's noise) are left out of the overrides so that run is shared with the helix and
    profile sections'."""
    levels = THRESHOLD_LEVELS_QUICK if quick else THRESHOLD_LEVELS_FULL
    runs = {}
    for profile in profiles:
        for option in (False, True):
            for noise in levels:
                over: list[tuple[str, Any]] = []
                if noise != realism_profile(profile).ft_noise_n:
                    over.append(("realism.ft_noise_n", float(noise)))
                if option:
                    over.append((OPTION, True))
                runs[(profile, option, noise)] = Experiment(
                    source=src["helix-fm"], seed=seed, overrides=tuple(over), realism=profile
                )
    return runs, levels


def shake_runs(
    src: dict[str, str], seed: int, profiles: tuple[str, ...]
) -> dict[tuple[str, str], Experiment]:
    """(case, label) -> helix run under ``hardware`` (none if the plan has no hardware)."""
    if "hardware" not in profiles:
        return {}
    return {
        (case, label): Experiment(
            source=src[name], seed=seed, overrides=over, realism="hardware", keep_rows=False
        )
        for case, name in SHAKE_SCENARIOS.items()
        for label, over in SHAKE_CASES.items()
    }


def shake_section(plan: Any, res: dict[str, ExperimentResult]) -> list[str]:
    """Section 8's part on the tool's own shaking under ``hardware`` (empty without it)."""
    if not plan.shakes:
        return []
    md = [
        "",
        "Under `hardware` the threshold is crossed with no noise to speak of: the drives' "
        "torque ripple (`realism.torque_ripple`) shakes the tool, the sensor feels the tool's "
        "inertia, and the conditioner removes only the load of the *commanded* acceleration. "
        "The tare is taken at rest, so the noise-aware threshold cannot see it either. The "
        "same runs with the ripple off, and with the force low-pass at 10 Hz instead of 25 "
        "(`conditioning.cutoff_hz`, a setting, not an extension):",
        "",
    ]
    header = [
        "case",
        "change",
        "rms ‖f_ext‖ while nobody pushes [N]",
        "idle ticks seen as a push",
        "s = 1 at [s]",
        "final s",
        "path RMSE [mm]",
        "status",
    ]
    rows = []
    for (case, label), exp in plan.shakes.items():
        r = res[exp.key]
        s = r.summary
        rms = r.extras.get("idle_force_rms_n")
        rows.append(
            [
                case,
                label,
                tables.num(rms) if rms is not None else "-",
                _idle_human_ticks(r),
                tables.num(s["reached_goal_s"]) if s else "-",
                tables.num(s["final_s"]) if s else "-",
                tables.num(s["rmse_path_mm"]) if s else "-",
                tables.status(r),
            ]
        )
    return [*md, tables.table(header, rows)]


def law_runs(
    src: dict[str, str], seed: int, profiles: tuple[str, ...]
) -> dict[tuple[str, str, bool], Experiment]:
    """(profile, case, push_feedforward) -> run (with the feedforward on: the default run)."""
    runs = {}
    for profile in profiles:
        for case, name in LAW_CASES.items():
            for ff in (True, False):
                over = () if ff else ((FEEDFORWARD, False),)
                keep = case == "linear" or profile != "default"
                runs[(profile, case, ff)] = Experiment(
                    source=src[name], seed=seed, overrides=over, realism=profile, keep_rows=keep
                )
    return runs


def _idle_human_ticks(res: ExperimentResult) -> str:
    share = res.extras.get("false_human_mode_share")
    n = res.summary["samples"] if res.summary else None
    if share is None or n is None:
        return "-"
    return f"{round(share * n):d} ({tables.num(100 * share, 3)} %)"


def threshold_section(plan: Any, res: dict[str, ExperimentResult]) -> list[str]:
    md = [
        "## 8. Where the force threshold breaks: F/T noise, with and without the noise-aware "
        "threshold",
        "",
        "Helix FM (f_v = 40 N, nobody pushes: the robot should go to the goal by itself). The "
        "sensor noise is white, per axis; the 25 Hz filter lets about a quarter of it through "
        "(rms |f| ≈ 0.41 σ). Where that crosses f_th = 1.2 N the mode select (14) takes the "
        "noise for a push, the virtual force drops out and the robot stalls. "
        f"`{OPTION}=true` (an extension, off by default) measures the filtered noise during "
        "the 0.2 s tare and raises the threshold to `conditioning.noise_k` (4) times its rms "
        "|f|, never below f_th. Idle ticks seen as a push: ticks after the tare with "
        "nobody pushing in which mode = human.",
        "",
    ]
    for profile in plan.profiles:
        rows = []
        for noise in plan.threshold_levels:
            for option in (False, True):
                r = res[plan.thresholds[(profile, option, noise)].key]
                s = r.summary
                cond = (s or {}).get("conditioning", {})
                rows.append(
                    [
                        tables.num(noise),
                        "on" if option else "off",
                        tables.num(cond.get("f_th_effective_n")),
                        tables.num(s["reached_goal_s"]) if s else "-",
                        tables.num(s["final_s"]) if s else "-",
                        _idle_human_ticks(r),
                        tables.num(s["rmse_path_mm"]) if s else "-",
                        tables.status(r),
                    ]
                )
        header = [
            "ft_noise_n [N]",
            "noise-aware threshold",
            "effective f_th [N]",
            "s = 1 at [s]",
            "final s",
            "idle ticks seen as a push",
            "path RMSE [mm]",
            "status",
        ]
        md += [f"Realism profile `{profile}`:", "", tables.table(header, rows)]
    return md


def law_section(plan: Any, res: dict[str, ExperimentResult]) -> list[str]:
    md = [
        "## 9. The paper's law and the push feedforward",
        "",
        "Eq. (4) computes the torque from the nominal model alone; the inner loop here also "
        "feeds the measured push wrench forward, −J_oᵀ [f; m] at the sensor (eq. (1) carries "
        f"the push; `{FEEDFORWARD}`, on by default, is that extension). Off, the SMC must "
        "reject the whole push through its robustness term. Same scenarios, seed and realism; "
        "only the switch changes.",
        "",
    ]
    for profile in plan.profiles:
        rows = []
        fm = {}
        for ff in (False, True):
            fm[ff] = res[plan.laws[(profile, "FM", ff)].key].summary
        for case in LAW_CASES:
            for ff in (False, True):
                r = res[plan.laws[(profile, case, ff)].key]
                s = r.summary
                if s is None:
                    rows.append([case, "on" if ff else "off", tables.status(r), *[""] * 6])
                    continue
                diff = "-"
                base = fm[ff]
                if case in ("FAM", "CVF") and base is not None:
                    diff = tables.num(abs(s["rmse_path_mm"] - base["rmse_path_mm"]))
                rows.append(
                    [
                        case,
                        "on" if ff else "off (paper)",
                        tables.num(s["rmse_path_mm"]),
                        tables.num(s["max_path_error_mm"]),
                        ", ".join(tables.num(v, 3) for v in s["rmse_cart_mm"]),
                        tables.num(max(s["rmse_joint_mrad"]), 3),
                        diff,
                        tables.num(s["final_s"]),
                        tables.status(r),
                    ]
                )
        header = [
            "case",
            "push feedforward",
            "path RMSE [mm]",
            "max path error [mm]",
            "Cartesian RMSE x, y, z [mm]",
            "largest joint RMSE [mrad]",
            "abs(RMSE − RMSE(FM)) [mm]",
            "final s",
            "status",
        ]
        md += [f"Realism profile `{profile}`:", "", tables.table(header, rows)]
    return md
