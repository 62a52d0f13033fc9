"""Named realism profiles: ``ideal``, ``default`` and ``hardware`` (``--realism NAME``).

A profile is a full set of ``realism.*`` values; ``--set realism.key=value`` overrides apply
after it. Every result names its profile (``summary.json`` → ``realism.profile``) and lists
every value, and which ones differ from the profile (``realism.changed``).

- ``ideal``: no F/T noise or bias, 32-bit encoders, no model mismatch, no Coulomb friction
  (the controller's viscous friction is then exact): the pure idea, for teaching.
- ``default``: what guidesim has always run (see :mod:`app.realism`).
- ``hardware``: ``default`` plus the effects a real RA605 has (each a ``realism.*`` key, each
  value with its source below). Public data fixes most of them; the ones it leaves open were
  calibrated to the paper's linear test (``python -m app.calibrate_hardware``, which says which
  and prints the table against the paper's Table 2 and Table 3).

Hardware values and their sources
---------------------------------
From public data:

- ``latency_ticks_act = 1`` (``latency_ticks_sense = 0``): an EtherCAT drive in cyclic
  synchronous torque mode at the paper's 1 kHz latches the encoder at the cycle's sync event
  and applies the torque computed from it at the next one: one period of dead time. (Two
  periods, ``latency_ticks_sense = 1`` as well, make the paper's gains oscillate on joints 1
  and 4 of this model: see assets/ra605/README.md, "hardware profile".)
- ``rotor_inertia_kgm2``: joints 1-2 0.8 kg m², the reflected rotor inertia G² J_m of an arm
  of this class (PUMA 560 joint 1: 200e-6 kg m² × 62.6² = 0.78 kg m², Armstrong, Khatib and
  Burdick 1986); the MJCF's 0.2 kg m² left the paper's C1 no phase margin with one period of
  dead time. Joints 3-6 keep the MJCF's values. The controller's model knows these (a motor
  datasheet value).
- ``joint_stiffness_nm_rad``: Harmonic Drive CSF catalogue, torsional stiffness K2 for ratios
  >= 80: CSF-32 7.8e4 (joints 1, 2), CSF-25 3.4e4 (joint 3), CSF-14 0.47e4 (K3) N m/rad
  (joint 6); joints 4 and 5 calibrated within the wrist gears' catalogue range.
- ``backlash_rad = 3e-5``: strain-wave gears have no backlash by design; what is left is lost
  motion at torque reversal. HIWIN's ±0.02 mm repeatability of the RA605 bounds it: at the
  0.7 m reach 3e-5 rad per joint moves the TCP 0.02 mm.
- ``torque_ripple = 0.01`` of each drive's torque limit (peak ≈ 3× rated torque, so ≈ 3 % of
  rated, the size servo datasheets give for cogging plus ripple), ``ripple_cycles_per_rev =
  600`` (6 per motor revolution, the dominant harmonic of a 3-phase PMSM, behind 100:1).
- ``joint_damping_nms_rad``: structural damping of the gear spring, a damping ratio of ~0.1-0.2
  of each joint's gear mode (catalogues give none; not calibrated).
- ``tool_mass_error_kg = 0.02``, ``tool_com_error_m = (2, -2, 3) mm``: a tool weighed on a
  workshop scale (±20 g for 0.9 kg) and its CoM taken from CAD without cables.

Calibrated to the paper's linear test (python -m app.calibrate_hardware --fit), within ranges
public data gives:

- ``friction_scale``: each joint's plant friction relative to the MJCF's estimate, 0.5-8×
  (identified arms of this size have 0.5-9 N·m of Coulomb friction per joint); the
  controller's F0 keeps the MJCF's values, so the extra friction is unmodelled;
- ``link_length_error_m`` / ``joint_offset_error_rad``: a fixed pattern, scaled so the arm's
  mean absolute TCP error over its workspace stays in the 0.5-1 mm of uncalibrated arms
  (absolute accuracy is typically 20× worse than repeatability);
- joints 4 and 5's gear stiffness, within CSF-14 K1 to CSF-20 K3 (0.29e4-2.3e4 N m/rad):
  joint 4 by the fit (its friction alone cannot reach the paper's error), joint 5 by hand
  (6.0e3: CSF-14's 4.7e3 put the y error at 2.00x, CSF-17's 1.1e4 joint 5's below 0.5x).
"""

from __future__ import annotations

from dataclasses import asdict, fields, replace
from typing import Any

from app.realism import IDEAL, Realism, RealismError

DEFAULT = Realism()

# Where each hardware value comes from (the docstring above has the details).
HARDWARE_SOURCES: dict[str, str] = {
    "latency_ticks_sense": "EtherCAT CST mode: the encoder sample is the current cycle's",
    "latency_ticks_act": "EtherCAT CST mode at 1 kHz: torque applied at the next sync event",
    "rotor_inertia_kgm2": "G^2 J_m of an arm of this class (PUMA 560 joint 1: 0.78 kg m^2)",
    "joint_stiffness_nm_rad": "Harmonic Drive CSF: CSF-32, -32, -25 K2, CSF-14 K3; J4-5 fitted",
    "joint_damping_nms_rad": "damping ratio ~0.1-0.2 of the gear mode (no public value)",
    "backlash_rad": "bounded by HIWIN RA605 repeatability ±0.02 mm at 0.7 m reach",
    "torque_ripple": "servo datasheets: ~3 % of rated torque (1 % of peak)",
    "ripple_cycles_per_rev": "6 per motor revolution x 100:1 gear",
    "link_length_error_m": "uncalibrated arm, absolute accuracy 0.5-1 mm",
    "joint_offset_error_rad": "uncalibrated arm (mastering), absolute accuracy 0.5-1 mm",
    "tool_mass_error_kg": "workshop scale, ±20 g",
    "tool_com_error_m": "CAD CoM without cables, a few mm",
    "friction_scale": "calibrated to Table 2, 0.5-8x the MJCF's estimate",
}

HARDWARE = replace(
    DEFAULT,
    profile="hardware",
    latency_ticks_sense=0,
    latency_ticks_act=1,
    rotor_inertia_kgm2=(0.8, 0.8, 0.1, 0.03, 0.03, 0.02),
    joint_stiffness_nm_rad=(78000.0, 78000.0, 34000.0, 23000.0, 6000.0, 4700.0),
    joint_damping_nms_rad=(50.0, 50.0, 20.0, 5.0, 5.0, 2.0),
    backlash_rad=(3e-5,) * 6,
    torque_ripple=0.01,
    ripple_cycles_per_rev=600.0,
    link_length_error_m=(0.000946, -0.001352, 0.000946, -0.000946, 0.001352, 0.000541),
    joint_offset_error_rad=(0.000946, -0.001352, 0.000946, -0.000946, 0.001352, 0.0),
    friction_scale=(4.86, 0.5, 3.3, 0.5, 8.0, 3.17),
    tool_mass_error_kg=0.02,
    tool_com_error_m=(0.002, -0.002, 0.003),
)

# The hardware values calibrated to the paper's linear test (app/calibrate_hardware.py);
# every other hardware value comes from the public data above.
CALIBRATED = (
    "friction_scale",
    "link_length_error_m",
    "joint_offset_error_rad",
    "joint_stiffness_nm_rad[3:5]",
)

PROFILES: dict[str, Realism] = {"ideal": IDEAL, "default": DEFAULT, "hardware": HARDWARE}


def profile(name: str, seed: int | None = None) -> Realism:
    """The realism values of profile ``name`` (with ``seed``, if given)."""
    try:
        base = PROFILES[name]
    except KeyError:
        raise RealismError(
            f"--realism {name!r}: unknown profile (choose {', '.join(PROFILES)})"
        ) from None
    return base if seed is None else replace(base, seed=seed)


def changed_from_profile(realism: Realism) -> list[str]:
    """Keys whose value differs from the profile named in ``realism.profile`` (seed aside)."""
    base = PROFILES.get(realism.profile)
    if base is None:
        return []
    return [
        f.name
        for f in fields(Realism)
        if f.name not in ("seed", "profile") and getattr(realism, f.name) != getattr(base, f.name)
    ]


def describe(realism: Realism) -> dict[str, Any]:
    """summary.json's realism block: the profile, every value, and what differs from it."""
    d = realism.as_dict()
    d["changed"] = changed_from_profile(realism)
    return d


def values(name: str) -> dict[str, Any]:
    """Every value of a profile (for docs and the GUI)."""
    return asdict(PROFILES[name])
