"""Generate the low-poly STL meshes and inertial estimates of the RA605-710 model.

Every link is described below as a list of simple solids (capsules, cylinders,
boxes) in its *body frame*, using the dimensions documented in README.md.  The
same list is used twice:

* ``build_mesh`` concatenates the solids into one low-poly visual mesh per body
  and ``main`` writes them to ``meshes/<body>.stl``;
* ``inertials`` integrates the solids (mass properties of the closed primitive
  meshes) with the per-body equivalent density ``DENSITY`` and returns the
  mass, centre of mass and full inertia tensor that are pasted into ra605.xml
  (``python make_meshes.py --inertials`` prints the XML lines).

Overlapping solids are simply summed (their overlap is small and the density is
an equivalent one anyway).  The script is deterministic: running it twice
gives byte-identical STL files.

Usage::

    python assets/ra605/make_meshes.py [--out DIR] [--inertials]
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
MESH_DIR = HERE / "meshes"

SECTIONS = 20  # facets around every round solid (low poly)

# --- key dimensions (m), see README.md ---------------------------------------
D1 = 0.375  # floor -> joint 2 height
A1 = 0.030  # joint 1 -> joint 2 horizontal offset
A2 = 0.340  # upper arm length (joint 2 -> joint 3)
A3 = 0.040  # elbow offset (vertical, forearm above joint 3)
D4 = 0.338  # elbow offset point -> wrist centre
L4 = 0.100  # joint 3 -> joint 4 body origin along the forearm
D6 = 0.0865  # wrist centre -> flange face
FT_THICK = 0.035  # F/T sensor thickness (flange -> measuring face)
TCP_Z = 0.150  # measuring face -> fingertip centre


def cyl(r: float, p0, p1) -> tuple:
    """Cylinder of radius r between points p0 and p1."""
    return ("cyl", r, p0, p1)


def cap(r: float, p0, p1) -> tuple:
    """Capsule of radius r whose segment goes from p0 to p1."""
    return ("cap", r, p0, p1)


def box(extents, center) -> tuple:
    """Axis-aligned box."""
    return ("box", extents, center)


# Solids per body, in the body frame (all frames are world-aligned at q = 0,
# except link6 / ft_sensor / tool whose z axis is the flange normal).
PARTS: dict[str, list[tuple]] = {
    "base": [
        box((0.26, 0.26, 0.02), (0.0, 0.0, 0.01)),  # floor plate
        cyl(0.090, (0, 0, 0.02), (0, 0, 0.19)),  # fixed column
    ],
    "link1": [
        cyl(0.085, (0, 0, 0.19), (0, 0, 0.30)),  # turret
        box((0.15, 0.07, 0.13), (0.015, -0.10, 0.335)),  # shoulder bracket
        cyl(0.072, (A1, -0.065, D1), (A1, -0.170, D1)),  # J2 motor + reducer
        cyl(0.045, (-0.080, 0, 0.20), (-0.080, 0, 0.32)),  # J1 motor
    ],
    "link2": [
        cyl(0.070, (0, -0.065, 0), (0, 0.065, 0)),  # shoulder hub
        cap(0.055, (0, 0, 0), (0, 0, A2)),  # upper arm
        cyl(0.060, (0, -0.050, A2), (0, -0.120, A2)),  # J3 motor + reducer
    ],
    "link3": [
        cyl(0.060, (0, -0.050, 0), (0, 0.050, 0)),  # elbow hub
        box((0.10, 0.10, 0.06), (0.0, 0.0, 0.02)),  # elbow casting
        cap(0.055, (-0.090, 0, A3), (L4, 0, A3)),  # forearm housing (J4 motor)
    ],
    "link4": [
        cap(0.045, (0, 0, 0), (0.170, 0, 0)),  # forearm tube
        box((0.075, 0.012, 0.076), (0.2055, 0.0445, 0.0)),  # wrist fork (+y)
        box((0.075, 0.012, 0.076), (0.2055, -0.0445, 0.0)),  # wrist fork (-y)
    ],
    "link5": [
        cyl(0.038, (0, -0.0385, 0), (0, 0.0385, 0)),  # wrist hub
        cyl(0.036, (0, 0, 0), (0.072, 0, 0)),  # wrist nose (J6 drive)
    ],
    "link6": [
        cyl(0.0315, (0, 0, -0.016), (0, 0, 0)),  # ISO 9409-1-50 flange
    ],
    "ft_sensor": [
        cyl(0.0377, (0, 0, 0), (0, 0, FT_THICK)),  # Gamma-like F/T sensor
    ],
    "tool": [
        cyl(0.0375, (0, 0, 0), (0, 0, 0.012)),  # coupling
        box((0.070, 0.130, 0.083), (0.0, 0.0, 0.0535)),  # gripper body
        box((0.022, 0.012, 0.065), (0.0, 0.028, 0.1275)),  # finger (+y)
        box((0.022, 0.012, 0.065), (0.0, -0.028, 0.1275)),  # finger (-y)
    ],
}

# Equivalent densities (kg/m^3): mass of the real (hollow) part divided by the
# solid volume of its envelope.  See README.md for the reasoning.
DENSITY: dict[str, float] = {
    "base": 2000.0,  # cast base plate + column with bolts, ~75 % of Al 2700
    "link1": 900.0,  # thin-walled Al casting + J1/J2 motors, ~33 % of Al
    "link2": 950.0,  # thin-walled Al casting + J3 motor, ~35 % of Al
    "link3": 900.0,  # Al casting + J4 motor + wrist belts, ~33 % of Al
    "link4": 1400.0,  # Al tube (thicker wall relative to radius) + J5 drive
    "link5": 1900.0,  # compact wrist housing + J6 drive/bearings, ~70 % of Al
    "link6": 7850.0,  # solid steel flange
    "ft_sensor": 1600.0,  # hollow Al body (0.25 kg, ATI Gamma-like)
    "tool": 1050.0,  # gripper envelope (~0.9 kg, Robotiq 2F-85-like)
}

BODIES = tuple(PARTS)


def _segment_transform(p0, p1) -> tuple[np.ndarray, float]:
    """Homogeneous transform whose z axis goes from p0 to p1 (centred)."""
    p0 = np.asarray(p0, float)
    p1 = np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    tf = trimesh.geometry.align_vectors([0.0, 0.0, 1.0], axis / length)
    tf[:3, 3] = 0.5 * (p0 + p1)
    return tf, length


def solid_mesh(part: tuple) -> trimesh.Trimesh:
    """Closed low-poly mesh of one solid."""
    kind = part[0]
    if kind == "box":
        _, extents, center = part
        tf = np.eye(4)
        tf[:3, 3] = center
        return trimesh.creation.box(extents=extents, transform=tf)
    _, r, p0, p1 = part
    tf, length = _segment_transform(p0, p1)
    if kind == "cyl":
        m = trimesh.creation.cylinder(radius=r, height=length, sections=SECTIONS)
    elif kind == "cap":
        m = trimesh.creation.capsule(height=length, radius=r, count=[SECTIONS, 8])
    else:  # pragma: no cover
        raise ValueError(kind)
    m.apply_transform(tf)
    return m


def build_mesh(body: str) -> trimesh.Trimesh:
    """Visual mesh of one body (concatenation of its solids)."""
    mesh = cast(trimesh.Trimesh, trimesh.util.concatenate([solid_mesh(p) for p in PARTS[body]]))
    # round to 0.1 um so the files do not depend on last-bit float noise
    mesh.vertices = np.round(mesh.vertices, 7)
    return mesh


@dataclass(frozen=True)
class Inertial:
    """Mass (kg), COM (m), inertia about the COM in body axes (kg m^2), volume (m^3)."""

    mass: float
    pos: np.ndarray
    inertia: np.ndarray
    volume: float


def inertials() -> dict[str, Inertial]:
    """Mass, COM and inertia about the COM (body frame) of every body."""
    out: dict[str, Inertial] = {}
    for body, parts in PARTS.items():
        rho = DENSITY[body]
        masses, coms, inertias = [], [], []
        for p in parts:
            m = solid_mesh(p)
            m.density = rho
            masses.append(m.mass)
            coms.append(m.center_mass)
            inertias.append(m.moment_inertia)  # about own COM, body axes
        mass = float(np.sum(masses))
        com = np.sum([mi * ci for mi, ci in zip(masses, coms, strict=True)], axis=0) / mass
        inertia = np.zeros((3, 3))
        for mi, ci, ii in zip(masses, coms, inertias, strict=True):
            d = ci - com
            inertia += ii + mi * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
        volume = mass / rho
        out[body] = Inertial(mass, com, inertia, volume)
    return out


def inertial_xml(props: Inertial) -> str:
    """``<inertial>`` element with 4 significant digits."""
    i = props.inertia
    full = (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
    pos = " ".join(f"{v:.4g}" if abs(v) > 1e-9 else "0" for v in props.pos)
    fi = " ".join(f"{v:.4g}" if abs(v) > 1e-12 else "0" for v in full)
    return f'<inertial pos="{pos}" mass="{props.mass:.4g}" fullinertia="{fi}"/>'


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=MESH_DIR, help="output folder")
    ap.add_argument("--inertials", action="store_true", help="print inertials")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for body in BODIES:
        mesh = build_mesh(body)
        (args.out / f"{body}.stl").write_bytes(trimesh.exchange.stl.export_stl(mesh))
        print(f"{body:10s} {len(mesh.faces):4d} faces")
    if args.inertials:
        total = 0.0
        for body, props in inertials().items():
            print(f"{body:10s} V={props.volume * 1e3:.3f} L  {inertial_xml(props)}")
            total += props.mass if body != "base" else 0.0
        print(f"arm mass (link1..tool): {total:.3f} kg")


if __name__ == "__main__":
    main()
