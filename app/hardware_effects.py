"""Which hardware effect makes the helix modes differ: each one switched off in turn.

    python -m app.hardware_effects                 # every case, helix FM, FAM and CVF
    python -m app.hardware_effects --jobs 2        # two runs at a time
    python -m app.hardware_effects --case "elasticity off" --case "hardware (all on)"
    python -m app.hardware_effects --table2-stiffness 5 4700 6000 8000 11000

Every case is the ``hardware`` profile with the ``--set realism.*`` overrides listed in
:data:`CASES` (exactly what ``guidesim run helix-fam --realism hardware --set ...`` runs). For
each it prints the path RMSE of helix-fm, helix-fam and helix-cvf (true TCP, as the summary
reports; and from the encoders and the nominal kinematics, as the paper measured), and
|FM − FAM|, |FM − CVF| with their ratio to the paper's Table 3 (0.021 mm and 0.038 mm). A
diagnostic only: nothing here is fitted (the profile's calibration is
``python -m app.calibrate_hardware``).

``--table2-stiffness J K...`` asks the calibration's question instead: how well the linear
test fits Table 2 with joint J's gear stiffness at each K [N m/rad] (the kinematic error's
scale refitted each time, as ``--fit`` does; the worst |log(ours/paper)| over the nine values).
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from typing import Any

from app.calibrate_hardware import PAPER_FM_CVF_MM, PAPER_FM_FAM_MM
from app.realism_profiles import HARDWARE
from app.runner import make_config, run_scenario
from app.scenario import load_scenario

_Z6 = ",".join(["0"] * 6)


def _stiffer(joint: int, factor: float = 10.0) -> str:
    """The profile's gear stiffnesses with joint ``joint`` (1-6) ``factor`` times stiffer."""
    k = list(HARDWARE.joint_stiffness_nm_rad)
    k[joint - 1] *= factor
    return ",".join(f"{x:g}" for x in k)


# label -> realism overrides on top of the hardware profile (applied in this order: the dead
# band needs elastic joints, so it goes off before the stiffness does)
CASES: dict[str, dict[str, str]] = {
    "hardware (all on)": {},
    "latency off": {"realism.latency_ticks_act": "0"},
    "elasticity off": {
        "realism.backlash_rad": _Z6,
        "realism.joint_stiffness_nm_rad": _Z6,
        "realism.joint_damping_nms_rad": _Z6,
    },
    "dead band off": {"realism.backlash_rad": _Z6},
    "ripple off": {"realism.torque_ripple": "0"},
    "kinematic error off": {
        "realism.link_length_error_m": _Z6,
        "realism.joint_offset_error_rad": _Z6,
    },
    "tool mass/CoM error off": {
        "realism.tool_mass_error_kg": "0",
        "realism.tool_com_error_m": "0,0,0",
    },
    "friction scale 1": {"realism.friction_scale": ",".join(["1"] * 6)},
    "joint 3 gear 10x stiffer": {"realism.joint_stiffness_nm_rad": _stiffer(3)},
    "joint 5 gear 10x stiffer": {"realism.joint_stiffness_nm_rad": _stiffer(5)},
}
HELIX = ("helix-fm", "helix-fam", "helix-cvf")


def hardware_summary(name: str, overrides: dict[str, str]) -> dict[str, Any]:
    """summary.json of scenario ``name`` under ``hardware`` with ``--set`` ``overrides``."""
    sc = load_scenario(name)
    return run_scenario(sc, make_config(sc, profile_name="hardware", overrides=overrides)).summary


def run_case(label: str, name: str) -> tuple[float, float, float]:
    """(true path RMSE [mm], path RMSE from the encoders [mm], final s) of one run."""
    s = hardware_summary(name, CASES[label])
    return s["rmse_path_mm"], s["measured"]["rmse_path_mm"], s["final_s"]


def table(results: dict[str, dict[str, tuple[float, float, float]]]) -> str:
    """Markdown table of the path RMSEs and the Table 3 differences per case."""
    lines = [
        "| case | FM | FAM | CVF | \\|FM − FAM\\| (× paper) | \\|FM − CVF\\| (× paper) "
        "| from the encoders: \\|FM − FAM\\|, \\|FM − CVF\\| |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, r in results.items():
        (fm, efm, _), (fam, efam, _), (cvf, ecvf, _) = (r[n] for n in HELIX)
        dfam, dcvf = abs(fm - fam), abs(fm - cvf)
        lines.append(
            f"| {label} | {fm:.3f} | {fam:.3f} | {cvf:.3f} "
            f"| {dfam:.4f} ({dfam / PAPER_FM_FAM_MM:.2f}×) "
            f"| {dcvf:.4f} ({dcvf / PAPER_FM_CVF_MM:.2f}×) "
            f"| {abs(efm - efam):.4f}, {abs(efm - ecvf):.4f} |"
        )
    return "\n".join(lines)


def table2_stiffness(joint: int, values: list[float]) -> str:
    """Table 2 ratios of the linear test for each gear stiffness of ``joint`` (1-6)."""
    import numpy as np

    from app import calibrate_hardware as ch

    lines = [f"linear test, joint {joint}'s gear stiffness against Table 2 (ours / paper):"]
    for value in values:
        k = list(HARDWARE.joint_stiffness_nm_rad)
        k[joint - 1] = value
        realism = replace(HARDWARE, joint_stiffness_nm_rad=tuple(k))
        summ = ch._run("linear", realism)
        fitted = ch.fit_kinematic_scale(realism, summ, log=lambda *a: None)
        tcp = ch._true_tcp(fitted, summ["_q_link"])
        cart = np.sqrt(np.mean((tcp - summ["_r_d"]) ** 2, axis=0)) * 1e3
        jr = np.array(summ["rmse_joint_mrad"]) / np.array(ch.PAPER_JOINT_MRAD)
        cr = cart / np.array(ch.PAPER_CART_MM)
        worst = float(np.exp(np.max(np.abs(np.log(np.r_[jr, cr])))))
        lines.append(
            f"  k = {value:8.0f} N m/rad: joints {np.round(jr, 2).tolist()}, "
            f"x y z {np.round(cr, 2).tolist()}, accuracy "
            f"{ch.workspace_accuracy_mm(fitted):.2f} mm, worst {worst:.2f}x"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m app.hardware_effects", description=__doc__)
    p.add_argument("--case", action="append", choices=list(CASES), help="run only these cases")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument(
        "--table2-stiffness",
        nargs="+",
        type=float,
        metavar=("JOINT", "K"),
        help="linear test against Table 2 with joint JOINT's gear stiffness at each K",
    )
    args = p.parse_args(argv)
    if args.table2_stiffness:
        joint, *values = args.table2_stiffness
        if int(joint) != joint or not 1 <= joint <= 6 or not values:
            p.error("--table2-stiffness: a joint 1-6, then one or more stiffnesses")
        print(table2_stiffness(int(joint), values))
        return 0
    labels = args.case or list(CASES)
    jobs = [(label, name) for label in labels for name in HELIX]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        out = list(pool.map(run_case, *zip(*jobs, strict=True)))
    results: dict[str, dict[str, tuple[float, float, float]]] = {}
    for (label, name), r in zip(jobs, out, strict=True):
        results.setdefault(label, {})[name] = r
    print(
        "helix path RMSE [mm] under --realism hardware, one effect changed per row "
        "(true TCP, as the summary reports; paper's Table 3: |FM - FAM| "
        f"{PAPER_FM_FAM_MM}, |FM - CVF| {PAPER_FM_CVF_MM} mm, measured from the encoders)"
    )
    print(table(results))
    short = [f"{label} {n} {r[n][2]:.3f}" for label, r in results.items() for n in HELIX]
    low = [x for x in short if float(x.rsplit(" ", 1)[1]) < 0.999]
    print("final s below 1: " + (", ".join(low) if low else "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
