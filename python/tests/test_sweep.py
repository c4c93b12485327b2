"""Sweeps through Python: the rows of run() are those of sample(), in
sample order, whatever the threads; a bad specification says where."""
import numpy as np
import pytest

import kiwidrive as kd


def spec(source):
    return ('{"params": "%s/params/robotino.csv", "samples": 6, '
            '"vary": {"R_1": {"uniform": [5, 7]}}, '
            '"metrics": ["poles", "dc_gain"]}' % source)


def test_run_equals_samples(source):
    sweep = kd.Sweep(spec(source))
    assert sweep.samples == 6
    assert sweep.columns == ["R_1", "pole_slowest", "pole_fastest",
                             "damping_min", "dc_gain"]
    values, status = sweep.run(threads=2)
    assert values.shape == (6, 5) and np.all(status == 0)
    for k in range(6):
        row, st = sweep.sample(k)
        np.testing.assert_array_equal(row, values[k])
    one, _ = sweep.run(threads=1)
    np.testing.assert_array_equal(one, values)
    assert np.all((values[:, 0] >= 5) & (values[:, 0] <= 7))


def test_bad_specification():
    with pytest.raises(kd.ParseError) as why:
        kd.Sweep('{"vary": {"R_9": {"grid": [1]}}}', "mine.json")
    assert "mine.json" in str(why.value) and "R_9" in str(why.value)
    with pytest.raises(ValueError):
        kd.Sweep('{"samples": 2}').sample(5)
