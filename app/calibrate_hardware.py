"""Calibrate and check the ``hardware`` realism profile against the paper's Tables 2 and 3.

    python -m app.calibrate_hardware            # check: linear + helix under hardware, tables
    python -m app.calibrate_hardware --fit      # fit the open parameters first, then check

Order (the honest one): the open parameters are fitted on the linear test only (Table 2);
the helix (Table 3) is then run with them as a check, never fitted.

The open parameters (public data does not give them for the RA605, see
app/realism_profiles.py for the sources of all the others):

1. ``friction_scale`` (6): each joint's plant friction (viscous and Coulomb, motor side)
   relative to the MJCF's estimate; the controller's F0 keeps the MJCF's values, so the extra
   friction is unmodelled. Fitted per joint to Table 2's joint column by a damped fixed-point
   iteration s_i ← s_i (paper_i / ours_i)^0.8, kept within [0.5, 8] (identified 6-axis arms
   of this size have Coulomb friction of 0.5–9 N·m per joint, i.e. up to ~6× the MJCF's).
2. the size of the kinematic calibration error: the profile's pattern of link-length and
   joint-offset errors, scaled so the arm's mean absolute TCP error over its workspace stays
   in the public 0.5–1 mm of uncalibrated arms; the scale is chosen to fit Table 2's Cartesian
   column. The controller never sees the true TCP, so the scale does not change the closed
   loop: the true TCP of another scale is recomputed from the logged link-side angles.

Errors are compared as the summary reports them (link-side joint angles, true TCP); the errors
from the encoders and the nominal kinematics (how the paper measured) are printed beside them.
Exit code 0 when every Table 2 value and both Table 3 differences are within 0.5×–2×.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from typing import Any

import mujoco
import numpy as np

from app.realism import Realism
from app.realism_profiles import HARDWARE
from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import load_scenario

PAPER_JOINT_MRAD = (0.4102, 0.4793, 2.9438, 0.7535, 4.5410, 2.0088)  # Table 2
PAPER_CART_MM = (0.3458, 0.4253, 1.4255)  # Table 2
PAPER_FM_FAM_MM = 0.021  # Table 3
PAPER_FM_CVF_MM = 0.038  # Table 3
BAND = (0.5, 2.0)
ACCURACY_MM = (0.5, 1.0)  # mean absolute error of uncalibrated arms (public range)
FRICTION_RANGE = (0.5, 8.0)
# Harmonic Drive CSF catalogue, sizes 14-20 (what fits a 5 kg arm's wrist): K1 of CSF-14 to
# K3 of CSF-20 [N m/rad]
WRIST_STIFFNESS_RANGE = (0.29e4, 2.3e4)
# Wrist gears whose stiffness the fit leaves alone: joint 5's 6.0e3 N m/rad was chosen from the
# scan `python -m app.hardware_effects --table2-stiffness 5 4700 6000 8000 11000` (worst Table 2
# ratio 2.00, 1.73, 1.91, 2.12x). The ratio rule below would move it to ~3.6e3, where the y
# error leaves the band (2.4x).
HAND_SET_STIFFNESS_JOINTS = (5,)


OVERRIDES: dict[str, str] = {}  # controller --set overrides of every run (main's --set)


def _run(name: str, realism: Realism, overrides: dict[str, str] | None = None) -> dict[str, Any]:
    sc = load_scenario(name)
    cfg = make_config(sc, realism=realism, overrides=overrides or OVERRIDES)
    result = run_scenario(sc, cfg)
    s = result.summary
    s["_q_link"] = result.rows[:, INDEX["q1"] : INDEX["q6"] + 1].copy()
    s["_r_d"] = result.rows[:, INDEX["xd"] : INDEX["zd"] + 1].copy()
    return s


def scaled_kinematics(realism: Realism, c: float) -> Realism:
    """The realism with its kinematic calibration errors multiplied by c."""
    return replace(
        realism,
        link_length_error_m=tuple(c * x for x in realism.link_length_error_m),
        joint_offset_error_rad=tuple(c * x for x in realism.joint_offset_error_rad),
    )


def _true_tcp(realism: Realism, q_link: np.ndarray) -> np.ndarray:
    """(N, 3) TCP of the plant with ``realism``'s kinematic errors at link angles q_link."""
    from app.plant_hardware import build_hardware_model
    from assets import SCENE_XML, TCP_SITE

    rigid = replace(realism, joint_stiffness_nm_rad=(0.0,) * 6, backlash_rad=(0.0,) * 6)
    m = build_hardware_model(str(SCENE_XML), rigid)
    d = mujoco.MjData(m)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, TCP_SITE)
    out = np.empty((len(q_link), 3))
    for i, q in enumerate(q_link):
        d.qpos[:6] = q
        mujoco.mj_kinematics(m, d)
        out[i] = d.site_xpos[site]
    return out


def workspace_accuracy_mm(realism: Realism, n: int = 300, seed: int = 1) -> float:
    """Mean |true TCP − nominal FK| [mm] over n random poses (TCP ≥ 0.1 m above the floor)."""
    from app.simulation import build_nominal_model

    nominal = build_nominal_model(Realism(mass_error=0.0))
    rng = np.random.default_rng(seed)
    from assets import SCENE_XML

    lo_hi = mujoco.MjModel.from_xml_path(str(SCENE_XML)).jnt_range[:6]
    qs: list[np.ndarray] = []
    while len(qs) < n:
        q = rng.uniform(0.8 * lo_hi[:, 0], 0.8 * lo_hi[:, 1])
        if nominal.tcp_pose(q)[0][2] >= 0.1:
            qs.append(q)
    q_arr = np.array(qs)
    true = _true_tcp(realism, q_arr)
    nom = np.array([nominal.tcp_pose(q)[0] for q in q_arr])
    return float(np.mean(np.linalg.norm(true - nom, axis=1)) * 1e3)


def _ratio_table(label: str, ours: list[float], paper: tuple[float, ...], unit: str) -> str:
    lines = [f"{label:<10} {'ours':>9} {'paper':>9} {'ratio':>7}  [{unit}]"]
    for i, (o, p) in enumerate(zip(ours, paper, strict=True)):
        ok = BAND[0] <= o / p <= BAND[1]
        lines.append(f"  {i + 1:<8} {o:9.4f} {p:9.4f} {o / p:7.2f}  {'ok' if ok else 'OUT'}")
    return "\n".join(lines)


def _within(values: list[float], paper: tuple[float, ...]) -> bool:
    return all(BAND[0] <= o / p <= BAND[1] for o, p in zip(values, paper, strict=True))


def fit_friction(realism: Realism, iterations: int, log=print) -> Realism:  # type: ignore[no-untyped-def]
    """Per-joint friction_scale fitted to Table 2's joint column (linear test only).

    A wrist joint (4-6) whose friction has reached a bound while its error is still off by
    more than 1.67× gets its gear stiffness changed instead (link-side error ~ 1/k), within the
    catalogue range of the gears that fit a wrist of this size (WRIST_STIFFNESS_RANGE), unless
    its stiffness was set from a scan (HAND_SET_STIFFNESS_JOINTS)."""
    s = np.array(realism.friction_scale, dtype=float)
    k = np.array(realism.joint_stiffness_nm_rad, dtype=float)
    for it in range(iterations):
        trial = replace(realism, friction_scale=tuple(s), joint_stiffness_nm_rad=tuple(k))
        summ = _run("linear", trial)
        ratio = np.array(summ["rmse_joint_mrad"]) / np.array(PAPER_JOINT_MRAD)
        log(f"fit {it + 1}/{iterations}: friction_scale {np.round(s, 2).tolist()}")
        log(f"   wrist stiffness {k[3:].tolist()} N m/rad")
        log(f"   joint RMSE / paper {np.round(ratio, 2).tolist()}")
        if np.all(np.abs(np.log(ratio)) < np.log(1.25)) or it == iterations - 1:
            break
        new_s = np.clip(s * ratio**-0.8, *FRICTION_RANGE)
        for j in range(3, 6):
            stuck = new_s[j] in FRICTION_RANGE and abs(np.log(ratio[j])) > np.log(1.67)
            if stuck and k[j] > 0 and j + 1 not in HAND_SET_STIFFNESS_JOINTS:
                k[j] = float(np.clip(k[j] * ratio[j], *WRIST_STIFFNESS_RANGE))
        s = new_s
    return replace(
        realism,
        friction_scale=tuple(float(round(x, 2)) for x in s),
        joint_stiffness_nm_rad=tuple(float(round(x, -1)) for x in k),
    )


def fit_kinematic_scale(realism: Realism, summ: dict[str, Any], log=print) -> Realism:  # type: ignore[no-untyped-def]
    """Scale of the kinematic errors within the public accuracy range, fitted to Table 2's
    Cartesian column from the logged link angles (the loop does not see the true TCP)."""
    acc1 = workspace_accuracy_mm(realism)
    lo, hi = ACCURACY_MM[0] / acc1, ACCURACY_MM[1] / acc1
    best, best_cost = 1.0, np.inf
    for c in np.linspace(lo, hi, 11):
        tcp = _true_tcp(scaled_kinematics(realism, float(c)), summ["_q_link"])
        cart = np.sqrt(np.mean((tcp - summ["_r_d"]) ** 2, axis=0)) * 1e3
        cost = float(np.max(np.abs(np.log(cart / np.array(PAPER_CART_MM)))))
        log(f"kinematic scale {c:.3f} (accuracy {c * acc1:.2f} mm): cart {np.round(cart, 3)}")
        if cost < best_cost:
            best, best_cost = float(c), cost
    out = scaled_kinematics(realism, best)
    return replace(
        out,
        link_length_error_m=tuple(round(x, 6) for x in out.link_length_error_m),
        joint_offset_error_rad=tuple(round(x, 6) for x in out.joint_offset_error_rad),
    )


def check(
    realism: Realism, jobs: int = 2, overrides: dict[str, str] | None = None
) -> tuple[str, bool, bool]:
    """Run linear and the three helix tests under ``realism``; the tables against the paper,
    whether Table 2 and whether Table 3 are within 0.5x-2x."""
    names = ("linear", "helix-fm", "helix-fam", "helix-cvf")
    ov = overrides or OVERRIDES
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        res = dict(zip(names, pool.map(_run, names, [realism] * 4, [ov] * 4), strict=True))
    lin = res["linear"]
    fm, fam, cvf = (res[n]["rmse_path_mm"] for n in ("helix-fm", "helix-fam", "helix-cvf"))
    d_fam, d_cvf = abs(fm - fam), abs(fm - cvf)
    m = {n: res[n].get("measured", {}) for n in names}
    lines = [
        f"hardware profile check (realism.profile={realism.profile}, controller overrides "
        f"{ov or 'none'}); the linear test was used to calibrate, the helix is a check",
        f"kinematic calibration error: mean absolute TCP error {workspace_accuracy_mm(realism):.2f}"
        " mm over the workspace (public range for uncalibrated arms 0.5-1 mm)",
        "",
        "Table 2, linear test: true (link-side angles, true TCP), as the summary reports",
        _ratio_table("joint", lin["rmse_joint_mrad"], PAPER_JOINT_MRAD, "mrad"),
        _ratio_table("cart", lin["rmse_cart_mm"], PAPER_CART_MM, "mm"),
    ]
    if m["linear"]:
        ml = m["linear"]
        lines += [
            "Table 2 from the encoders and the nominal kinematics (as the paper measured):",
            _ratio_table("joint", ml["rmse_joint_mrad"], PAPER_JOINT_MRAD, "mrad"),
            _ratio_table("cart", ml["rmse_cart_mm"], PAPER_CART_MM, "mm"),
        ]
    ok3 = [BAND[0] <= d / p <= BAND[1] for d, p in ((d_fam, 0.021), (d_cvf, 0.038))]
    lines += [
        "",
        f"Table 3, helix path RMSE [mm]: FM {fm:.4f}, FAM {fam:.4f}, CVF {cvf:.4f}",
        f"  |FM - FAM| {d_fam:.4f} (paper {PAPER_FM_FAM_MM}, ratio {d_fam / PAPER_FM_FAM_MM:.2f})"
        f"  {'ok' if ok3[0] else 'OUT'}",
        f"  |FM - CVF| {d_cvf:.4f} (paper {PAPER_FM_CVF_MM}, ratio {d_cvf / PAPER_FM_CVF_MM:.2f})"
        f"  {'ok' if ok3[1] else 'OUT'}",
    ]
    if all(m.values()):
        mf, ma, mc = (m[n]["rmse_path_mm"] for n in ("helix-fm", "helix-fam", "helix-cvf"))
        lines.append(
            f"  from the encoders: FM {mf:.4f}, FAM {ma:.4f}, CVF {mc:.4f}; "
            f"|FM - FAM| {abs(mf - ma):.4f}, |FM - CVF| {abs(mf - mc):.4f}"
        )
    finals = ", ".join(f"{n} {res[n]['final_s']:.3f}" for n in names)
    lines.append(f"final s: {finals}")
    ok2 = _within(lin["rmse_joint_mrad"], PAPER_JOINT_MRAD) and _within(
        lin["rmse_cart_mm"], PAPER_CART_MM
    )
    return "\n".join(lines), ok2, all(ok3)


def write_profile(values: dict[str, Any]) -> None:
    """Replace the ``key=(...),`` lines of HARDWARE in app/realism_profiles.py."""
    import re
    from pathlib import Path

    import app.realism_profiles as rp

    path = Path(rp.__file__)
    text = path.read_text(encoding="utf-8")
    start = text.index("HARDWARE = replace(")
    head, body = text[:start], text[start:]
    for key, value in values.items():
        body, n = re.subn(rf"(?m)^    {key}=\(.*?\),$", f"    {key}={tuple(value)},", body, count=1)
        if n != 1:
            raise SystemExit(f"cannot find {key}= in HARDWARE of {path}")
    path.write_text(head + body, encoding="utf-8")
    print(f"wrote {', '.join(values)} into {path}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m app.calibrate_hardware", description=__doc__)
    p.add_argument("--fit", action="store_true", help="fit the open parameters first")
    p.add_argument("--iterations", type=int, default=5, help="friction fit iterations")
    p.add_argument(
        "--write",
        action="store_true",
        help="with --fit: write the fitted values into HARDWARE in app/realism_profiles.py",
    )
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="controller override for every run, e.g. smc.push_feedforward=false",
    )
    args = p.parse_args(argv)
    from app.settings import parse_set_args

    OVERRIDES.update(parse_set_args(args.set or []))
    if any(k.startswith("realism.") for k in OVERRIDES):
        p.error("--set realism.*: edit HARDWARE in app/realism_profiles.py instead")
    realism = HARDWARE
    if args.fit:
        realism = fit_friction(realism, args.iterations)
        realism = fit_kinematic_scale(realism, _run("linear", realism))
        print("fitted values (put them into HARDWARE in app/realism_profiles.py):")
        keys = (
            "friction_scale",
            "joint_stiffness_nm_rad",
            "link_length_error_m",
            "joint_offset_error_rad",
        )
        for key in keys:
            print(f"    {key}={getattr(realism, key)},")
        if args.write:
            write_profile({key: getattr(realism, key) for key in keys})
    text, ok2, ok3 = check(realism, jobs=args.jobs)
    print(text)
    for name, ok in (("Table 2", ok2), ("Table 3", ok3)):
        print(f"{name}: {'all' if ok else 'NOT all'} within 0.5x-2x of the paper")
    return 0 if ok2 and ok3 else 1


if __name__ == "__main__":
    sys.exit(main())
