"""What segment() accepts: float32 and float64, (N, >= 3), any row stride, structured arrays; a
float32 x, y, z layout read in place; bad input as clear Python exceptions; NaN rows and empty
arrays as in C++."""

import numpy as np
import pytest

import plane_ground as pg


def reference(points):
    return pg.segment(np.ascontiguousarray(points[:, :3], dtype=np.float32)).labels


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("columns", [3, 4, 6])
@pytest.mark.parametrize("order", ["C", "F"])
def test_dtype_shape_and_order_give_the_same_labels(street, dtype, columns, order):
    extra = np.arange(street.shape[0] * (columns - 3), dtype=np.float64).reshape(street.shape[0], -1)
    points = np.asarray(np.concatenate([street, extra], axis=1), dtype=dtype, order=order)
    np.testing.assert_array_equal(pg.segment(points).labels, reference(street))


def test_every_other_row_and_reversed_rows(street):
    wide = np.concatenate([street, street], axis=0)
    np.testing.assert_array_equal(pg.segment(wide[::2]).labels, reference(wide[::2]))
    np.testing.assert_array_equal(pg.segment(street[::-1]).labels, reference(street[::-1]))


def test_float32_rows_are_read_in_place(street):
    xyzi = np.concatenate([street, np.ones((street.shape[0], 1), np.float32)], axis=1)
    view = pg.as_points(xyzi)
    assert np.shares_memory(view, xyzi) and view.shape == (street.shape[0], 3)
    every_other = np.concatenate([xyzi, xyzi])[::2]
    assert np.shares_memory(pg.as_points(every_other), every_other)
    # The core reads those very bytes: the address it is handed is the array's.
    for array in (xyzi, every_other):
        view = pg.as_points(array)
        assert pg._plane_ground._address_of(view) == array.__array_interface__["data"][0]
    # A copy where the layout needs one: float64, or x, y, z not side by side.
    assert not np.shares_memory(pg.as_points(street.astype(np.float64)), street)
    fortran = np.asfortranarray(street)
    assert not np.shares_memory(pg.as_points(fortran), fortran)


def structured(points, dtype):
    array = np.zeros(points.shape[0], dtype=dtype)
    for k, axis in enumerate("xyz"):
        array[axis] = points[:, k]
    return array


def test_structured_arrays_as_pypcd4_and_rosbags_give_them(street):
    # x, y, z float32 side by side with other fields (a PointCloud2's usual layout): in place.
    packed = structured(street, [("x", "f4"), ("y", "f4"), ("z", "f4"), ("intensity", "f4"),
                                 ("ring", "u2"), ("t", "u2")])
    assert np.shares_memory(pg.as_points(packed), packed)
    np.testing.assert_array_equal(pg.segment(packed).labels, reference(street))
    # Other layouts are copied: float64 fields, fields apart or out of order.
    for dtype in ([("x", "f8"), ("y", "f8"), ("z", "f8")],
                  [("x", "f4"), ("y", "f4"), ("z", "f4"), ("ring", "u2")],  # 14-byte records
                  [("x", "f4"), ("pad", "f4"), ("y", "f4"), ("z", "f4")],
                  [("z", "f4"), ("y", "f4"), ("x", "f4")]):
        np.testing.assert_array_equal(pg.segment(structured(street, dtype)).labels,
                                      reference(street))


def test_bad_input_raises_clear_exceptions(street):
    with pytest.raises(ValueError, match=r"shape \(N, >= 3\)"):
        pg.segment(street[:, :2])
    with pytest.raises(ValueError, match="shape"):
        pg.segment(street.reshape(-1))
    with pytest.raises(TypeError, match="float32 or float64"):
        pg.segment(street.astype(np.int32))
    with pytest.raises(TypeError, match="missing"):
        pg.segment(np.zeros(3, dtype=[("x", "f4"), ("y", "f4")]))
    with pytest.raises(TypeError, match="no parameter 'sensor_height'"):
        pg.segment(street, sensor_height=1.7)
    with pytest.raises(ValueError, match="sensor_height_m"):
        pg.segment(street, sensor_height_m=float("nan"))


def test_nan_rows_are_never_ground_and_empty_arrays_give_empty_results(street):
    points = street.copy()
    points[::7, 2] = np.nan
    points[3::11, 0] = np.inf
    result = pg.segment(points)
    assert not result.labels[::7].any() and not result.labels[3::11].any()
    finite = np.isfinite(points).all(axis=1)
    assert result.labels[finite].sum() > 0.5 * finite.sum() * 0.5
    empty = pg.segment(np.zeros((0, 3), np.float32))
    assert empty.labels.shape == (0,) and empty.ground_indices.shape == (0,)
    assert empty.nonground_indices.shape == (0,)
