"""Params: loading, the built-in robot, item access in SI units, layouts,
and the errors of bad names, values and files."""
import pytest

import kiwidrive as kd
from kiwidrive.params import names


def test_builtin_and_file_agree(ethon, source):
    loaded = kd.Params.load(source / "params" / "ethon.csv")
    for name in ("l", "r", "m_r", "R_1", "kt_2", "n_1", "Theta_3"):
        assert loaded[name] == ethon[name]
    assert ethon["l"] == 0.294  # m, the paper's Table A1
    assert ethon.wheels == 3


def test_units_are_si(source):
    p = kd.Params.load(source / "params" / "ethon.csv")
    # the file gives beta in deg (60), the library keeps rad
    assert p["beta"] == pytest.approx(60 * 3.141592653589793 / 180, rel=1e-15)


def test_set_get_copy(ethon):
    other = ethon.copy()
    other["R_1"] = 2.5
    assert other["R_1"] == 2.5 and ethon["R_1"] != 2.5


def test_layout_file(source):
    p = kd.Params.load(source / "params" / "youbot-base.csv")
    assert p.wheels == 4
    assert "x_4" in p and "l" not in p
    assert "gamma_4" in p.keys()


def test_names_have_units():
    table = {n: u for n, u, _ in names()}
    assert table["R_1"] == "ohm" and table["l"] == "m"


def test_parse_reports_the_line():
    with pytest.raises(kd.ParameterError) as why:
        kd.Params.parse("name,value,unit,description\nR_9,1,ohm,\n", "mine")
    assert "mine:2" in str(why.value) and why.value.status == -5


def test_bad_requests(ethon):
    with pytest.raises(kd.KiwiIOError):
        kd.Params.load("/nonexistent/robot.csv")
    with pytest.raises(kd.KiwiError) as why:
        ethon["no_such_name"]
    assert "no_such_name" in str(why.value)
    with pytest.raises(TypeError):
        ethon["R_1"] = "two"
    with pytest.raises(TypeError):
        ethon[3]
    with pytest.raises(ValueError):
        ethon["R_\0"]
    with pytest.raises(kd.KiwiError):
        ethon["R_1"] = -1.0
    with pytest.raises(ValueError):
        kd.Params.builtin("robotino")
