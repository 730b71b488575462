"""kernel_tools.pack, carve and put_rows: many tables in one kernel argument, work arrays and
outputs in one array."""

import numpy as np

from perception.kernel_tools import carve, pack, put_rows, unpack


def test_packed_tables_come_back_with_their_shapes():
    tables = (np.arange(6.0).reshape(2, 3), [1.5, 2.5], np.array([[7]], dtype=np.int64))
    flat = pack(tables)
    assert flat.dtype == np.float64 and flat.ndim == 1
    np.testing.assert_array_equal(unpack(flat, np.int64(0)), tables[0])
    np.testing.assert_array_equal(unpack(flat, np.int64(1)), [[1.5, 2.5]])
    np.testing.assert_array_equal(unpack(flat, np.int64(2)), [[7.0]])


def test_rows_are_copied_one_after_another():
    out = np.zeros(8)
    a = np.arange(9.0).reshape(3, 3)
    at = put_rows(out, np.int64(1), a, np.int64(2), np.int64(2))
    assert at == 5
    np.testing.assert_array_equal(out, [0, 0, 1, 3, 4, 0, 0, 0])


def test_carved_arrays_are_views_one_after_another():
    flat = np.zeros(10)
    a, at = carve(flat, np.int64(1), np.int64(2), np.int64(3))
    b, end = carve(flat, at, np.int64(1), np.int64(2))
    assert a.shape == (2, 3) and at == 7 and b.shape == (1, 2) and end == 9
    a[1, 2], b[0, 0] = 5.0, 6.0
    np.testing.assert_array_equal(flat, [0, 0, 0, 0, 0, 0, 5, 6, 0, 0])
