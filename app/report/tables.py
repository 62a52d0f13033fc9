"""Markdown tables of the report, generated from the runs' summaries (never typed in).

Every cell that shows a simulated number is formatted by :func:`num` from a ``summary``
(as ``guidesim run`` writes it to ``summary.json``) or from the report's extra measures.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from app.report import paper_values as paper
from app.report.execute import ExperimentResult

RMSE_LIMIT_MM = 1.0  # robustness: "accurate" means path RMSE <= 1 mm


def num(x: float | None, digits: int = 4) -> str:
    """A number with ``digits`` significant digits ("-" for None)."""
    if x is None:
        return "-"
    return f"{x:.{digits}g}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub-style markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def tracking_cells(summary: dict[str, Any]) -> list[str]:
    """Path RMSE [mm], max path error [mm], time to goal [s], final s: from a summary."""
    return [
        num(summary["rmse_path_mm"]),
        num(summary["max_path_error_mm"]),
        num(summary["reached_goal_s"]),
        num(summary["final_s"]),
    ]


TRACKING_HEADER = ["path RMSE [mm]", "max path error [mm]", "s = 1 at [s]", "final s"]


def status(res: ExperimentResult) -> str:
    """ "ok" or why the run does not count as accurate and stable."""
    if not res.ok:
        return f"**failed**: {res.error}"
    s = res.summary
    assert s is not None
    problems = []
    if s["reached_goal_s"] is None:
        problems.append(f"goal not reached (final s = {num(s['final_s'])})")
    if s["rmse_path_mm"] > RMSE_LIMIT_MM:
        problems.append(f"RMSE > {RMSE_LIMIT_MM:g} mm")
    return "**" + "; ".join(problems) + "**" if problems else "ok"


def table2(summary: dict[str, Any]) -> str:
    """Table 2 side by side: paper (real robot) vs this run, joints and Cartesian axes."""
    joint = summary["rmse_joint_mrad"]
    cart = summary["rmse_cart_mm"]
    rows = []
    for i in range(6):
        c = ["", "", ""] if i >= 3 else ["xyz"[i], num(paper.TABLE2_CART_RMSE_MM[i]), num(cart[i])]
        rows.append([str(i + 1), num(paper.TABLE2_JOINT_RMSE_MRAD[i]), num(joint[i]), *c])
    header = ["joint", "paper [mrad]", "ours [mrad]", "Cart. pos.", "paper [mm]", "ours [mm]"]
    return table(header, rows)


def helix_rows(results: dict[str, ExperimentResult]) -> str:
    """Per helix case: the tracking cells and the RMSE difference to FM."""
    fm = results["FM"].summary
    assert fm is not None
    rows = []
    for case, res in results.items():
        s = res.summary
        if s is None:
            rows.append([case, status(res), "", "", "", ""])
            continue
        diff = s["rmse_path_mm"] - fm["rmse_path_mm"]
        rows.append([case, *tracking_cells(s), num(diff) if case != "FM" else "-"])
    return table(["case", *TRACKING_HEADER, "RMSE − RMSE(FM) [mm]"], rows)


def table3(results: dict[str, ExperimentResult]) -> str:
    """Table 3 side by side: |RMSE difference| paper vs ours, and the 0.1 mm bound."""
    fm = results["FM"].summary
    assert fm is not None
    rows = []
    for other in ("FAM", "CVF"):
        s = results[other].summary
        label = f"FM vs {other}"
        ours = abs(s["rmse_path_mm"] - fm["rmse_path_mm"]) if s else None
        below = "-" if ours is None else ("yes" if ours < paper.ACCURACY_BOUND_MM else "no")
        rows.append([label, num(paper.TABLE3_DIFF_MM[label]), num(ours), below])
    header = ["cases compared", "paper [mm]", "ours [mm]", f"ours < {paper.ACCURACY_BOUND_MM:g} mm"]
    return table(header, rows)


def inner_table(results: dict[str, ExperimentResult]) -> str:
    """Tracking and chattering per inner loop on the same run."""
    rows = []
    for name, res in results.items():
        s = res.summary
        if s is None:
            rows.append([f"`{name}`", status(res), "", "", "", "", "", ""])
            continue
        e = res.extras
        rate = s["torque_rate_rms_nm_per_s"]
        worst = max(range(6), key=lambda j: rate[j])
        rows.append(
            [
                f"`{name}`",
                *tracking_cells(s),
                num(e["torque_rate_rms_norm_nm_per_s"]),
                f"{num(rate[worst])} (joint {worst + 1})",
                num(e["hf_torque_rms_norm_nm"]),
            ]
        )
    header = [
        "inner loop",
        *TRACKING_HEADER,
        "‖RMS dτ/dt‖ [N m/s]",
        "largest joint RMS dτ/dt [N m/s]",
        "‖τ RMS above 50 Hz‖ [N m]",
    ]
    return table(header, rows)


def admittance_table(results: dict[str, ExperimentResult]) -> str:
    """Completion, tracking, speed and the human's effort per admittance law."""
    rows = []
    for label, res in results.items():
        s = res.summary
        if s is None:
            rows.append([label, status(res), "", "", "", "", ""])
            continue
        e = res.extras
        rows.append(
            [
                label,
                num(s["reached_goal_s"]),
                num(s["rmse_path_mm"]),
                num(s["max_speed_mps"] * 1e3),
                num(e["human_ft_mean_abs_n"]),
                num(e["human_ft_impulse_ns"]),
                num(e["human_push_time_s"]),
            ]
        )
    header = [
        "admittance law",
        "s = 1 at [s]",
        "path RMSE [mm]",
        "peak speed [mm/s]",
        "mean abs(h·t) while pushing [N]",
        "impulse ∫ abs(h·t) dt to goal [N s]",
        "pushing time to goal [s]",
    ]
    return table(header, rows)


def sweep_table(
    setting: str,
    levels: Sequence[float],
    results: dict[tuple[str, float], ExperimentResult],
    inners: Sequence[str],
    false_push: bool = False,
) -> str:
    """Path RMSE, max error, time to goal and status per level and inner loop; with
    ``false_push`` also the share of idle ticks taken for a push (sensor noise above f_th)
    of the first inner loop."""
    rows = []
    for level in levels:
        row = [num(level)]
        for k, inner in enumerate(inners):
            res = results[(inner, level)]
            s = res.summary
            row += [
                num(s["rmse_path_mm"]) if s else "-",
                num(s["max_path_error_mm"]) if s else "-",
                num(s["reached_goal_s"]) if s else "-",
                status(res),
            ]
            if k == 0 and false_push:
                share = res.extras.get("false_human_mode_share")
                row.insert(1, num(100 * share, 3) if share is not None else "-")
        rows.append(row)
    header = [setting]
    if false_push:
        header.append(f"idle ticks seen as a push, `{inners[0]}` [%]")
    for inner in inners:
        header += [
            f"`{inner}` RMSE [mm]",
            f"`{inner}` max [mm]",
            f"`{inner}` s = 1 at [s]",
            f"`{inner}` status",
        ]
    return table(header, rows)


def realism_table(realism: dict[str, Any]) -> str:
    """The realism settings of a run (``summary["realism"]``)."""
    rows = []
    for key, value in realism.items():
        if isinstance(value, list):
            value = ", ".join(num(v, 6) for v in value)
        elif isinstance(value, float):
            value = num(value, 6)
        rows.append([f"`realism.{key}`", str(value)])
    return table(["setting", "value"], rows)
