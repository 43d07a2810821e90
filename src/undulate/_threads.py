"""BLAS threads for work made of many small matrix products.

NumPy's BLAS (OpenBLAS in the wheels) starts a worker thread per core for a product of
any size and keeps the workers spinning for a while after it returns. Where the products
are small (a few hundred rows) and alternate with compiled single-threaded kernels, the
spinning workers take the cores those kernels run on: on a 2-core machine the K fit of a
Tierpsy recording ran 0.60 s with one BLAS thread against 0.9-1.2 s with two (the
compiled kernels themselves 7x slower), the same K to 1e-10. :func:`single_threaded_blas`
runs such a function with one BLAS thread and gives the caller's setting back after.
"""

from __future__ import annotations

import functools


def single_threaded_blas(function):
    """Decorator: call ``function`` with the BLAS (and LAPACK) library limited to one
    thread (threadpoolctl), the previous limit restored on return or error."""

    @functools.wraps(function)
    def limited(*args, **kwargs):
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1, user_api="blas"):
            return function(*args, **kwargs)

    return limited
