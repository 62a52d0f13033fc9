"""Measures the report adds to a run's ``summary`` (computed from its logged rows).

- chattering: RMS of dτ/dt (already in the summary, per joint) and the RMS of the torque's
  content above ``HF_CUTOFF_HZ`` from an FFT of each joint torque (Parseval), [N m];
- human effort: the tangential component of the force the scripted human applied,
  h · t(s), its mean magnitude and its impulse ∫|h·t| dt up to the goal (or the run's end);
- completion: time to s = 1 (``reached_goal_s`` of the summary).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from app.metrics import TAU, path_distances
from app.recorder import INDEX
from paths import Path

HF_CUTOFF_HZ = 50.0


def hf_rms(x: np.ndarray, dt: float, cutoff_hz: float = HF_CUTOFF_HZ) -> np.ndarray:
    """RMS of the part of each column of x (N, k) above ``cutoff_hz`` [units of x].

    By Parseval: mean(x_hf²) = Σ_k w_k |X_k|² / N² over the one-sided FFT X (w = 2 except
    the DC and Nyquist bins).
    """
    x = np.asarray(x, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    n = len(x)
    if n < 2:
        return np.zeros(x.shape[1])
    spec = np.fft.rfft(x - x.mean(axis=0), axis=0)
    freq = np.fft.rfftfreq(n, dt)
    w = np.full(len(freq), 2.0)
    w[0] = 1.0
    if n % 2 == 0:
        w[-1] = 1.0
    w[freq <= cutoff_hz] = 0.0
    ms = (w[:, None] * np.abs(spec) ** 2).sum(axis=0) / n**2
    return np.sqrt(ms)


def norm6(values: list[float] | np.ndarray) -> float:
    """Euclidean norm over the joints, sqrt(Σ_j v_j²) [units of v]."""
    return float(np.sqrt(np.sum(np.square(values))))


def human_tangential_force(rows: np.ndarray, path: Path) -> np.ndarray:
    """(N,) h · t(s) [N]: the human's force along the path tangent at the robot's s."""
    h = rows[:, INDEX["hx"] : INDEX["hz"] + 1]
    t = path.tangents(rows[:, INDEX["s"]])
    return np.einsum("ij,ij->i", h, t)


def extras(rows: np.ndarray, path: Path, summary: dict[str, Any], dt: float) -> dict[str, Any]:
    """The report's extra measures of one run."""
    tau = rows[:, TAU]
    hf = hf_rms(tau, dt)
    f_t = np.abs(human_tangential_force(rows, path))
    t = rows[:, INDEX["t"]]
    t_end = summary.get("reached_goal_s")
    window = t <= t_end if t_end is not None else np.ones(len(t), dtype=bool)
    pushing = window & (f_t > 0.0)
    return {
        "hf_torque_rms_nm": hf.tolist(),
        "hf_torque_rms_norm_nm": norm6(hf),
        "torque_rate_rms_norm_nm_per_s": norm6(summary["torque_rate_rms_nm_per_s"]),
        "human_ft_mean_abs_n": float(f_t[pushing].mean()) if pushing.any() else 0.0,
        "human_ft_impulse_ns": float(np.sum(f_t[window]) * dt),
        "human_push_time_s": float(np.count_nonzero(pushing) * dt),
        "effort_window_s": float(t[window][-1]) if window.any() else 0.0,
        "false_human_mode_share": false_human_mode_share(rows),
        "idle_force_rms_n": idle_force_rms(rows),
    }


def speed_rise_time(rows: np.ndarray, t_start: float, horizon_s: float = 2.0) -> float | None:
    """10-90 % rise time [s] of the commanded speed v after a push starting at ``t_start``:
    from v(t_start) to the median speed over [t_start + 0.5 s, t_start + horizon_s] (the
    plateau, robust to the tremor's ripple)."""
    t = rows[:, INDEX["t"]]
    m = (t >= t_start) & (t <= t_start + horizon_s)
    if m.sum() < 3:
        return None
    v, tt = rows[m, INDEX["v"]], t[m]
    v0 = v[0]
    plateau = v[tt >= t_start + 0.5]
    if len(plateau) == 0:
        return None
    v1 = float(np.median(plateau))
    if v1 - v0 <= 1e-6:
        return None
    i10 = int(np.argmax(v >= v0 + 0.1 * (v1 - v0)))
    i90 = int(np.argmax(v >= v0 + 0.9 * (v1 - v0)))
    return float(tt[i90] - tt[i10])


def false_human_mode_share(rows: np.ndarray) -> float:
    """Share of the ticks with nobody pushing (after the tare) in which the mode select
    (14) still saw a human (‖f_ext‖ ≥ f_th): sensor noise mistaken for a push [-]."""
    mode = rows[:, INDEX["mode"]]
    idle = _idle(rows)
    return float(np.mean(mode[idle] == 1)) if idle.any() else 0.0


def _idle(rows: np.ndarray) -> np.ndarray:
    """(N,) the ticks after the tare in which nobody pushes (no scripted or mouse force)."""
    h = np.linalg.norm(rows[:, INDEX["hx"] : INDEX["hz"] + 1], axis=1)
    return (h == 0.0) & (rows[:, INDEX["t"]] > 0.5)


def idle_force_rms(rows: np.ndarray) -> float:
    """rms of the conditioned ‖f_ext‖ over the ticks nobody pushes [N]: what the sensor
    chain makes of noise, bias and the tool's own shaking."""
    idle = _idle(rows)
    f = rows[idle, INDEX["fx"] : INDEX["fz"] + 1]
    return float(np.sqrt(np.mean(np.sum(f * f, axis=1)))) if idle.any() else 0.0


def distances_mm(rows: np.ndarray, path: Path) -> np.ndarray:
    """(N,) eq. (23) per sample [mm]."""
    return path_distances(rows, path) * 1e3
