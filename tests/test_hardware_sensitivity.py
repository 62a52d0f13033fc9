"""``python -m app.hardware_sensitivity``: its overrides, its ratios and its refusals."""

from __future__ import annotations

import numpy as np
import pytest

from app.hardware_sensitivity import main, overrides_for, row, table2_ratios
from app.realism_profiles import HARDWARE
from app.runner import make_config
from app.scenario import load_scenario


def test_an_indexed_key_changes_one_joint_of_the_profile() -> None:
    ov = overrides_for("realism.joint_stiffness_nm_rad[5]", "12000")
    real = make_config(load_scenario("linear"), profile_name="hardware", overrides=ov).realism
    k, k0 = np.array(real.joint_stiffness_nm_rad), np.array(HARDWARE.joint_stiffness_nm_rad)
    assert k[4] == 12000.0
    assert np.array_equal(np.delete(k, 4), np.delete(k0, 4))


def test_comma_joined_keys_all_get_the_value() -> None:
    ov = overrides_for("reference.k_pos,reference.k_rot", "2")
    params = make_config(load_scenario("linear"), profile_name="hardware", overrides=ov).params
    assert params.reference.k_pos == 2.0 and params.reference.k_rot == 2.0


def test_table2_ratios_are_ours_over_the_papers() -> None:
    paper_j = [0.4102, 0.4793, 2.9438, 0.7535, 4.5410, 2.0088]
    paper_c = [0.3458, 0.4253, 1.4255]
    summary = {"rmse_joint_mrad": [2 * x for x in paper_j], "rmse_cart_mm": paper_c}
    r = table2_ratios(summary)
    assert r[:6] == pytest.approx([2.0] * 6) and r[6:] == pytest.approx([1.0] * 3)


def _summary(path_mm: float, measured_mm: float, scale: float = 1.0) -> dict:  # type: ignore[type-arg]
    j = [0.4102, 0.4793, 2.9438, 0.7535, 4.5410, 2.0088]
    c = [0.3458, 0.4253, 1.4255]
    meas = {"rmse_joint_mrad": j, "rmse_cart_mm": [x * 0.1 for x in c], "rmse_path_mm": measured_mm}
    return {
        "rmse_joint_mrad": [x * scale for x in j],
        "rmse_cart_mm": c,
        "rmse_path_mm": path_mm,
        "measured": meas,
    }


def test_a_row_names_the_values_outside_the_band() -> None:
    res = {
        "linear": _summary(0.0, 0.0, scale=2.5),
        "helix-fm": _summary(0.700, 0.100),
        "helix-fam": _summary(0.741, 0.105),
        "helix-cvf": _summary(0.690, 0.100),
    }
    cells = [c.strip() for c in row("v", res).strip("|").split("|")]
    assert cells[0] == "v"
    assert cells[1].startswith("2.50× (j1); outside: j1 2.50, j2 2.50")  # joints at 2.5x
    assert cells[2].startswith("0.10× (x); outside: x 0.10, y 0.10, z 0.10")
    assert cells[3] == "0.0410 (1.95×)"  # |0.700 - 0.741| / 0.021: inside
    assert cells[4] == "0.0100 (0.26×, outside)"  # 0.010 / 0.038
    assert cells[5] == "0.0050 (0.24×, outside)"


@pytest.mark.parametrize(
    "argv",
    [
        ["realism.joint_stiffness_nm_rad[7]", "1"],
        ["realism.tool_mass_error_kg[2]", "1"],
        ["reference.no_such_key", "1"],
        ["reference.k_pos", "fast"],
    ],
)
def test_bad_keys_and_values_are_refused_before_anything_runs(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("python -m app.hardware_sensitivity: error: ")
