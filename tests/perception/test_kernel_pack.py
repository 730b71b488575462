"""kernel_tools.pack and put_rows: many tables in one kernel argument, outputs in one array."""

import numpy as np

from perception.kernel_tools import pack, put_rows, unpack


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
