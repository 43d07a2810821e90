"""Large bodies: the regularized-Stokeslet mobility applied without storing it, solved
by preconditioned GMRES, with the products summed directly (``direct``: compiled
O(N^2) work, O(N) memory) or by Laplace fast multipole sums (``fmm``: ``fmm3dpy``,
FMM3D of the Flatiron Institute; O(N) work up to the near list).

The FMM product
---------------
The Cortez (2005) regularized Stokeslet ``S_e(r) = [(r^2 + 2 e^2) I + r r^T] / (r^2 +
e^2)^{3/2}`` expands, for ``r >> e``, as::

    S_e = S_0 + (e^2 / 2) (I / r^3 - 3 r r^T / r^5)
              + e^4 (-9/8 I / r^5 + 15/8 r r^T / r^7) + O(e^6 / r^7),

``S_0 = I / r + r r^T / r^3`` the singular Stokeslet; the second term is ``-(e^2 / 2)
grad grad (1 / r)``, the gradient of a Laplace dipole of strength ``(e_j^2 / 2) g_j``.
Both are summed by Laplace FMMs (one call, ``nd`` = 5 densities, gradients on): the
Stokeslet as ``u_i = sum g_i / r + x_i sum g . (x - y) / r^3 - sum y_i g . (x - y) /
r^3`` (charges ``g_i`` and dipoles ``-y_i g`` for each component ``i``, dipoles ``g``
for the shared part), the regularization as the gradient of the dipoles ``e^2 g / 2``.
Pairs closer than ``cutoff`` blob sizes (the largest blob) get the exact remainder
``S_e - S_0 - (e^2 / 2)(I / r^3 - 3 r r^T / r^5)``, summed over a compressed near list
at each product (no matrix stored), and each node its self term ``2 / e``.

Error model: the pairs beyond the cutoff ``R_c = c e`` miss only the ``e^4`` term,
bounded by ``(15/8) e^4 / r^5`` per pair, i.e. ``(15/8) c^-4`` of the singular kernel
at the cutoff. Summed over a surface of node spacing ``h`` this is ``(15/8)(2 pi / 3)
e^4 / (h^2 R_c^3)`` times the largest force, against a product of order ``|g| L / h^2``
(``L`` the body size): a relative error ``~ (e / L) c^-3``; on a filament ``~ c^-4``
over the local logarithm. :func:`near_cutoff` takes ``c = (0.1 / tol)^{1/4}`` (at
least :data:`MIN_CUTOFF`), the filament form with its constant measured, which also
covers surfaces (their ``e / L`` < 0.1). Measured, relative 2-norm error of the
product of random forces against the direct sum (FMM tolerance 1e-12), at cutoffs of
4, 8, 16, 32 blob sizes: a sphere of 2000 nodes 4.3e-4, 2.6e-5, 1.7e-6, 1.0e-7; a
straight filament of 1000 blobs 2.1e-4, 1.1e-5, 4.9e-7, 2.4e-8 (both ~0.1 c^-4). The
operator takes the cutoff for ``tol / 2`` and gives the FMM ``tol``;
``tests/test_hydro_iterative.py`` checks the product within ``tol`` = 1e-6.

Cost
----
Measured on this shared 2-core machine (``nice -n 10 python benchmarks/bench_hydro.py
--sections scaling``), one product of a sphere of N nodes, direct / fmm (s): 0.037 /
0.26 at 2000, 0.26 / 1.26 at 8000, 2.47 / 2.43 at 20000, 5.95 / 7.99 at 40000; fitted
exponents 1.76 (direct) and 1.09 (fmm, close to N log N). The FMM (its near list
~350 pairs per node at 1e-6) only draws level with the compiled direct sum at a few
ten thousand nodes here, so ``direct`` is the default product.

Several right-hand sides
------------------------
The six columns of a resistance (seven for a free swimmer) share one Krylov space:
:func:`block_gmres` builds it from block products, in free space one compiled pass over
the pairs for all the columns (:func:`direct_velocity_columns`). Measured side by side on
a sphere, six columns to 1e-8 (``solve_mobility(..., block=False)`` against the default):
2000 nodes 4.85 s / 153 products per column against 2.28 s / 102; 4000 nodes 26.6 s / 201
against 10.6 s / 150 (2.1x and 2.5x).

Preconditioner
--------------
Restricted additive Schwarz: the nodes grouped into spatially compact blocks (the
leaves of a k-d tree, :data:`BLOCK` nodes), each extended to its :data:`OVERLAP` x
:data:`BLOCK` nearest nodes, whose dense mobilities are LU-factorised once per
geometry and reused for every right-hand side (the six of a resistance, the seven of a
free swimmer). GMRES iterations to 1e-8 (translation; ``bench_hydro.py``): sphere 9,
23, 33, 35 at 500, 2000, 8000, 20000 nodes; a filament at blob / segment 2, 3 to 7
from 500 to 8000 nodes. Plain block Jacobi (no overlap) took 47 on the sphere of 2000
and 201 on a filament of 2000 (a = L/500); the overlap took them to 23 and 7.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..errors import InputError, ParameterError
from . import kernels
from .models import RegularizedStokeslets

#: Products (``direct``: compiled O(N^2) sum; ``fmm``: Laplace FMMs + near list).
PRODUCTS = ("direct", "fmm")
#: Nodes per block of the block-Jacobi preconditioner.
BLOCK = 128
#: Extended block size of the Schwarz preconditioner, in blocks.
OVERLAP = 3.0
#: Smallest near-field cutoff, in blob sizes.
MIN_CUTOFF = 4.0


def fmm_available() -> bool:
    try:
        import fmm3dpy  # noqa: F401
    except ImportError:
        return False
    return True


def near_cutoff(tolerance: float) -> float:
    """Near-field cutoff in blob sizes for a relative product error ``tolerance``:
    ``max(MIN_CUTOFF, (0.1 / tolerance)^{1/4})`` (module docstring)."""
    return max(MIN_CUTOFF, (0.1 / tolerance) ** 0.25)


@njit(cache=True, inline="always")
def _pair_terms(x, i, j, e2):
    """The separation ``r = x_i - x_j`` and the two factors of the regularized Stokeslet
    ``S_e(r) g = a g + b (r . g) r``: ``a = (r^2 + 2 e^2) / (r^2 + e^2)^{3/2}``, ``b =
    1 / (r^2 + e^2)^{3/2}`` (one reciprocal square root)."""
    rx = x[i, 0] - x[j, 0]
    ry = x[i, 1] - x[j, 1]
    rz = x[i, 2] - x[j, 2]
    r2 = rx * rx + ry * ry + rz * rz
    inv = 1.0 / np.sqrt(r2 + e2)
    b = inv * inv * inv
    return rx, ry, rz, (r2 + 2.0 * e2) * b, b


@njit(cache=True, parallel=True, fastmath=True)
def direct_velocity(x, g, eps, out):
    """``out_i = sum_j S_e_j(x_i - x_j) g_j`` (``8 pi mu`` times the velocity of the
    forces ``g`` on the fluid), O(N^2) work; the same sum as
    :func:`~undulate.hydro.kernels.stokeslet_velocity` at the nodes, with one
    reciprocal square root per pair instead of a power."""
    n = x.shape[0]
    e2 = eps * eps
    for i in prange(n):
        ux = 0.0
        uy = 0.0
        uz = 0.0
        for j in range(n):
            rx, ry, rz, a, b = _pair_terms(x, i, j, e2[j])
            dot = (rx * g[j, 0] + ry * g[j, 1] + rz * g[j, 2]) * b
            ux += a * g[j, 0] + dot * rx
            uy += a * g[j, 1] + dot * ry
            uz += a * g[j, 2] + dot * rz
        out[i, 0] = ux
        out[i, 1] = uy
        out[i, 2] = uz


@njit(cache=True, parallel=True)
def direct_velocity_columns(x, g, eps, out):
    """:func:`direct_velocity` for ``k`` force sets at once, ``g`` and ``out`` ``(N, 3,
    k)``: each pair's kernel is evaluated once for all the columns (the block product of
    :func:`block_gmres`)."""
    n, k = x.shape[0], g.shape[2]
    e2 = eps * eps
    for i in prange(n):
        acc = np.zeros((3, k))
        for j in range(n):
            rx, ry, rz, a, b = _pair_terms(x, i, j, e2[j])
            for c in range(k):
                dot = (rx * g[j, 0, c] + ry * g[j, 1, c] + rz * g[j, 2, c]) * b
                acc[0, c] += a * g[j, 0, c] + dot * rx
                acc[1, c] += a * g[j, 1, c] + dot * ry
                acc[2, c] += a * g[j, 2, c] + dot * rz
        out[i] = acc


@njit(cache=True, parallel=True)
def near_velocity(x, g, eps, start, neighbour, out):
    """``out_i = (2 / e_i) g_i + sum_{j near i} [S_e - S_0 - (e^2 / 2)(I / r^3 - 3 r
    r^T / r^5)](x_i - x_j) g_j``: the part of the regularized sum that the Laplace
    FMMs (singular Stokeslet and blob dipole, self excluded) do not give, for the near
    list ``neighbour[start[i]:start[i + 1]]`` (compressed rows, self excluded)."""
    n = x.shape[0]
    for i in prange(n):
        s = 2.0 / eps[i]
        ux = s * g[i, 0]
        uy = s * g[i, 1]
        uz = s * g[i, 2]
        for k in range(start[i], start[i + 1]):
            j = neighbour[k]
            rx = x[i, 0] - x[j, 0]
            ry = x[i, 1] - x[j, 1]
            rz = x[i, 2] - x[j, 2]
            r2 = rx * rx + ry * ry + rz * rz
            e2 = eps[j] * eps[j]
            inv_e = 1.0 / np.sqrt(r2 + e2)
            inv_e3 = inv_e * inv_e * inv_e
            inv = 1.0 / np.sqrt(r2)
            inv3 = inv * inv * inv
            inv5 = inv3 * inv * inv
            # identity part and r r^T part of regularized - singular - dipole
            a = (r2 + 2.0 * e2) * inv_e3 - inv - 0.5 * e2 * inv3
            b = inv_e3 - inv3 + 1.5 * e2 * inv5
            dot = b * (rx * g[j, 0] + ry * g[j, 1] + rz * g[j, 2])
            ux += a * g[j, 0] + dot * rx
            uy += a * g[j, 1] + dot * ry
            uz += a * g[j, 2] + dot * rz
        out[i, 0] = ux
        out[i, 1] = uy
        out[i, 2] = uz


class StokesletOperator:
    """``f -> A f`` for regularized Stokeslets at the nodes of ``body`` in ``model``
    (free space, or above the wall z = 0 with each blob's image system: the ``direct``
    product only), without the dense matrix; counts its products in ``products``.
    ``blobs`` (m, one per node) replaces the model's blob sizes where the body mixes
    parts (``body`` then needs only ``nodes`` and ``weights``).

    ``tolerance`` is the relative error asked of an ``fmm`` product (the near cutoff
    follows from it, :func:`near_cutoff`, unless ``cutoff`` in blob sizes is given);
    the ``direct`` product is exact to round-off."""

    def __init__(
        self,
        body,
        model: RegularizedStokeslets,
        product: str = "direct",
        cutoff: float | None = None,
        tolerance: float = 1e-8,
        blobs=None,
    ):
        if not isinstance(model, RegularizedStokeslets):
            raise InputError("the iterative path is for regularized Stokeslets")
        if product not in PRODUCTS:
            raise ParameterError(f"product must be one of {PRODUCTS}, got {product!r}")
        if model.wall and product == "fmm":
            raise InputError(
                "the fmm product is for free space: above a wall use the direct product"
            )
        if product == "fmm" and not fmm_available():
            raise InputError("the fmm product needs fmm3dpy (pip install 'undulate[fast]')")
        # blobs given by the caller for a body of mixed parts (a cell's surface and its
        # flagellum); otherwise the model's, checked against the body's spacing
        self.eps = np.ascontiguousarray(model.blobs(body) if blobs is None else blobs, float)
        self.x = np.ascontiguousarray(body.nodes, dtype=float)
        self.wall = bool(model.wall)
        if self.wall:
            from .models import require_above_wall

            require_above_wall(self.x, "node")
        self.w = np.asarray(body.weights, dtype=float)
        self.mu = model.viscosity
        self.product, self.tolerance = product, tolerance
        self.products = 0
        self.shape = (3 * len(self.w), 3 * len(self.w))
        self.dtype = np.dtype(float)
        if product == "fmm":
            self.cutoff = near_cutoff(0.5 * tolerance) if cutoff is None else float(cutoff)
            self.start, self.neighbour = self._near_list(self.cutoff)

    def _near_list(self, cutoff: float):
        """Compressed rows of the node pairs closer than ``cutoff`` largest blobs."""
        from scipy.spatial import cKDTree

        n = len(self.w)
        pairs = cKDTree(self.x).query_pairs(cutoff * float(self.eps.max()), output_type="ndarray")
        rows = np.concatenate([pairs[:, 0], pairs[:, 1]])
        cols = np.concatenate([pairs[:, 1], pairs[:, 0]])
        order = np.argsort(rows, kind="stable")
        start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=n), out=start[1:])
        return start, np.ascontiguousarray(cols[order], dtype=np.int64)

    @property
    def near_pairs(self) -> int:
        """Ordered pairs in the near list (0 for the direct product)."""
        return int(self.start[-1]) if self.product == "fmm" else 0

    def matvec(self, f):
        self.products += 1
        g = np.ascontiguousarray(-(self.w[:, None] * np.asarray(f, float).reshape(-1, 3)))
        out = np.empty_like(g)
        if self.wall:
            kernels.blake_velocity(self.x, self.x, g, self.eps, out)
        elif self.product == "direct":
            direct_velocity(self.x, g, self.eps, out)
        else:
            out = self._fmm(g)
        return out.ravel() / (8 * np.pi * self.mu)

    def matmat(self, forces):
        """``A F`` for the columns of ``F`` ``(3N, k)``: in free space with the direct
        product one compiled pass for all columns (each pair's kernel once); otherwise
        column by column. Counts ``k`` products."""
        F = np.asarray(forces, float).reshape(len(self.w), 3, -1)
        if self.wall or self.product != "direct":
            return np.column_stack([self.matvec(F[:, :, c].ravel()) for c in range(F.shape[2])])
        self.products += F.shape[2]
        g = np.ascontiguousarray(-(self.w[:, None, None] * F))
        out = np.empty_like(g)
        direct_velocity_columns(self.x, g, self.eps, out)
        return out.reshape(-1, F.shape[2]) / (8 * np.pi * self.mu)

    def _fmm(self, g):
        """``8 pi mu u`` by Laplace FMMs plus the near list (module docstring)."""
        import fmm3dpy

        n = len(g)
        x, gt = self.x.T.copy(), g.T
        uniform = bool(np.all(self.eps == self.eps[0]))
        nd = 4 if uniform else 5  # uniform blobs: the blob dipole is e^2 / 2 times density 3
        charges = np.zeros((nd, n))
        charges[:3] = gt
        dipoles = np.zeros((nd, 3, n))
        dipoles[:3] = -x[:, None, :] * gt[None]  # component i: dipoles -y_i g
        dipoles[3] = gt
        if not uniform:
            dipoles[4] = 0.5 * self.eps**2 * gt
        r = fmm3dpy.lfmm3d(
            eps=self.tolerance, sources=x, charges=charges, dipvec=dipoles, pg=2, nd=nd
        )
        pot, grad = 4 * np.pi * r.pot, 4 * np.pi * r.grad  # fmm3dpy carries 1 / (4 pi)
        blob = 0.5 * self.eps[0] ** 2 * grad[3] if uniform else grad[4]
        out = (pot[:3] + x * pot[3] + blob).T
        near = np.empty_like(g)
        near_velocity(self.x, g, self.eps, self.start, self.neighbour, near)
        return out + near

    def preconditioner(self, block: int = BLOCK, overlap: float = OVERLAP):
        """Restricted additive Schwarz over k-d tree leaves of ``block`` nodes: each
        leaf is extended to the ``overlap * block`` nodes nearest its centroid, the
        dense mobility of the extended set LU-factorised once, and a residual's leaf
        rows taken from the extended solve (``overlap = 1``: plain block Jacobi). A
        LinearOperator, reusable for every right-hand side on the same geometry."""
        from scipy.linalg import lu_factor, lu_solve
        from scipy.sparse.linalg import LinearOperator
        from scipy.spatial import cKDTree

        tree = cKDTree(self.x, leafsize=block)
        order = tree.indices
        size = min(len(order), max(block, round(overlap * block)))
        factors = []
        for i in range(0, len(order), block):
            own = order[i : i + block]
            if size > len(own):
                _, near = tree.query(self.x[own].mean(axis=0), k=size)
                extended = np.concatenate([own, np.setdiff1d(near, own)])[:size]
            else:
                extended = own
            sub = np.empty((3 * len(extended), 3 * len(extended)))
            block_mobility = kernels.blake_mobility if self.wall else kernels.stokeslet_mobility
            block_mobility(self.x[extended], self.w[extended], self.eps[extended], sub)
            rows = (3 * extended[:, None] + np.arange(3)).ravel()
            # double precision: single-precision factors (half the memory) took 36 instead
            # of 23 iterations on a sphere of 2000 nodes; 1.7 GB at 20000 nodes
            factors.append((rows, 3 * len(own), lu_factor(sub / (8 * np.pi * self.mu))))

        def apply(r):
            out = np.empty_like(r)
            for rows, kept, factor in factors:
                out[rows[:kept]] = lu_solve(factor, r[rows])[:kept]
            return out

        return LinearOperator(self.shape, apply)


def block_gmres(op, rhs, preconditioner=None, x0=None, tolerance=1e-8, restart=60, cycles=20):
    """Solve ``A X = B`` for all the columns of ``B`` ``(n, k)`` at once by block GMRES
    (right-preconditioned by ``preconditioner``, any object with ``@``/``matvec``): one
    Krylov space of blocks of k vectors, built by block products (``op.matmat``), block
    Gram-Schmidt (twice) and a QR per block, the least-squares problem of the block
    Hessenberg matrix solved at every step, restarted every ``restart`` blocks. Columns
    whose residual is already below the tolerance are left out (deflation at restart).

    Returns ``(X, iterations)``: the solution and the block iterations (each k products).

    References
    ----------
    Saad, Y. (2003). Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, sec.
    6.12 (block GMRES).
    """
    B = np.asarray(rhs, float)
    X = np.zeros_like(B) if x0 is None else np.array(x0, float)
    norms = np.linalg.norm(B, axis=0)
    norms[norms == 0] = 1.0

    def precondition(V):
        if preconditioner is None:
            return V
        return np.column_stack([preconditioner.matvec(V[:, c]) for c in range(V.shape[1])])

    iterations = 0
    for _ in range(cycles):
        R = B - op.matmat(X)
        active = np.flatnonzero(np.linalg.norm(R, axis=0) / norms > tolerance)
        if not active.size:
            return X, iterations
        V0, S = np.linalg.qr(R[:, active])
        k = len(active)
        basis = [V0]
        H = np.zeros(((restart + 1) * k, restart * k))
        E = np.zeros(((restart + 1) * k, k))
        E[:k] = S
        for j in range(restart):
            W = op.matmat(precondition(basis[j]))
            iterations += 1
            for _pass in range(2):  # block Gram-Schmidt, repeated for orthogonality
                for i, Vi in enumerate(basis):
                    h = Vi.T @ W
                    H[i * k : (i + 1) * k, j * k : (j + 1) * k] += h
                    W = W - Vi @ h
            Q, T = np.linalg.qr(W)
            H[(j + 1) * k : (j + 2) * k, j * k : (j + 1) * k] = T
            basis.append(Q)
            rows, cols = (j + 2) * k, (j + 1) * k
            Y = np.linalg.lstsq(H[:rows, :cols], E[:rows], rcond=None)[0]
            left = np.linalg.norm(E[:rows] - H[:rows, :cols] @ Y, axis=0) / norms[active]
            if left.max() <= tolerance:
                break
        update = np.hstack(basis[: j + 1]) @ Y
        X[:, active] += precondition(update)
    R = B - op.matmat(X)
    if (np.linalg.norm(R, axis=0) / norms).max() > tolerance:
        raise ParameterError(f"block GMRES did not reach {tolerance:g} in {iterations} blocks")
    return X, iterations


@dataclass(frozen=True)
class MobilitySolution:
    """Node forces from GMRES and its counters.

    Attributes
    ----------
    forces : numpy.ndarray
        ``(3N,)`` or ``(3N, k)`` forces per unit weight with ``A f = rhs`` (shaped as
        the right-hand side).
    iterations : tuple
        GMRES iterations (inner steps) for each right-hand side.
    residuals : tuple
        Final relative residual ``|rhs - A f| / |rhs|`` of each right-hand side,
        recomputed with one extra product (1).
    products : int
        Operator products in all (iterations, GMRES's residual checks and the
        recomputed residuals).
    """

    forces: np.ndarray
    iterations: tuple
    residuals: tuple
    products: int


def solve_mobility(
    body,
    model,
    rhs,
    product: str = "direct",
    tolerance: float = 1e-8,
    restart: int = 300,
    x0=None,
    operator: StokesletOperator | None = None,
    preconditioner=None,
    product_tolerance: float = 1e-6,
    block: bool = True,
) -> MobilitySolution:
    """Node forces ``f`` with ``A f = rhs`` (``rhs`` ``(3N,)`` or ``(3N, k)`` velocities)
    by preconditioned GMRES, with its counters (:class:`MobilitySolution`).

    The operator (with its near list) and the block-Jacobi factors are built once and
    shared by the columns; pass ``operator`` and ``preconditioner`` to reuse them across
    calls on the same geometry, and ``x0`` (shaped as ``rhs``, e.g. the previous step's
    forces) as the starting guess. An ``fmm`` product is asked for ``product_tolerance``
    relative accuracy (its product error then sits below the discretisation's, and
    GMRES converges on that fixed operator). Several columns are solved together by
    :func:`block_gmres` (one Krylov space, block products) unless ``block`` is False
    (then one SciPy GMRES per column); ``iterations`` then holds the block iterations for
    every column. Raises if GMRES does not reach ``tolerance`` (relative residual).

    A filament whose blobs overlap many nodes is ill-conditioned beyond this
    preconditioner: a = L / 500 at 2000 segments (blob / segment 6.6) converges in 7
    iterations, at 4000 segments (13) GMRES stalls."""
    from scipy.sparse.linalg import LinearOperator, gmres

    op = operator or StokesletOperator(body, model, product, tolerance=product_tolerance)
    A = LinearOperator(op.shape, op.matvec, dtype=op.dtype)  # no probing product
    M = preconditioner or op.preconditioner()
    b = np.asarray(rhs, float)
    columns = b.reshape(len(b), -1)
    starts = None if x0 is None else np.asarray(x0, float).reshape(columns.shape)
    if block and columns.shape[1] > 1:
        X, blocks = block_gmres(op, columns, M, starts, tolerance, min(restart, 60))
        norms = np.linalg.norm(columns, axis=0)
        left = np.linalg.norm(columns - op.matmat(X), axis=0) / np.where(norms > 0, norms, 1)
        k = columns.shape[1]
        return MobilitySolution(
            X.reshape(b.shape), (blocks,) * k, tuple(map(float, left)), op.products
        )
    out, iterations, residuals = np.empty_like(columns), [], []
    for k in range(columns.shape[1]):
        count = [0]

        def step(_, count=count):
            count[0] += 1

        x, info = gmres(
            A,
            columns[:, k],
            x0=None if starts is None else starts[:, k],
            rtol=tolerance,
            restart=restart,
            maxiter=50,
            M=M,
            callback=step,
            callback_type="pr_norm",
        )
        if info != 0:
            raise ParameterError(f"GMRES did not reach {tolerance:g} in {count[0]} iterations")
        norm = np.linalg.norm(columns[:, k])
        residual = np.linalg.norm(columns[:, k] - A @ x) / norm if norm > 0 else 0.0
        out[:, k] = x
        iterations.append(count[0])
        residuals.append(float(residual))
    return MobilitySolution(out.reshape(b.shape), tuple(iterations), tuple(residuals), op.products)
