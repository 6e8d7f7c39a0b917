"""Sensors as the PLC reads them [C.5, 6.2.7]."""
import math

import pytest

from rthmt_mj.rig.sensors import ForceRing, carriage_encoder_counts, surge_from_counts


def test_carriage_encoder_counts_negative_and_wraps():
    assert carriage_encoder_counts(0.0) == 0
    assert carriage_encoder_counts(-0.001) == 1000
    assert carriage_encoder_counts(+0.001) == 2**32 - 1000
    for surge in (-0.4, -0.0123, 0.0, 0.000001, 0.2, 0.4):
        assert surge_from_counts(carriage_encoder_counts(surge)) == pytest.approx(surge, abs=1e-6)


def _gain(ring: ForceRing, freq_hz: float) -> float:
    ring.reset(0.0)
    out = []
    for i in range(4000):
        out.append(ring.update(math.sin(2 * math.pi * freq_hz * i * 0.001)))
    return max(abs(v) for v in out[2000:])


def test_force_ring_is_a_20_hz_low_pass():
    assert _gain(ForceRing(0.001), 1.0) == pytest.approx(1.0, abs=0.01)
    assert _gain(ForceRing(0.001), 20.0) == pytest.approx(math.sqrt(0.5), abs=0.06)
    assert _gain(ForceRing(0.001), 80.0) < 0.1


def test_force_ring_holds_between_100_hz_samples():
    ring = ForceRing(0.001)
    ring.reset(0.0)
    values = [ring.update(1.0) for _ in range(100)]
    changes = [i for i, (a, b) in enumerate(zip(values, values[1:]), 1) if a != b]
    # a new value every 10 ms, on the 100 Hz sample instants only
    assert changes and all(i % 10 == 0 for i in changes) and len(changes) >= 4
    # and the values are the 20 Hz 4th-order Bessel's step response sampled at 10, 20, 30 ms
    # (0.20, 0.73, 0.98): a ring stuck at 0, or one passing the raw force, fails
    assert values[9] < 0.01
    assert 0.1 < values[15] < 0.4 and 0.6 < values[25] < 0.9 and values[35] > 0.95
    assert values[-1] == pytest.approx(1.0, abs=0.02)


def test_force_ring_filter_from_the_cache_is_the_design_bit_for_bit(tmp_path, monkeypatch):
    from rthmt_mj.rig import sensors

    monkeypatch.setenv("RTHMT_FILTER_CACHE", str(tmp_path))
    fresh = sensors._design(4, 20.0, 0.001)
    first = sensors.design_sos(4, 20.0, 0.001)  # designs and writes
    assert len(list(tmp_path.glob("*.json"))) == 1
    second = sensors.design_sos(4, 20.0, 0.001)  # reads
    assert first == fresh and second == fresh
    next(tmp_path.glob("*.json")).write_text("not json")  # damaged: designed again
    assert sensors.design_sos(4, 20.0, 0.001) == fresh
