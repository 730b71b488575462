"""kernel_tools.pack: many tables in one kernel argument."""

import numpy as np

from perception.kernel_tools import pack, unpack


def test_packed_tables_come_back_with_their_shapes():
    tables = (np.arange(6.0).reshape(2, 3), [1.5, 2.5], np.array([[7]], dtype=np.int64))
    flat = pack(tables)
    assert flat.dtype == np.float64 and flat.ndim == 1
    np.testing.assert_array_equal(unpack(flat, np.int64(0)), tables[0])
    np.testing.assert_array_equal(unpack(flat, np.int64(1)), [[1.5, 2.5]])
    np.testing.assert_array_equal(unpack(flat, np.int64(2)), [[7.0]])
