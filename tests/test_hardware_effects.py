"""The one-effect-off cases of ``python -m app.hardware_effects`` change what they say."""

from __future__ import annotations

import numpy as np
import pytest

from app.hardware_effects import CASES, HELIX, table
from app.realism_profiles import HARDWARE, describe
from app.runner import make_config
from app.scenario import load_scenario


def _realism(label: str):  # type: ignore[no-untyped-def]
    sc = load_scenario("helix-fam")
    return make_config(sc, profile_name="hardware", overrides=CASES[label]).realism


@pytest.mark.parametrize("label", list(CASES))
def test_each_case_changes_only_its_keys(label: str) -> None:
    r = _realism(label)
    assert r.profile == "hardware"
    assert sorted(describe(r)["changed"]) == sorted(k.split(".", 1)[1] for k in CASES[label])


def test_cases_switch_the_named_effect_off() -> None:
    assert HARDWARE.hardware_effects and HARDWARE.elastic
    assert _realism("latency off").latency_ticks_act == 0
    assert not _realism("elasticity off").elastic
    assert not any(_realism("dead band off").backlash_rad)
    assert _realism("ripple off").torque_ripple == 0
    kin = _realism("kinematic error off")
    assert not any(kin.link_length_error_m) and not any(kin.joint_offset_error_rad)
    tool = _realism("tool mass/CoM error off")
    assert tool.tool_mass_error_kg == 0 and not any(tool.tool_com_error_m)
    assert _realism("friction scale 1").friction_scale == (1.0,) * 6
    for j in (3, 5):
        k = np.array(_realism(f"joint {j} gear 10x stiffer").joint_stiffness_nm_rad)
        k0 = np.array(HARDWARE.joint_stiffness_nm_rad)
        assert k[j - 1] == pytest.approx(10 * k0[j - 1])
        assert np.array_equal(np.delete(k, j - 1), np.delete(k0, j - 1))


def test_table_ratios_are_against_table_3() -> None:
    values = [(0.700, 0.10, 1.0), (0.742, 0.11, 1.0), (0.662, 0.13, 1.0)]
    runs = dict(zip(HELIX, values, strict=True))
    text = table({"x": runs})
    row = text.splitlines()[-1]
    assert "| 0.0420 (2.00×) |" in row  # |0.700 - 0.742| / 0.021
    assert "| 0.0380 (1.00×) |" in row  # |0.700 - 0.662| / 0.038
    assert row.endswith("| 0.0100, 0.0300 |")


@pytest.mark.parametrize("argv", [["7", "1000"], ["2.5", "1000"], ["3"]])
def test_table2_stiffness_refuses_a_bad_joint_or_no_value(argv: list[str]) -> None:
    from app.hardware_effects import main

    with pytest.raises(SystemExit) as exc:
        main(["--table2-stiffness", *argv])
    assert exc.value.code == 2
