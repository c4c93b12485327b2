"""Measured runs through Python: the Robotino 2 logs, validate against the
library's own answers (the kiwi program's JSON on the same run), a fit
that recovers a known speed-loop gain, and the black box."""
import json
import os
import subprocess

import numpy as np
import pytest

import kiwidrive as kd

RUN = "data/robotino2/data_for_identification_with_integral.csv"
CLI = os.environ.get("KIWI_CLI")


def kiwi_json(source, *args):
    out = subprocess.run([CLI, *args, "--format", "json"], cwd=source,
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_measurement(source):
    m = kd.Measurement.load(source / RUN)
    assert len(m) == 2294 and m.t.dtype == np.float64
    assert m.t[1] > m.t[0] and "m3cur" in m.names
    assert m["m1vel"].shape == (2294,)
    with pytest.raises(KeyError):
        m["nope"]
    with pytest.raises(kd.KiwiIOError):
        kd.Measurement.load(source / "nonexistent.csv", format="csv")


def test_udea_format_drops_repeated_stamps(source):
    run = source / "data/udea-kiwi/exp5.txt"  # one time stamp repeated
    with pytest.raises(kd.ParseError, match="not after the previous"):
        kd.Measurement.load(run, format="csv")
    m = kd.Measurement.load(run, format="udea")
    assert np.all(np.diff(m.t) > 0) and "w1" in m.names
    with pytest.raises(ValueError, match="udea"):
        kd.Measurement.load(run, format="nope")


def test_hampel_takes_out_the_spikes():
    """Spikes on a smooth signal replaced by their window's median, nothing
    else touched; a column left alone; bad requests refused before C or
    with the library's message."""
    t = np.arange(300) * 0.01
    smooth = 10.0 * np.sin(2 * np.pi * t)
    w = smooth.copy()
    w[[40, 41 + 60, 200]] += [90.0, -90.0, 120.0]
    m = kd.Measurement.from_arrays(t, {"w": w, "u": w})
    clean, replaced = m.hampel("w")
    assert replaced == 3
    assert np.max(np.abs(clean["w"] - smooth)) < 1.0
    keep = np.ones(300, bool)
    keep[[40, 101, 200]] = False
    assert np.array_equal(clean["w"][keep], w[keep])
    assert np.array_equal(clean["u"], w) and np.array_equal(clean.t, m.t)
    assert m.hampel(["w"], min_deviation=200.0)[1] == 0
    with pytest.raises(ValueError):
        m.hampel([])
    with pytest.raises(ValueError):
        m.hampel("w", half_width=0)
    with pytest.raises(TypeError):
        m.hampel("w", half_width=2.5)
    with pytest.raises(kd.ArgumentError, match="nope"):
        m.hampel("nope")
    with pytest.raises(kd.ArgumentError, match="options->k"):
        m.hampel("w", k=-1.0)


@pytest.mark.skipif(CLI is None, reason="KIWI_CLI (the kiwi program) not set")
def test_validate_equals_the_library(source):
    p = kd.Params.load(source / "params" / "robotino2-fitted.csv")
    measures, speed, current = kd.validate(p, kd.Measurement.load(source /
                                                                  RUN))
    theirs = kiwi_json(source, "validate", "--params",
                       "params/robotino2-fitted.csv", "--data", RUN)
    assert measures["speed_pooled"] == theirs["speed_pooled"]
    assert measures["current_pooled"] == theirs["current_pooled"]
    assert speed.shape == current.shape == (2294, 3)


def synthetic(p):
    """A run of p's own loop: steps of every motor, every 30 ms."""
    t = 0.03 * np.arange(120)
    step = np.where(t < 1.0, 60.0, np.where(t < 2.0, 0.0, -90.0))
    columns = {f"m{j}setvel": step for j in (1, 2, 3)}
    columns.update({f"m{j}{k}": np.zeros_like(t) for j in (1, 2, 3)
                    for k in ("vel", "cur")})
    plain = kd.Measurement.from_arrays(t, columns)
    _, speed, current = kd.validate(p, plain)
    for j in range(3):
        columns[f"m{j + 1}vel"] = speed[:, j]
        columns[f"m{j + 1}cur"] = current[:, j]
    return kd.Measurement.from_arrays(t, columns)


def test_fit_recovers_a_gain(source):
    truth = kd.Params.load(source / "params" / "robotino2-fitted.csv")
    for name in ("crr", "mu_roller"):  # a turning robot: no floor
        truth[name] = 0.0
    run = synthetic(truth)
    start = truth.copy()
    start["kp_speed"] = 1.3 * truth["kp_speed"]
    fitted, report = kd.fit(start, [run], ["kp_speed"], starts=1)
    assert report["value"]["kp_speed"] == pytest.approx(truth["kp_speed"],
                                                        rel=1e-5)
    assert fitted["kp_speed"] == report["value"]["kp_speed"]
    assert report["identifiable"]["kp_speed"] and report["rank"] == 1
    with pytest.raises(kd.KiwiError) as why:
        kd.fit(start, [run], ["no_such"])
    assert "no_such" in str(why.value)
    with pytest.raises(ValueError):
        kd.fit(start, [], ["kp_speed"])


def test_black_box(source):
    m = kd.Measurement.load(source / RUN)
    box = kd.ident([m], ts=0.03)
    assert box.ts == 0.03 and box.inputs == 3 and box.outputs == 3
    assert box.names("inputs") == ["m1setvel", "m2setvel", "m3setvel"]
    measures, speed, current = kd.validate(box, m)
    assert current is None and 0.0 < measures["speed_pooled"] < 0.5
    assert np.isnan(measures["current_pooled"])
