"""The reference paper's own numbers: the only values in the report not computed by its runs.

Source: D. Reyes-Uquillas and T. Hsiao, "Compliant Human-Robot Collaboration with Accurate
Path-Tracking Ability for a Robot Manipulator", Appl. Sci. 2021, 11, 5914,
https://doi.org/10.3390/app11135914 (CC BY 4.0). Measured on a real HIWIN RA605.
"""

from __future__ import annotations

CITATION = (
    "Reyes-Uquillas & Hsiao, Appl. Sci. 2021, 11, 5914, "
    "https://doi.org/10.3390/app11135914 (real HIWIN RA605)"
)

#: Table 2, linear test: joint tracking RMSE of q − q_d, joints 1..6 [mrad].
TABLE2_JOINT_RMSE_MRAD: tuple[float, ...] = (0.4102, 0.4793, 2.9438, 0.7535, 4.5410, 2.0088)

#: Table 2, linear test: Cartesian tracking RMSE of r − r_d, x, y, z [mm].
TABLE2_CART_RMSE_MM: tuple[float, float, float] = (0.3458, 0.4253, 1.4255)

#: Table 3, helix: path-RMSE differences (eqs. 23-24) between runs [mm].
TABLE3_DIFF_MM: dict[str, float] = {"FM vs FAM": 0.021, "FM vs CVF": 0.038}

#: Section 3.4: the bound the paper compares the differences with (pose accuracy of
#: commercial collaborative robots) [mm].
ACCURACY_BOUND_MM = 0.1

#: Figure 6 / section 3.2: the five regions of the linear test [s].
LINEAR_REGIONS_S: tuple[tuple[float, float], ...] = (
    (0.0, 16.0),
    (16.0, 35.0),
    (35.0, 59.0),
    (59.0, 78.0),
    (78.0, 84.0),
)
LINEAR_REGION_LABELS: tuple[str, ...] = (
    "free motion to B",
    "push along y (back, then forward with a pause)",
    "push along x (same pattern)",
    "three pushes along z, alternating sign (s must not change)",
    "free motion to B",
)
