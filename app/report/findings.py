"""Sentences of the report computed from the runs (which way each comparison falls)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from app.report import paper_values as paper
from app.report.execute import ExperimentResult
from app.report.tables import num, status


def _ratio_text(ours: Sequence[float], theirs: Sequence[float]) -> str:
    r = np.asarray(ours) / np.asarray(theirs)
    return f"{num(float(np.min(r)), 2)}× to {num(float(np.max(r)), 2)}× the paper's"


def table2_text(summary: dict) -> str:
    return (
        "Our joint RMSEs are "
        f"{_ratio_text(summary['rmse_joint_mrad'], paper.TABLE2_JOINT_RMSE_MRAD)} values, "
        "our Cartesian RMSEs "
        f"{_ratio_text(summary['rmse_cart_mm'], paper.TABLE2_CART_RMSE_MM)}. " + _size_note(summary)
    )


def _size_note(summary: dict) -> str:
    ours = [*summary["rmse_joint_mrad"], *summary["rmse_cart_mm"]]
    theirs = [*paper.TABLE2_JOINT_RMSE_MRAD, *paper.TABLE2_CART_RMSE_MM]
    if all(o < t for o, t in zip(ours, theirs, strict=True)):
        return (
            "All of ours are smaller: the simulated arm has no joint elasticity, backlash or "
            "gear friction ripple beyond the realism settings below, so only the pattern "
            "compares, not the size."
        )
    return "Not all of ours are smaller than the real robot's; see the realism settings below."


def table3_text(helix: dict[str, ExperimentResult]) -> str:
    fm = helix["FM"].summary
    parts = []
    for other in ("FAM", "CVF"):
        s = helix[other].summary
        if fm is None or s is None:
            parts.append(f"FM vs {other}: a run failed ({status(helix[other])})")
            continue
        d = abs(s["rmse_path_mm"] - fm["rmse_path_mm"])
        verdict = "below" if d < paper.ACCURACY_BOUND_MM else "**above**"
        parts.append(
            f"FM vs {other}: {num(d)} mm (paper {num(paper.TABLE3_DIFF_MM['FM vs ' + other])} "
            f"mm), {verdict} the {paper.ACCURACY_BOUND_MM:g} mm bound"
        )
    return "; ".join(parts) + "."


def inner_text(results: dict[str, ExperimentResult]) -> str:
    ok = {k: r for k, r in results.items() if r.ok}
    if "smc" not in ok or len(ok) < 2:
        return "Not enough successful runs to compare."
    rmse = {k: r.summary["rmse_path_mm"] for k, r in ok.items()}  # type: ignore[index]
    rate = {k: r.extras["torque_rate_rms_norm_nm_per_s"] for k, r in ok.items()}
    hf = {k: r.extras["hf_torque_rms_norm_nm"] for k, r in ok.items()}
    by_rmse = sorted(rmse, key=rmse.get)  # type: ignore[arg-type]
    by_hf = sorted(hf, key=hf.get)  # type: ignore[arg-type]
    by_rate = sorted(rate, key=rate.get)  # type: ignore[arg-type]
    best = by_rmse[0]
    lines = [
        "- Path RMSE ranking (best first): "
        f"{', '.join(f'`{k}` {num(rmse[k])} mm' for k in by_rmse)}.",
        f"- Chattering ranking by torque power above 50 Hz (least first): "
        f"{', '.join(f'`{k}` {num(hf[k])} N m' for k in by_hf)}.",
        f"- Torque-rate ranking (least first): "
        f"{', '.join(f'`{k}` {num(rate[k])} N m/s' for k in by_rate)}.",
    ]
    smc_r, smc_hf = by_rmse.index("smc") + 1, by_hf.index("smc") + 1
    if best == "smc" and smc_hf <= 2:
        verdict = "reproduced: the modified SMC tracks best and is among the two least chattering."
    else:
        verdict = (
            f"not reproduced as stated: the modified SMC ranks {smc_r} of {len(ok)} in path "
            f"RMSE and {smc_hf} of {len(ok)} in high-frequency torque."
        )
        if best != "smc":
            verdict += (
                f" `{best}` tracks {num(rmse['smc'] / rmse[best], 2)}× better than `smc` at "
                f"{num(rate[best] / rate['smc'], 2)}× its torque rate and "
                f"{num(hf[best] / hf['smc'], 2)}× its high-frequency torque."
            )
    lines.append(
        f"- The paper's claim (modified SMC tracks best with little chattering) is {verdict}"
    )
    failed = [k for k, r in results.items() if not r.ok]
    if failed:
        lines.append(f"- Failed runs: {', '.join(f'`{k}` ({results[k].error})' for k in failed)}.")
    return "\n".join(lines) + "\n"


def admittance_text(results: dict[str, ExperimentResult]) -> str:
    labels = list(results)
    const, fixed_m, paper_law = (results[k] for k in labels)
    if not all(r.ok for r in (const, fixed_m, paper_law)):
        return "A run failed; see the table."
    sc, sp, sm = const.summary, paper_law.summary, fixed_m.summary
    assert sc is not None and sp is not None and sm is not None

    def t_goal(s: dict) -> str:
        return f"{num(s['reached_goal_s'])} s" if s["reached_goal_s"] is not None else "never"

    ic, ip, im = (r.extras["human_ft_impulse_ns"] for r in (const, paper_law, fixed_m))
    gp, gm = sp["reached_goal_s"], sm["reached_goal_s"]
    close = gp is not None and gm is not None and abs(gm - gp) < 0.02 * gp
    close = close and abs(im - ip) < 0.02 * ip
    effect = "changes completion and effort by less than 2 %" if close else "matters"
    adm = sp["params"]["admittance"]
    ratio = adm["c_max"] / adm["c_min"]

    def rise(r: ExperimentResult) -> str:
        x = r.extras.get("strong_push_rise_s")
        return "-" if x is None else f"{num(1e3 * x, 3)} ms"

    return (
        f"With the same pushes, the paper's law reaches the goal at {t_goal(sp)} against "
        f"{t_goal(sc)} with constant damping, after a tangential impulse of {num(ip)} N s "
        f"instead of {num(ic)} N s ({num(100 * ip / ic, 3)} %). Keeping the mass fixed instead "
        f"of m/c {effect}: goal at {t_goal(sm)}, impulse "
        f"{num(im)} N s, peak speed {num(sm['max_speed_mps'] * 1e3)} vs "
        f"{num(sp['max_speed_mps'] * 1e3)} mm/s; 10-90 % rise of the speed at the strong push "
        f"{rise(fixed_m)} vs {rise(paper_law)} (constant damping {rise(const)}). With the mass "
        f"fixed the time constant grows {num(ratio, 3)}× (c_max/c_min) at the lowest damping. "
        f"Path RMSE: {num(sc['rmse_path_mm'])} / {num(sm['rmse_path_mm'])} / "
        f"{num(sp['rmse_path_mm'])} mm (constant / fixed mass / paper)."
    )


def sweep_text(
    setting: str,
    levels: Sequence[float],
    results: dict[tuple[str, float], ExperimentResult],
    inners: Sequence[str],
) -> str:
    parts = []
    for inner in inners:
        bad = [lv for lv in levels if status(results[(inner, lv)]) != "ok"]
        if not bad:
            rm = [results[(inner, lv)].summary["rmse_path_mm"] for lv in levels]  # type: ignore[index]
            parts.append(
                f"`{inner}` stays accurate at every level (RMSE {num(min(rm))} to "
                f"{num(max(rm))} mm)"
            )
        else:
            parts.append(
                f"`{inner}` first fails at {setting} = {num(bad[0])} "
                f"({status(results[(inner, bad[0])]).strip('*')})"
            )
    return "; ".join(parts) + "."


def false_push_text(
    levels: Sequence[float], results: dict[tuple[str, float], ExperimentResult], inner: str
) -> str:
    """Explain goal misses by sensor noise crossing the mode-select threshold f_th."""
    hits = [
        (lv, results[(inner, lv)])
        for lv in levels
        if results[(inner, lv)].ok and results[(inner, lv)].extras["false_human_mode_share"] > 0
    ]
    if not hits:
        return "Sensor noise never crossed the mode-select threshold while nobody pushed."
    lv, r = max(hits, key=lambda h: h[0])
    f_th = r.summary["params"]["admittance"]["f_th"]  # type: ignore[index]
    share = 100 * r.extras["false_human_mode_share"]
    s = r.summary
    assert s is not None
    why = ", which is why the goal is not reached" if s["reached_goal_s"] is None else ""
    return (
        f"At {num(lv)} N rms the conditioned force exceeds f_th = {num(f_th)} N in "
        f"{num(share, 3)} % of the ticks in which nobody pushes: the mode select (14) takes the "
        f"noise for a push and follows its tangential component instead of the virtual "
        f"force{why}. The path RMSE of that run is {num(s['rmse_path_mm'])} mm."
    )
