"""Robot model assets of guidesim: HIWIN RA605-710 arm (MuJoCo MJCF)."""

from pathlib import Path

RA605_DIR = Path(__file__).resolve().parent / "ra605"
MODEL_XML = RA605_DIR / "ra605.xml"
SCENE_XML = RA605_DIR / "scene.xml"

TCP_SITE = "tcp"
FT_SITE = "ft_site"
TOOL_BODY = "tool"
JOINT_NAMES = tuple(f"joint{i}" for i in range(1, 7))
FT_FORCE_SENSOR = "ft_force"
FT_TORQUE_SENSOR = "ft_torque"

__all__ = [
    "FT_FORCE_SENSOR",
    "FT_SITE",
    "FT_TORQUE_SENSOR",
    "JOINT_NAMES",
    "MODEL_XML",
    "RA605_DIR",
    "SCENE_XML",
    "TCP_SITE",
    "TOOL_BODY",
]
