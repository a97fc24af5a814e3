"""Lazy Theta*: any-angle path planning on an 8-connected grid (Nash, Koenig & Tovey, "Lazy
Theta*: Any-Angle Path Planning and Path Length Analysis in 3D", AAAI 2010; Theta*: Daniel et al.,
JAIR 2010).

Like A*, but a vertex may take its parent's parent as its own parent when the two see each other,
so paths bend at any angle, at obstacle corners only. The lazy variant checks line of sight once
per expansion instead of once per neighbour. Line of sight is the conservative supercover of the
segment between cell centres (a segment through a cell corner needs both side cells free), so a
path never crosses a blocked cell. Pure Python on flat lists + heapq; the grid is a boolean numpy
array ``blocked[row, col]``.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

_SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]


def line_of_sight(blocked: list[bool], nx: int, a: Cell, b: Cell) -> bool:
    """True if the supercover of the segment between the centres of ``a`` and ``b`` (row, col)
    is free; at an exact corner crossing both side cells must be free."""
    r, c = a
    r1, c1 = b
    dr, dc = r1 - r, c1 - c
    sr = 1 if dr > 0 else -1
    sc = 1 if dc > 0 else -1
    dr, dc = abs(dr), abs(dc)
    ir = ic = 0
    while ir < dr or ic < dc:
        decision = (1 + 2 * ic) * dr - (1 + 2 * ir) * dc
        if decision == 0:  # through a corner: both side cells, then the diagonal one
            if blocked[(r + sr) * nx + c] or blocked[r * nx + c + sc]:
                return False
            r += sr
            c += sc
            ir += 1
            ic += 1
        elif decision < 0:
            c += sc
            ic += 1
        else:
            r += sr
            ir += 1
        if blocked[r * nx + c]:
            return False
    return True


def supercover(a: Cell, b: Cell) -> list[Cell]:
    """Every cell :func:`line_of_sight` examines between ``a`` and ``b`` (for tests, display)."""
    r, c = a
    r1, c1 = b
    dr, dc = r1 - r, c1 - c
    sr = 1 if dr > 0 else -1
    sc = 1 if dc > 0 else -1
    dr, dc = abs(dr), abs(dc)
    ir = ic = 0
    out = [a]
    while ir < dr or ic < dc:
        decision = (1 + 2 * ic) * dr - (1 + 2 * ir) * dc
        if decision == 0:
            out += [(r + sr, c), (r, c + sc)]
            r, c, ir, ic = r + sr, c + sc, ir + 1, ic + 1
        elif decision < 0:
            c, ic = c + sc, ic + 1
        else:
            r, ir = r + sr, ir + 1
        out.append((r, c))
    return out


def theta_star(blocked: np.ndarray, start: Cell, goal: Cell,
               weight: float = 1.0) -> list[Cell] | None:
    """Cells (row, col) of an any-angle path from ``start`` to ``goal`` on the free cells of
    ``blocked``, each consecutive pair in line of sight; ``None`` if there is none. Costs are in
    cells (multiply by the resolution for metres). A heuristic ``weight`` above 1 trades
    optimality (the path is at most ``weight`` times the shortest) for fewer expansions."""
    ny, nx = blocked.shape
    for name, (r, c) in (("start", start), ("goal", goal)):
        if not (0 <= r < ny and 0 <= c < nx):
            raise ValueError(f"{name} cell {(r, c)} is outside the {ny}x{nx} grid")
    flat: list[bool] = blocked.ravel().tolist()
    s = start[0] * nx + start[1]
    t = goal[0] * nx + goal[1]
    if flat[s] or flat[t]:
        return None
    if s == t:
        return [start]
    if line_of_sight(flat, nx, start, goal):  # the straight line is free: nothing to search
        return [start, goal]
    gr, gc = goal
    inf = math.inf
    g: dict[int, float] = {s: 0.0}
    parent: dict[int, int] = {s: s}
    closed: set[int] = set()
    heap: list[tuple[float, int]] = [(math.hypot(start[0] - gr, start[1] - gc), s)]
    moves = ((-1, 0, 1.0), (1, 0, 1.0), (0, -1, 1.0), (0, 1, 1.0),
             (-1, -1, _SQRT2), (-1, 1, _SQRT2), (1, -1, _SQRT2), (1, 1, _SQRT2))

    while heap:
        _, u = heapq.heappop(heap)
        if u in closed:
            continue
        ur, uc = divmod(u, nx)
        p = parent[u]
        if p != u and not line_of_sight(flat, nx, divmod(p, nx), (ur, uc)):
            # Lazy Theta*'s SetVertex: fall back to the best closed neighbour
            best, best_p = inf, u
            for dr, dc, cost in moves:
                vr, vc = ur + dr, uc + dc
                if 0 <= vr < ny and 0 <= vc < nx:
                    v = vr * nx + vc
                    if v in closed and g[v] + cost < best and _step_ok(flat, nx, ur, uc, dr, dc):
                        best, best_p = g[v] + cost, v
            g[u], parent[u] = best, best_p
        if u == t:
            break
        closed.add(u)
        pu = parent[u]
        gpu = g[pu]
        pr, pc = divmod(pu, nx)
        for dr, dc, _cost in moves:
            vr, vc = ur + dr, uc + dc
            if not (0 <= vr < ny and 0 <= vc < nx):
                continue
            v = vr * nx + vc
            if flat[v] or v in closed or not _step_ok(flat, nx, ur, uc, dr, dc):
                continue
            nv = gpu + math.hypot(pr - vr, pc - vc)  # lazily assume sight from parent(u)
            if nv < g.get(v, inf):
                g[v] = nv
                parent[v] = pu
                heapq.heappush(heap, (nv + weight * math.hypot(vr - gr, vc - gc), v))
    else:
        return None
    path = [t]
    while path[-1] != s:
        path.append(parent[path[-1]])
    path.reverse()
    return [divmod(v, nx) for v in path]


def shortcut(blocked: np.ndarray, cells: list[Cell]) -> list[Cell]:
    """Greedy string pulling: from each kept vertex jump to the farthest one in line of sight.
    Recovers most of what a heuristic ``weight`` above 1 gives away; the result is never longer."""
    if len(cells) <= 2:
        return list(cells)
    nx = blocked.shape[1]
    flat: list[bool] = blocked.ravel().tolist()
    out = [cells[0]]
    i = 0
    while i < len(cells) - 1:
        j = len(cells) - 1
        while j > i + 1 and not line_of_sight(flat, nx, cells[i], cells[j]):
            j -= 1
        out.append(cells[j])
        i = j
    return out


def _step_ok(flat: list[bool], nx: int, r: int, c: int, dr: int, dc: int) -> bool:
    """A diagonal step may not cut a blocked corner."""
    if dr == 0 or dc == 0:
        return True
    return not flat[(r + dr) * nx + c] and not flat[r * nx + c + dc]


def path_length(points: list[tuple[float, float]]) -> float:
    """Length of a polyline [m]."""
    return sum(math.dist(a, b) for a, b in zip(points, points[1:], strict=False))
