"""Numba kernels of the triangulation: Lawson flips with the cocircular tie-break, point location.

Shapes: points ``x[n], y[n]``; triangles ``tri[nt, 3]`` (CCW); ``nbr[nt, 3]`` with ``nbr[t, k]``
the triangle across the edge opposite vertex ``tri[t, k]`` (-1 on the border); border vertices
``hull[nh]`` in CCW order.  NumPy twins are in :mod:`aerotsd.interp.reference`.

``error_model="numpy"`` throughout: divisions do not test for zero (the inputs are validated and
every divisor is non-degenerate geometry), which lets LLVM optimise the loops (2-3x on 760).
"""

from __future__ import annotations

import numba
import numpy as np

# Region kinds of a located target (akima.md section 2.1(e)).
INSIDE, RECTANGLE, WEDGE = 0, 1, 2


@numba.njit(cache=True, error_model="numpy", inline="always")
def orient(ax, ay, bx, by, cx, cy):
    """Twice the signed area of triangle abc (> 0 when counter-clockwise)."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@numba.njit(cache=True, error_model="numpy")
def incircle(ax, ay, bx, by, cx, cy, dx, dy):
    """In-circle determinant of d against CCW triangle abc, and its magnitude bound.

    det > 0 iff d is strictly inside the circumcircle.  ``perm`` is the sum of the absolute
    values of the terms of the determinant, so ``|det| <= tol * perm`` means "cocircular to
    within rounding" independently of translation and scale.
    """
    adx = ax - dx
    ady = ay - dy
    bdx = bx - dx
    bdy = by - dy
    cdx = cx - dx
    cdy = cy - dy
    alift = adx * adx + ady * ady
    blift = bdx * bdx + bdy * bdy
    clift = cdx * cdx + cdy * cdy
    det = (alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy)
           + clift * (adx * bdy - bdx * ady))
    perm = (alift * (abs(bdx * cdy) + abs(cdx * bdy)) + blift * (abs(cdx * ady) + abs(adx * cdy))
            + clift * (abs(adx * bdy) + abs(bdx * ady)))
    return det, perm


@numba.njit(cache=True, error_model="numpy")
def lawson_flip(x, y, rank, tri, nbr, tol, max_flips):
    """Flip edges in place until every edge is Delaunay, ties decided by ``rank``.

    An edge bc shared by triangles abc and dcb is flipped to ad when d is inside the circle abc
    by more than ``tol`` (relative), or, when the four points are cocircular to within ``tol``,
    when the lexicographically smallest of a, b, c, d (smallest ``rank``) is a or d: the diagonal
    through the smallest vertex wins.  Sequential by nature (each flip changes its neighbours),
    so not parallel.  Returns the number of flips, or -1 if ``max_flips`` was exceeded.
    """
    nt = tri.shape[0]
    stack = np.empty((3 * nt, 2), dtype=np.int64)
    queued = np.zeros((nt, 3), dtype=np.bool_)
    top = 0
    for t in range(nt):
        for k in range(3):
            if nbr[t, k] > t:
                stack[top, 0] = t
                stack[top, 1] = k
                queued[t, k] = True
                top += 1
    flips = 0
    while top > 0:
        top -= 1
        t = stack[top, 0]
        k = stack[top, 1]
        queued[t, k] = False
        nb = nbr[t, k]
        if nb < 0:
            continue
        kk = -1
        for j in range(3):
            if nbr[nb, j] == t:
                kk = j
        if kk < 0:
            continue
        a = tri[t, k]
        b = tri[t, (k + 1) % 3]
        c = tri[t, (k + 2) % 3]
        d = tri[nb, kk]
        det, perm = incircle(x[a], y[a], x[b], y[b], x[c], y[c], x[d], y[d])
        if det > tol * perm:
            flip = True
        elif det >= -tol * perm:
            flip = min(rank[a], rank[d]) < min(rank[b], rank[c])
        else:
            flip = False
        if not flip:
            continue
        # The new triangles abd and adc must both be proper (convex quadrilateral).
        o1 = orient(x[a], y[a], x[b], y[b], x[d], y[d])
        o2 = orient(x[a], y[a], x[d], y[d], x[c], y[c])
        if o1 <= 0.0 or o2 <= 0.0:
            continue
        t_bd = nbr[nb, (kk + 1) % 3]
        t_dc = nbr[nb, (kk + 2) % 3]
        t_ca = nbr[t, (k + 1) % 3]
        t_ab = nbr[t, (k + 2) % 3]
        tri[t, 0] = a
        tri[t, 1] = b
        tri[t, 2] = d
        nbr[t, 0] = t_bd
        nbr[t, 1] = nb
        nbr[t, 2] = t_ab
        tri[nb, 0] = a
        tri[nb, 1] = d
        tri[nb, 2] = c
        nbr[nb, 0] = t_dc
        nbr[nb, 1] = t_ca
        nbr[nb, 2] = t
        if t_bd >= 0:
            for j in range(3):
                if nbr[t_bd, j] == nb:
                    nbr[t_bd, j] = t
        if t_ca >= 0:
            for j in range(3):
                if nbr[t_ca, j] == t:
                    nbr[t_ca, j] = nb
        for q in range(4):
            tt = t if q < 2 else nb
            jj = (0, 2, 0, 1)[q]
            if not queued[tt, jj]:
                queued[tt, jj] = True
                stack[top, 0] = tt
                stack[top, 1] = jj
                top += 1
        flips += 1
        if flips > max_flips:
            return -1
    return flips


@numba.njit(cache=True, error_model="numpy")
def nearest_border_feature(x, y, hull, px, py):
    """Region of a point outside the hull: the nearest border segment or vertex.

    For a convex border this is exactly Akima's partition of the exterior into semi-infinite
    rectangles (nearest point inside segment k: ``(RECTANGLE, k)``) and wedges (nearest point
    is vertex ``hull[k]``: ``(WEDGE, k)``), akima.md section 2.1(e).
    """
    nh = hull.shape[0]
    best = np.inf
    kind = WEDGE
    index = 0
    for k in range(nh):
        b1 = hull[k]
        b2 = hull[(k + 1) % nh]
        ex = x[b2] - x[b1]
        ey = y[b2] - y[b1]
        rx = px - x[b1]
        ry = py - y[b1]
        l2 = ex * ex + ey * ey
        s = (rx * ex + ry * ey) / l2
        if s <= 0.0:
            d2 = rx * rx + ry * ry
            kd, idx = WEDGE, k
        elif s >= 1.0:
            qx = px - x[b2]
            qy = py - y[b2]
            d2 = qx * qx + qy * qy
            kd, idx = WEDGE, (k + 1) % nh
        else:
            cr = rx * ey - ry * ex
            d2 = cr * cr / l2
            kd, idx = RECTANGLE, k
        if d2 < best:
            best = d2
            kind = kd
            index = idx
    return kind, index


@numba.njit(parallel=True, cache=True, error_model="numpy")
def locate(x, y, tri, hull, cell_start, cell_tris, grid, xt, yt, tol, kind, index):
    """Region of every target, written into ``kind[m]`` and ``index[m]``.

    ``grid = (x0, y0, hx, hy, nbx, nby)`` describes the bucket grid whose cell ``c`` lists the
    triangles ``cell_tris[cell_start[c]:cell_start[c + 1]]`` overlapping it.  A target is inside
    triangle t when its smallest barycentric coordinate is >= -tol; among candidates the one with
    the largest smallest coordinate wins (ties: lowest triangle index).  Otherwise the nearest
    border feature gives the extrapolation region.
    """
    x0, y0, hx, hy, nbx_f, nby_f = grid[0], grid[1], grid[2], grid[3], grid[4], grid[5]
    nbx = int(nbx_f)
    nby = int(nby_f)
    for it in numba.prange(xt.shape[0]):
        px = xt[it]
        py = yt[it]
        ix = int(np.floor((px - x0) / hx))
        iy = int(np.floor((py - y0) / hy))
        ix = min(max(ix, 0), nbx - 1)
        iy = min(max(iy, 0), nby - 1)
        cell = iy * nbx + ix
        best = -np.inf
        bt = -1
        for q in range(cell_start[cell], cell_start[cell + 1]):
            t = cell_tris[q]
            i1 = tri[t, 0]
            i2 = tri[t, 1]
            i3 = tri[t, 2]
            area = orient(x[i1], y[i1], x[i2], y[i2], x[i3], y[i3])
            l1 = orient(px, py, x[i2], y[i2], x[i3], y[i3]) / area
            l2 = orient(x[i1], y[i1], px, py, x[i3], y[i3]) / area
            l3 = orient(x[i1], y[i1], x[i2], y[i2], px, py) / area
            lm = min(l1, min(l2, l3))
            if lm > best:
                best = lm
                bt = t
        if bt >= 0 and best >= -tol:
            kind[it] = INSIDE
            index[it] = bt
        else:
            kd, idx = nearest_border_feature(x, y, hull, px, py)
            kind[it] = kd
            index[it] = idx
