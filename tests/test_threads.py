"""One BLAS thread inside the functions made of small products, the caller's limit after."""

from __future__ import annotations

import pytest

threadpoolctl = pytest.importorskip("threadpoolctl")

from undulate._threads import single_threaded_blas  # noqa: E402


def _blas_threads():
    return [p["num_threads"] for p in threadpoolctl.threadpool_info() if p["user_api"] == "blas"]


def test_one_blas_thread_inside_and_the_callers_limit_after():
    import numpy as np

    np.ones((2, 2)) @ np.ones((2, 2))  # BLAS loaded
    before = _blas_threads()
    inside = single_threaded_blas(_blas_threads)()
    assert inside and all(n == 1 for n in inside)
    assert _blas_threads() == before


def test_the_limit_is_restored_after_an_error():
    before = _blas_threads()

    @single_threaded_blas
    def fails():
        raise ValueError("boom")

    with pytest.raises(ValueError, match="boom"):
        fails()
    assert _blas_threads() == before
