import math

import numpy as np
import pytest

from marine_common.finite import all_finite


@pytest.mark.parametrize("shape", [(3,), (3, 2), (2, 2, 3)])
def test_finite_arrays_of_any_shape_pass(shape):
    assert all_finite(np.arange(math.prod(shape), dtype=float).reshape(shape))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("shape", [(3,), (3, 2)])
def test_one_non_finite_entry_anywhere_fails(bad, shape):
    for index in np.ndindex(*shape):
        values = np.ones(shape)
        values[index] = bad
        assert not all_finite(values), (bad, index)


def test_the_largest_doubles_are_finite_and_an_empty_array_passes():
    assert all_finite(np.array([np.finfo(float).max, -np.finfo(float).max, 5e-324]))
    assert all_finite(np.empty(0))


def test_it_agrees_with_numpy_on_a_strided_view():
    values = np.arange(12.0).reshape(3, 4)
    values[1, 2] = math.nan
    view = values[:, ::2]  # not contiguous: holds the nan
    assert all_finite(view) == bool(np.all(np.isfinite(view))) is False
    assert all_finite(values[:, 1::2]) == bool(np.all(np.isfinite(values[:, 1::2]))) is True


def test_plain_floats_are_checked_alike():
    assert all_finite((1.0, -2.5, 0.0)) and all_finite([]) and all_finite(iter([3.0]))
    for bad in (math.nan, math.inf, -math.inf):
        assert not all_finite((1.0, bad, 2.0)) and not all_finite([bad])
