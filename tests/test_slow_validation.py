"""Long validation runs (H/dx = 80): python -m pytest -m slow. They also write the plots and
error table of validation/dambreak_report.py under validation/out/."""

import pytest

from conftest import ROOT


@pytest.mark.slow
def test_dambreak_report_at_80():
    import json

    from validation.dambreak_report import main

    assert main(["--resolution", "80", "--out", str(ROOT / "validation/out")]) == 0
    m = json.loads((ROOT / "validation/out/dambreak_80.json").read_text())
    assert abs(m["arrival_sim"] - m["arrival_exp"]) < 0.15
    assert abs(m["late_sim"] - m["late_exp"]) < 0.08
