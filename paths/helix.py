"""Circular helix (paper eqs. 20–22) and the shared closed-form coil geometry.

With axis a, in-plane basis (e1, e2) (see :func:`paths.frames.plane_basis`;
for a = +z: e1 = +x, e2 = +y), φ(s) = φ0 + 2π n s:

    r(s) = o + R (cos φ e1 + sin φ e2) + n b0 s a                      [m]

which for φ0 = 0 and a = z is exactly x = o_x + R cos(2πns),
y = o_y + R sin(2πns), z = o_z + n b0 s. Length L = n sqrt((2πR)² + b0²).
Frenet frame (closed form, curvature never vanishes):
t = r'/L, n = -(cos φ e1 + sin φ e2) (horizontal, pointing to the axis),
b = t x n; curvature κ = R / (R² + c²), c = b0 / (2π).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from ._validate import FloatArray, as_float, as_unit3, as_vec3, readonly
from .base import Path, clamp_s, clamp_s_array
from .errors import PathError
from .frames import plane_basis, store_frame

#: Upper bound on the number of turns (keeps tables / sampling bounded).
MAX_TURNS = 1e4


@njit(cache=True)
def _coil_frame(g, s, r, R):  # pragma: no cover - compiled
    """r (3,) = r_p(s) [m] and R (3, 3) = [t n b] of a coil, in place, for clamped s.

    g (19,): centre o (3,), radius, φ0, ω = dφ/ds, total rise, α, β, e1 (3,), e2 (3,),
    axis a (3,) (see :meth:`_Coil._setup`). u = cos φ e1 + sin φ e2 is the radial unit
    vector: r = o + R u + rise s a, t = α (cos φ e2 − sin φ e1) + β a, n = −u, b = t × n.
    """
    phi = g[4] + g[5] * s
    c, si = math.cos(phi), math.sin(phi)
    rad, h, al, be = g[3], g[6] * s, g[7], g[8]
    for i in range(3):
        e1, e2, a = g[9 + i], g[12 + i], g[15 + i]
        u = c * e1 + si * e2
        r[i] = g[i] + rad * u + h * a
        R[i, 0] = al * (c * e2 - si * e1) + be * a  # t
        R[i, 1] = -u  # n
    store_frame(R[0, 0], R[1, 0], R[2, 0], R[0, 1], R[1, 1], R[2, 1], R)  # and b = t × n


class _Coil(Path):
    """Closed-form helix/circle geometry (rise 0 gives a circle)."""

    def _setup(
        self,
        center: Any,
        radius: Any,
        turns: Any,
        rise_per_turn: float,
        start_angle: Any,
        axis: Any,
        axis_field: str,
        name: str | None,
    ) -> None:
        self.center = as_vec3(center, "center")  # (3,) [m]
        self.radius = as_float(radius, "radius", gt=0.0)  # [m]
        self.turns = as_float(turns, "turns", gt=0.0)  # [-]
        if self.turns > MAX_TURNS:
            raise _too_many_turns(self.turns)
        self.start_angle = as_float(start_angle, "start_angle")  # [rad]
        self._axis_in = as_vec3(axis, axis_field)
        a = as_unit3(axis, axis_field)
        e1, e2 = plane_basis(a)
        self.name = self.kind if name is None else str(name)
        omega = 2.0 * math.pi * self.turns  # dφ/ds [rad]
        rise = self.turns * rise_per_turn  # total rise along a [m]
        self._L = math.hypot(self.radius * omega, rise)
        self._omega, self._rise = omega, rise
        self._a, self._e1, self._e2 = a, e1, e2
        self._alpha = self.radius * omega / self._L  # t = α(-sinφ e1 + cosφ e2) + β a
        self._beta = rise / self._L
        self._kappa = self.radius * omega * omega / (self._L * self._L)
        # (19,) everything _coil_frame needs, in its order
        self._geometry = readonly(
            np.array(
                (
                    *self.center,
                    self.radius,
                    self.start_angle,
                    omega,
                    rise,
                    self._alpha,
                    self._beta,
                    *e1,
                    *e2,
                    *a,
                ),
                dtype=np.float64,
            )
        )

    @property
    def length(self) -> float:
        return self._L

    def position(self, s: float) -> FloatArray:
        return self.frame_at(s)[0]

    def tangent(self, s: float) -> FloatArray:
        return self.frame_at(s)[1][:, 0].copy()

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        r, R = np.empty(3), np.empty((3, 3))
        _coil_frame(self._geometry, clamp_s(s), r, R)
        return r, R

    def frame_into(self, s: float, r_out: FloatArray, R_out: FloatArray) -> None:
        _coil_frame(self._geometry, clamp_s(s), r_out, R_out)

    def curvature(self, s: float) -> float:
        clamp_s(s)
        return self._kappa

    def _derivatives(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        phi = self.start_angle + self._omega * s
        c, si = np.cos(phi)[:, None], np.sin(phi)[:, None]
        u = c * self._e1 + si * self._e2  # (N, 3) radial unit vector
        v = c * self._e2 - si * self._e1  # (N, 3) dφ-direction
        r = self.center + self.radius * u + (self._rise * s)[:, None] * self._a
        r1 = (self.radius * self._omega) * v + self._rise * self._a
        r2 = (-self.radius * self._omega**2) * u
        return r, r1, r2

    def positions(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        phi = self.start_angle + self._omega * s
        u = np.cos(phi)[:, None] * self._e1 + np.sin(phi)[:, None] * self._e2
        return self.center + self.radius * u + (self._rise * s)[:, None] * self._a

    def frames(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        _, r1, r2 = self._derivatives(s)
        t = r1 / self._L
        n = r2 / (self.radius * self._omega**2)
        b = np.cross(t, n)
        return np.stack((t, n, b), axis=-1)

    def _coarse_s(self) -> FloatArray:
        return np.linspace(0.0, 1.0, int(min(max(64 * self.turns, 64), 8192)) + 1)


def _too_many_turns(turns: float) -> PathError:
    return PathError("turns", f"must be <= {MAX_TURNS:g} (got {turns!r})")


class Helix(_Coil):
    """Circular helix of ``radius`` [m] around ``axis`` through ``center`` [m]
    (the start height), ``turns`` n > 0 turns, ``rise_per_turn`` b0 [m] along
    the axis per turn (any sign, 0 gives a circle), ``start_angle`` φ0 [rad]."""

    kind = "helix"

    def __init__(
        self,
        center: Any,
        radius: float,
        turns: float,
        rise_per_turn: float,
        start_angle: float = 0.0,
        axis: Any = (0.0, 0.0, 1.0),
        *,
        name: str | None = None,
    ) -> None:
        self.rise_per_turn = as_float(rise_per_turn, "rise_per_turn")  # [m]
        self._setup(center, radius, turns, self.rise_per_turn, start_angle, axis, "axis", name)
        self._freeze()

    def _params(self) -> dict[str, Any]:
        return {
            "center": self.center.tolist(),
            "radius": self.radius,
            "turns": self.turns,
            "rise_per_turn": self.rise_per_turn,
            "start_angle": self.start_angle,
            "axis": self._axis_in.tolist(),
        }

    @property
    def axis(self) -> FloatArray:
        """(3,) unit axis."""
        return self._a
