"""What start-up no longer imports gives the same numbers (issue 22): the disk cache of computed
results, the catenary start from it, the time series' columns from their numpy buffers, the
element-end scatter without scipy.sparse."""
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from rthmt_mj.diskcache import cached


def test_a_cached_result_is_computed_once_and_read_back_and_a_damaged_one_again(tmp_path):
    calls = []

    def compute():
        calls.append(1)
        return [0.1, 1 / 3, 1e-300]

    assert cached(tmp_path, "k", compute) == [0.1, 1 / 3, 1e-300]
    assert cached(tmp_path, "k", compute) == [0.1, 1 / 3, 1e-300] and len(calls) == 1
    next(tmp_path.glob("*.json")).write_text("{not json")
    assert cached(tmp_path, "k", compute) == [0.1, 1 / 3, 1e-300] and len(calls) == 2
    assert cached(None, "k", compute) == [0.1, 1 / 3, 1e-300] and len(calls) == 3  # off
    long_key = "x" * 500  # hashed into the file name, the key kept inside
    assert cached(tmp_path, long_key, lambda: 7) == 7
    assert cached(tmp_path, long_key, lambda: 8) == 7


def test_the_catenary_from_the_cache_is_the_solved_one_bit_for_bit(tmp_path, monkeypatch):
    from rthmt_mj.fem.catenary import solve_catenary

    monkeypatch.setenv("RTHMT_CATENARY_CACHE", "off")
    fresh = solve_catenary(800.0, 150.0, 900.0, 1200.0, 5e8)
    monkeypatch.setenv("RTHMT_CATENARY_CACHE", str(tmp_path))
    first = solve_catenary(800.0, 150.0, 900.0, 1200.0, 5e8)  # solves and writes
    second = solve_catenary(800.0, 150.0, 900.0, 1200.0, 5e8)  # reads
    assert len(list(tmp_path.glob("*.json"))) == 1
    assert first == fresh and second == fresh
    next(tmp_path.glob("*.json")).write_text('{"key": 1, "value": "damaged"}')
    assert solve_catenary(800.0, 150.0, 900.0, 1200.0, 5e8) == fresh


def test_time_series_columns_are_the_values_pyarrow_converts(tmp_path):
    from rthmt_mj.record.timeseries import TimeSeriesWriter, read_timeseries

    channels = {"t_s": "f8", "n": "i4", "bits": "u2", "flag": "u1", "ok": "?"}
    rows = [(0.001 * k, -k, 65535 - k, k % 2, bool(k % 3)) for k in range(7)]
    w = TimeSeriesWriter(tmp_path, channels)
    for row in rows:
        w.append(row)
    w.close()
    got = read_timeseries(tmp_path)
    expected = pa.table({name: np.asarray(col, dtype=dtype) for (name, dtype), col
                         in zip(channels.items(), zip(*rows))})
    assert got.equals(expected)
    assert pq.read_table(next(tmp_path.glob("part-*.parquet"))).schema.equals(expected.schema)


def test_the_element_end_scatter_is_the_sparse_products_bits():
    from rthmt_mj.fem.model import EndScatter

    rng = np.random.default_rng(3)
    nodes = rng.permutation(40)[:30]
    values = rng.normal(size=30)
    dense = np.zeros((40, 30))
    dense[nodes, np.arange(30)] = 1.0
    assert (EndScatter(nodes, 40) @ values).tobytes() == (dense @ values).tobytes()
