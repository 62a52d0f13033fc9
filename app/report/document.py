"""The markdown of the report: sections, tables and figure references, from the runs."""

from __future__ import annotations

from typing import Any

from app.report import fig_helix, findings, profiles, switches, tables
from app.report import paper_values as paper
from app.report.execute import ExperimentResult
from app.report.experiments import CONSTANT_C, ROBUST_INNERS, Plan
from app.report.measures import HF_CUTOFF_HZ
from app.report.scenarios import QUICK_FACTOR


def pick(res: dict[str, ExperimentResult], exps: dict) -> dict:
    """Results of a group of the plan, under the group's labels."""
    return {k: res[e.key] for k, e in exps.items()}


def _intro(plan: Plan, n_runs: int, runs_wall_s: float, jobs: int) -> list[str]:
    if plan.quick:
        mode = (
            f"**QUICK mode** (`--quick`): every scenario is time- and length-scaled by "
            f"{QUICK_FACTOR:g} (the line ends half way to B, the helix has 1 turn instead of 2, "
            "all push times are halved) and the robustness sweeps have fewer levels. These "
            "numbers are *not* those of the full experiments."
        )
    else:
        mode = "Full mode: the built-in scenarios, unchanged."
    return [
        f"# guidesim report{' (quick)' if plan.quick else ''}",
        "",
        f"{mode} Seed {plan.seed}. {n_runs} closed-loop runs took {runs_wall_s:.0f} s wall "
        f"on {jobs} worker process(es). Every number below comes from these runs except the "
        f"paper's own values, marked *paper* ({paper.CITATION}).",
        "",
    ]


def _linear(res: ExperimentResult, figs: dict) -> list[str]:
    md = ["## 1. Linear test (paper Figure 6)", ""]
    if "fig6" in figs:
        md += [f"![Figure 6 equivalent: linear test]({figs['fig6'].name})", ""]
    s = res.summary
    if s is None:
        return [*md, f"The linear run failed: {res.error}", ""]
    rows = [
        [
            str(i + 1),
            f"{r['t0']:g}-{r['t1']:g}",
            paper.LINEAR_REGION_LABELS[i],
            tables.num(r["s_min"]),
            tables.num(r["s_max"]),
        ]
        for i, r in enumerate(s.get("regions", []))
    ]
    md += [tables.table(["region", "t [s]", "what happens", "s min", "s max"], rows)]
    if "s_change_in_z_pushes" in s:
        ch = ", ".join(tables.num(x) for x in s["s_change_in_z_pushes"])
        md += [f"Change of s during the three z pushes (region 4, should be ~0): {ch}.", ""]
    md += [
        "## 2. Table 2: tracking RMSE of the linear test",
        "",
        tables.table2(s),
        findings.table2_text(s),
        "",
    ]
    return md


def _helix(helix: dict[str, ExperimentResult], figs: dict) -> list[str]:
    md = ["## 3. Helix FM, FAM, CVF (paper Figure 7)", ""]
    if "fig7" in figs:
        md += [
            f"![Figure 7 equivalent: TNB forces, s, desired velocities]({figs['fig7'].name})",
            "",
        ]
    if "strip" in figs:
        md += [
            "The CVF run at six evenly spaced instants, rendered offscreen as `guidesim render "
            "helix-cvf --out cvf.mp4` renders its video: the path (light grey), r_d (yellow), "
            "the TNB frame (t red, n green, b blue) and the push (orange); the caption gives "
            "t, s, the mode and the forces.",
            "",
            f"![Helix CVF, six frames]({figs['strip'].name})",
            "",
        ]
    elif "strip_error" in figs:
        md += [f"(No frame strip: {figs['strip_error']})", ""]
    md += [tables.helix_rows(helix), "## 4. Path error on the helix (Figures 8, 9, Table 3)", ""]
    if "fig8" in figs:
        mags = ", ".join(f"{k} × {v:g}" for k, v in figs["magnification"].items())
        md += [
            f"Figure 8: reference (black dashed), recorded (red), error connectors every "
            f"{fig_helix.CONNECT_EVERY} samples (green). Top row true scale, as in the paper; "
            f"the errors are micrometres, so the bottom row draws the connectors and the "
            f"recorded curve with the error magnified: {mags}.",
            "",
            f"![Figure 8 equivalent: helix with error connectors]({figs['fig8'].name})",
            "",
            f"![Figure 9 equivalent: per-sample distance and RMSE]({figs['fig9'].name})",
            "",
        ]
    md += [tables.table3(helix), findings.table3_text(helix), ""]
    return md


def _inner(inner: dict[str, ExperimentResult], figs: dict) -> list[str]:
    z = figs["inner_zoom"]
    return [
        "## 5. Inner-loop comparison on the same helix CVF run",
        "",
        "Same scenario, seed and realism; only `--inner` changes. Chattering: the RMS of the "
        "torque's time derivative (norm over the six joints, and the largest joint), and the "
        f"RMS of each joint torque's content above {HF_CUTOFF_HZ:g} Hz from its FFT (Parseval; "
        "norm over the joints).",
        "",
        tables.inner_table(inner),
        findings.inner_text(inner),
        f"![Joint torques per inner loop, zoom {z[0]:.2f}-{z[1]:.2f} s]({figs['torques'].name})",
        "",
        f"![Torque amplitude spectra]({figs['spectra'].name})",
        "",
    ]


def _admittance(adm: dict[str, ExperimentResult], figs: dict) -> list[str]:
    return [
        "## 6. Admittance laws (the authors' earlier study)",
        "",
        "Scenario `admittance-fam` (force-applied motion, f_v = 0; `app/report/"
        "admittance-fam.json`): a light 12 N push, a strong 75 N push, then 40 N until the "
        "goal, the same for every law. Constant damping: the registered law "
        f"`constant-damping` with `constant_damping.c` = {CONSTANT_C:g} N s/m. Fixed mass: "
        "the law `fixed-mass`, the damping of eq. (18) with the virtual mass held at "
        "m = (m/c)·c_max = 20 kg. Fixed m/c: the paper's law `paper` (each is "
        "`guidesim run --admittance NAME`). The human's effort counts the scripted force along "
        "the path tangent, up to the goal.",
        "",
        tables.admittance_table(adm),
        findings.admittance_text(adm),
        "",
        f"![Admittance laws: s, v, c]({figs['admittance'].name})",
        "",
    ]


def _robustness(plan: Plan, res: dict[str, ExperimentResult], figs: dict) -> list[str]:
    mass = {k: res[e.key] for k, e in plan.mass.items()}
    noise = {k: res[e.key] for k, e in plan.noise.items()}
    return [
        "## 7. Robustness",
        "",
        "Helix CVF; one setting swept, the others at their defaults (mass_error 0.05, "
        "ft_noise_n 0.1 N). A run fails if the plant diverged (PlantDivergedError), the goal "
        f"was not reached, or the path RMSE exceeds {tables.RMSE_LIMIT_MM:g} mm.",
        "",
        "Nominal-model mismatch (link mass and inertia error):",
        "",
        tables.sweep_table("realism.mass_error", plan.mass_levels, mass, ROBUST_INNERS),
        findings.sweep_text("mass_error", plan.mass_levels, mass, ROBUST_INNERS),
        "",
        "F/T sensor noise (rms per axis):",
        "",
        tables.sweep_table(
            "realism.ft_noise_n [N]", plan.noise_levels, noise, ROBUST_INNERS, false_push=True
        ),
        findings.sweep_text("ft_noise_n", plan.noise_levels, noise, ROBUST_INNERS),
        findings.false_push_text(plan.noise_levels, noise, ROBUST_INNERS[0]),
        "",
        f"![Robustness sweeps]({figs['robustness'].name})",
        "",
    ]


def _runs(plan: Plan, res: dict[str, ExperimentResult], refs: dict[str, str]) -> list[str]:
    rows = []
    for key, r in sorted(res.items()):
        if r.exp.admittance == "paper":
            cmd = f"`{r.exp.command(refs[key])}`"
        else:
            cmd = "fixed-mass admittance: not available in `guidesim run`"
        wall = tables.num(r.summary["wall_s"], 3) if r.summary else "-"
        rows.append([f"`{key}`", wall, tables.status(r), cmd])
    base = next(r for r in res.values() if r.summary is not None).summary
    assert base is not None
    return [
        "## Realism settings",
        "",
        "Of the default runs (the robustness sweeps change one of them, named in their key):",
        "",
        tables.realism_table(base["realism"]),
        "## Runs",
        "",
        "Each run's `summary.json` is in `runs/KEY/` (what the command beside it writes, up to "
        "the wall-clock fields; `extras.json` holds the report's extra measures). Quick and "
        "report-only scenarios are in `scenarios/`: run the commands from the report "
        "directory.",
        "",
        tables.table(["run", "sim wall [s]", "status", "reproduce"], rows),
    ]


def markdown(
    plan: Plan,
    res: dict[str, ExperimentResult],
    figs: dict[str, Any],
    refs: dict[str, str],
    runs_wall_s: float,
    jobs: int,
) -> str:
    md = _intro(plan, len(res), runs_wall_s, jobs)
    md += _linear(res[plan.linear.key], figs)
    md += _helix(pick(res, plan.helix), figs)
    md += _inner(pick(res, plan.inner), figs)
    md += _admittance(pick(res, plan.admittance), figs)
    md += _robustness(plan, res, figs)
    md += switches.threshold_section(plan, res)
    md += switches.shake_section(plan, res)
    md += switches.law_section(plan, res)
    md += profiles.profile_section(plan, res)
    md += profiles.inner_hardware_section(plan, res, pick(res, plan.inner))
    md += _runs(plan, res, refs)
    return "\n".join(md) + "\n"
