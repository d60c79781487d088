"""Encoder fault injection (parloco_gen.faults): each fault does what its spec says to the
readings and the ground-truth masks, on smooth synthetic joints whose values are known."""
from __future__ import annotations

import math

import numpy as np
import pytest

from parloco_gen.faults import (
    ONSET_THRESHOLD,
    BiasStep,
    DroppedReading,
    StuckEncoder,
    WhiteNoise,
    inject,
)

T = 1000


@pytest.fixture(scope="module")
def truth():
    """(T, 4, 3): joint j of leg l moves as 0.3 sin(2 pi t / 1 s + l + j) at 1 kHz."""
    t = np.arange(T) * 1e-3
    phase = np.arange(4)[:, None] + np.arange(3)[None, :]
    return 0.3 * np.sin(2 * np.pi * t[:, None, None] + phase)


def test_no_fault_gives_the_truth_and_clean_masks(truth):
    out = inject(truth, [])
    np.testing.assert_array_equal(out.readings, truth)
    assert np.all(out.sensor_ok) and not np.any(out.faulty) and not np.any(out.affected)
    assert out.onsets == () and out.noise_sigma == 0.0
    with pytest.raises(ValueError):
        out.readings[0, 0, 0] = 1.0


def test_white_noise_has_its_sigma_from_its_start_and_follows_the_seed(truth):
    out = inject(truth, WhiteNoise(1e-4, start=200), seed=7)
    noise = out.readings - truth
    assert np.all(noise[:200] == 0.0)
    assert np.std(noise[200:]) == pytest.approx(1e-4, rel=0.03)
    assert abs(np.mean(noise[200:])) < 1e-5
    assert not np.any(out.faulty) and not np.any(out.affected) and out.onsets == (200,)
    assert np.array_equal(inject(truth, WhiteNoise(1e-4, start=200), seed=7).readings, out.readings)
    assert not np.array_equal(inject(truth, WhiteNoise(1e-4, start=200), seed=8).readings, out.readings)
    two = inject(truth, [WhiteNoise(3e-4), WhiteNoise(4e-4)], seed=1)
    assert two.noise_sigma == pytest.approx(5e-4)
    assert np.std(two.readings - truth) == pytest.approx(5e-4, rel=0.03)


def test_bias_step_adds_its_bias_to_one_reading_from_its_start(truth):
    out = inject(truth, [WhiteNoise(1e-4), BiasStep(leg=2, joint=1, start=300, bias=0.05)], seed=3)
    clean = inject(truth, WhiteNoise(1e-4), seed=3).readings
    difference = out.readings - clean
    np.testing.assert_allclose(difference[300:, 2, 1], 0.05, rtol=0, atol=1e-15)
    difference[300:, 2, 1] = 0.0
    assert np.all(difference == 0.0)
    expected = np.zeros(truth.shape, dtype=bool)
    expected[300:, 2, 1] = True
    np.testing.assert_array_equal(out.faulty, expected)
    np.testing.assert_array_equal(out.affected, expected)
    assert out.onsets == (0, 300) and np.all(out.sensor_ok)


def test_stuck_encoder_holds_its_value_and_its_onset_is_when_it_is_005_rad_off(truth):
    out = inject(truth, StuckEncoder(leg=0, joint=0, start=100))
    held = truth[100, 0, 0]
    np.testing.assert_array_equal(out.readings[100:, 0, 0], held)
    np.testing.assert_array_equal(out.readings[:100], truth[:100])
    off = np.abs(held - truth[:, 0, 0])
    onset = out.onsets[0]
    assert onset > 100 and off[onset] >= ONSET_THRESHOLD and np.all(off[100:onset] < ONSET_THRESHOLD)
    # analytically: 0.3 sin(2 pi t) rises 0.05 above its value at t = 0.1 s at t = t_off
    t_off = math.asin(math.sin(0.2 * math.pi) + 0.05 / 0.3) / (2 * math.pi)
    assert onset == math.ceil(t_off * 1000)
    assert not out.faulty[100, 0, 0] and np.all(out.faulty[101:, 0, 0])  # reads right at its start
    assert np.all(out.affected[100:, 0, 0]) and out.faulty.sum() == T - 101


def test_stuck_encoder_that_never_drifts_005_rad_has_no_onset():
    still = np.zeros((50, 3, 3))
    still[:, 1, 2] = np.linspace(0, 0.01, 50)
    out = inject(still, StuckEncoder(1, 2, 10))
    assert out.onsets == (None,) and out.faulty[11:, 1, 2].all()
    assert inject(still, StuckEncoder(1, 2, 80)).onsets == (None,)  # starts after the log


def test_dropped_reading_is_nan_and_not_ok_over_its_window(truth):
    out = inject(truth, DroppedReading(leg=3, joint=2, start=400, stop=450))
    assert np.all(np.isnan(out.readings[400:450, 3, 2])) and not np.any(out.sensor_ok[400:450, 3, 2])
    assert np.isnan(out.readings).sum() == 50 and (~out.sensor_ok).sum() == 50
    np.testing.assert_array_equal(out.readings[450:, 3, 2], truth[450:, 3, 2])
    assert not np.any(out.faulty) and out.affected.sum() == 50 and out.onsets == (400,)
    forever = inject(truth, DroppedReading(3, 2, 900))
    assert (~forever.sensor_ok).sum() == 100


def test_second_fault_while_the_first_is_active_and_on_the_same_joint(truth):
    faults = [BiasStep(1, 1, 200, -0.08), StuckEncoder(2, 0, 300), DroppedReading(1, 1, 600, 700)]
    out = inject(truth, faults)
    np.testing.assert_allclose(out.readings[200:600, 1, 1], truth[200:600, 1, 1] - 0.08, atol=1e-15)
    np.testing.assert_array_equal(out.readings[300:, 2, 0], truth[300, 2, 0])
    assert out.faults == tuple(faults) and out.onsets[0] == 200 and out.onsets[2] == 600
    assert not np.any(out.faulty[600:700, 1, 1]) and np.all(out.faulty[700:, 1, 1])
    # a stuck encoder on a biased joint holds the biased value
    same = inject(truth, [BiasStep(0, 2, 10, 0.1), StuckEncoder(0, 2, 50)])
    np.testing.assert_allclose(same.readings[50:, 0, 2], truth[50, 0, 2] + 0.1, atol=1e-15)


def test_bad_specs_and_inputs_raise_value_error(truth):
    for make in (lambda: StuckEncoder(-1, 0, 0), lambda: StuckEncoder(0, 3, 0),
                 lambda: BiasStep(0, 0, 1.5, 0.1), lambda: BiasStep(0, 0, 0, math.nan),
                 lambda: WhiteNoise(-1e-3), lambda: WhiteNoise(math.nan),
                 lambda: DroppedReading(0, 0, 10, 10), lambda: StuckEncoder(True, 0, 0)):
        with pytest.raises(ValueError):
            make()
    with pytest.raises(ValueError, match="leg must be < 4"):
        inject(truth, StuckEncoder(4, 0, 0))
    with pytest.raises(ValueError, match="shape"):
        inject(truth[0], [])
    bad = truth.copy()
    bad[5, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        inject(bad, [])
    with pytest.raises(ValueError, match="faults must be"):
        inject(truth, ["stuck"])
    with pytest.raises(ValueError, match="seed"):
        inject(truth, [], seed=-1)
