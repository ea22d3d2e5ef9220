"""Bodies on the axes: STL meshes, faces, EASY-ROB's Distance Measure, mesh distances.

A robot file lists ``[[bodies]]`` (docs/robot-files.md): a mesh file, the axis it rides
on (0 = the foot, fixed to the robot base; i = the frame after joint i), an offset
``xyz`` [mm] / ``abc`` [deg] relative to that axis frame, and a colour. Meshes are read
with numpy-stl (binary and ASCII STL) the first time they are used.

Units: mm; frames as everywhere (4x4, columns n o a p), in robot base coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._parts import Body
from .errors import ErDvlpError
from .frames import invT, trans

if TYPE_CHECKING:
    from .robot import Robot

__all__ = [
    "Body",
    "DistanceResult",
    "Mesh",
    "body_mesh",
    "body_triangles",
    "distance_measure",
    "load_mesh",
    "mesh_distance",
    "nearest_face",
    "split_offset",
]

Array = NDArray[np.float64]


class BodyError(ErDvlpError, ValueError):
    """A body or its mesh is missing or malformed (names the file)."""


@dataclass(frozen=True)
class Mesh:
    """Triangles ``(M, 3, 3)`` [mm] and the planar faces they make up.

    A face is a set of edge-connected coplanar triangles (a box has six); ``faces[i]``
    holds the indices of its triangles.
    """

    triangles: Array
    faces: tuple[NDArray[np.int64], ...]


def load_mesh(path: str | Path) -> Mesh:
    """Read a binary or ASCII STL file; a missing or unreadable one is a BodyError."""
    p = Path(path)
    if not p.is_file():
        raise BodyError(f"mesh file {p} does not exist")
    try:
        from stl import mesh as stl_mesh
    except ImportError as exc:  # pragma: no cover - a dependency of the project
        raise BodyError("reading STL needs numpy-stl: pip install numpy-stl") from exc
    try:
        m = stl_mesh.Mesh.from_file(str(p))
    except Exception as exc:
        raise BodyError(f"mesh file {p} is not a readable STL file ({exc})") from None
    tri = np.asarray(m.vectors, dtype=np.float64)
    if tri.ndim != 3 or tri.shape[1:] != (3, 3) or tri.shape[0] == 0:
        raise BodyError(f"mesh file {p} holds no triangles")
    if not np.all(np.isfinite(tri)):
        raise BodyError(f"mesh file {p} has NaN or inf coordinates")
    return Mesh(tri, _faces(tri))


def save_mesh(path: str | Path, triangles: ArrayLike, ascii: bool = False) -> None:
    """Write triangles ``(M, 3, 3)`` [mm] as binary (or ASCII) STL."""
    from stl import Mode
    from stl import mesh as stl_mesh

    tri = np.asarray(triangles, dtype=np.float64)
    m = stl_mesh.Mesh(np.zeros(tri.shape[0], dtype=stl_mesh.Mesh.dtype))
    m.vectors[:] = tri
    m.update_normals()
    m.save(str(path), mode=Mode.ASCII if ascii else Mode.BINARY)


def _normals(tri: Array) -> tuple[Array, Array]:
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(n, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = n / area2[:, None]
    return np.nan_to_num(unit), 0.5 * area2


def _faces(tri: Array, tol: float = 1e-6) -> tuple[NDArray[np.int64], ...]:
    """Group edge-connected triangles of one plane into faces (union-find)."""
    n, _ = _normals(tri)
    d = np.einsum("ij,ij->i", n, tri[:, 0])
    parent = list(range(len(tri)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    key = np.round(tri / max(1e-9, tol * (1.0 + np.abs(tri).max())))
    edges: dict[tuple[tuple[float, ...], tuple[float, ...]], int] = {}
    for t in range(len(tri)):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            e = tuple(sorted((tuple(key[t, a]), tuple(key[t, b]))))
            other = edges.get(e)  # type: ignore[arg-type]
            if other is None:
                edges[e] = t  # type: ignore[index]
            elif abs(n[t] @ n[other] - 1.0) < 1e-6 and abs(d[t] - d[other]) < 1e-6 * (
                    1.0 + abs(d[t])):
                parent[find(t)] = find(other)
    groups: dict[int, list[int]] = {}
    for t in range(len(tri)):
        groups.setdefault(find(t), []).append(t)
    return tuple(np.array(g, dtype=np.int64) for g in sorted(groups.values(), key=min))


def body_frame(robot: Robot, body: Body, q: ArrayLike, forward_frames: Array | None = None
               ) -> Array:
    """Base -> body frame at joint values ``q``: the axis frame times the offset."""
    frames = robot.link_frames(q) if forward_frames is None else forward_frames
    axis_frame = np.eye(4) if body.axis == 0 else frames[body.axis]
    return axis_frame @ body.offset


def body_mesh(robot: Robot, body: Body) -> Mesh:
    """The body's mesh, read once per robot."""
    return robot.cached(f"mesh:{body.mesh}", lambda: load_mesh(body.mesh))  # type: ignore[no-any-return]


def body_triangles(robot: Robot, body: Body, q: ArrayLike,
                   forward_frames: Array | None = None) -> Array:
    """The body's triangles ``(M, 3, 3)`` in base coordinates at ``q`` (pass
    ``robot.link_frames(q)`` as ``forward_frames`` when drawing several bodies)."""
    F = body_frame(robot, body, q, forward_frames)
    return body_mesh(robot, body).triangles @ F[:3, :3].T + F[:3, 3]


def _face_centre(tri: Array, idx: NDArray[np.int64]) -> tuple[Array, Array]:
    n, area = _normals(tri[idx])
    c = tri[idx].mean(axis=1)
    w = area / area.sum() if area.sum() > 0 else np.full(len(idx), 1.0 / len(idx))
    return (c * w[:, None]).sum(axis=0), n[0]


def nearest_face(robot: Robot, body: Body, q: ArrayLike, point: ArrayLike) -> int:
    """Index of the body's face whose centre is nearest to ``point`` (base, mm)."""
    mesh = body_mesh(robot, body)
    tri = body_triangles(robot, body, q)
    centres = np.array([_face_centre(tri, f)[0] for f in mesh.faces])
    return int(np.argmin(np.linalg.norm(centres - np.asarray(point, float), axis=1)))


@dataclass(frozen=True)
class DistanceResult:
    """EASY-ROB's Distance Measure between face ``face_a`` of A and ``face_b`` of B.

    ``d`` = centre of B's face - centre of A's face, base coordinates [mm] (dx, dy, dz);
    ``touch_offset``: A's offset ``xyz`` [mm, in A's axis frame] that puts A's face
    centre onto B's; ``gap``: distance between the faces along A's face normal.
    """

    d: Array
    centre_a: Array
    centre_b: Array
    normal_a: Array
    touch_offset: Array
    gap: float

    @property
    def dx(self) -> float:
        return float(self.d[0])

    @property
    def dy(self) -> float:
        return float(self.d[1])

    @property
    def dz(self) -> float:
        return float(self.d[2])


def _body(robot: Robot, which: int | str | Body) -> Body:
    if isinstance(which, Body):
        return which
    for i, b in enumerate(robot.bodies):
        if which in (i, b.name):
            return b
    names = ", ".join(f"{i} {b.name!r}" for i, b in enumerate(robot.bodies)) or "none"
    raise BodyError(f"{robot.name}: no body {which!r}; bodies: {names}")


def distance_measure(robot: Robot, q: ArrayLike, a: int | str | Body, face_a: int,
                     b: int | str | Body, face_b: int) -> DistanceResult:
    """dx, dy, dz between two face centres in base coordinates, and A's touching offset."""
    A, B = _body(robot, a), _body(robot, b)
    ma, mb = body_mesh(robot, A), body_mesh(robot, B)
    for body, mesh, f in ((A, ma, face_a), (B, mb, face_b)):
        if not 0 <= f < len(mesh.faces):
            raise BodyError(f"body {body.name!r} ({body.mesh}) has faces 0..{len(mesh.faces) - 1}"
                            f", not {f}")
    ca, na = _face_centre(body_triangles(robot, A, q), ma.faces[face_a])
    cb, _ = _face_centre(body_triangles(robot, B, q), mb.faces[face_b])
    d = cb - ca
    axis_frame = body_frame(robot, A, q) @ invT(A.offset)
    new_offset = trans(*(axis_frame[:3, :3].T @ d)) @ A.offset
    return DistanceResult(d, ca, cb, na, new_offset[:3, 3], float(d @ na))


def _closest_on_triangles(p: Array, tri: Array) -> Array:
    """Closest points on triangles ``(T, 3, 3)`` to points ``(P, 3)``: ``(P, T, 3)``
    (Ericson, Real-Time Collision Detection 5.1.5, vectorised)."""
    a, b, c = tri[None, :, 0], tri[None, :, 1], tri[None, :, 2]
    p = p[:, None, :]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp = p - b
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    cp = p - c
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = 1.0 / (va + vb + vc)
        v = vb * denom
        w = vc * denom
        out = a + ab * v[..., None] + ac * w[..., None]  # inside the face
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    e_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    e_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    e_bc = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
    out = np.where(e_bc[..., None], b + (c - b) * np.nan_to_num(t_bc)[..., None], out)
    out = np.where(e_ac[..., None], a + ac * np.nan_to_num(t_ac)[..., None], out)
    out = np.where(e_ab[..., None], a + ab * np.nan_to_num(t_ab)[..., None], out)
    out = np.where(((d6 >= 0) & (d5 <= d6))[..., None], np.broadcast_to(c, out.shape), out)
    out = np.where(((d3 >= 0) & (d4 <= d3))[..., None], np.broadcast_to(b, out.shape), out)
    out = np.where(((d1 <= 0) & (d2 <= 0))[..., None], np.broadcast_to(a, out.shape), out)
    return out


def _segments_cross_triangles(s0: Array, s1: Array, tri: Array) -> bool:
    """Does any segment ``(S, 3)->(S, 3)`` pierce any triangle (Moller-Trumbore)?"""
    d = (s1 - s0)[:, None, :]
    a = tri[None, :, 0]
    e1, e2 = tri[None, :, 1] - a, tri[None, :, 2] - a
    h = np.cross(d, e2)
    det = (e1 * h).sum(-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = s0[:, None, :] - a
        u = (s * h).sum(-1) * inv
        qv = np.cross(s, e1)
        v = (d * qv).sum(-1) * inv
        t = (e2 * qv).sum(-1) * inv
        hit = (np.abs(det) > 1e-12) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)
    return bool(np.any(hit))


def mesh_distance(tri_a: ArrayLike, tri_b: ArrayLike) -> float:
    """Smallest distance [mm] between two triangle meshes ``(M, 3, 3)``; 0 if they touch
    or intersect. Exact (vertex-face both ways, edge-edge, edge-face piercing); cost
    grows with the product of the triangle counts (meant for simple solids)."""
    A, B = np.asarray(tri_a, float), np.asarray(tri_b, float)

    def edges(t: Array) -> tuple[Array, Array]:
        return (np.concatenate([t[:, 0], t[:, 1], t[:, 2]]),
                np.concatenate([t[:, 1], t[:, 2], t[:, 0]]))

    ea0, ea1 = edges(A)
    eb0, eb1 = edges(B)
    if _segments_cross_triangles(ea0, ea1, B) or _segments_cross_triangles(eb0, eb1, A):
        return 0.0
    va, vb = np.unique(A.reshape(-1, 3), axis=0), np.unique(B.reshape(-1, 3), axis=0)
    best = min(np.linalg.norm(_closest_on_triangles(va, B) - va[:, None], axis=-1).min(),
               np.linalg.norm(_closest_on_triangles(vb, A) - vb[:, None], axis=-1).min())
    # edge-edge (segments): closest points, clamped
    p1, q1 = ea0[:, None], ea1[:, None]
    p2, q2 = eb0[None], eb1[None]
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a_ = (d1 * d1).sum(-1)
    e_ = (d2 * d2).sum(-1)
    f_ = (d2 * r).sum(-1)
    c_ = (d1 * r).sum(-1)
    b_ = (d1 * d2).sum(-1)
    den = a_ * e_ - b_ * b_
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.where(den > 1e-12, (b_ * f_ - c_ * e_) / den, 0.0), 0, 1)
        t = np.clip(np.where(e_ > 1e-12, (b_ * s + f_) / e_, 0.0), 0, 1)
        s = np.clip(np.where(a_ > 1e-12, (b_ * t - c_) / a_, 0.0), 0, 1)
    dist = np.linalg.norm(p1 + d1 * s[..., None] - (p2 + d2 * t[..., None]), axis=-1)
    return float(min(best, dist.min()))


def split_offset(offset: ArrayLike) -> tuple[Array, Array]:
    """A body's ``offset`` as ``(placement, scale)``: the rigid frame (4x4) and the scale
    of each mesh axis (3,), with ``offset = placement @ diag(scale, 1)`` (the mesh scaled
    in its own coordinates first, as URDF's ``<mesh scale>`` and ``[[bodies]] scale``
    say)."""
    off = np.asarray(offset, dtype=np.float64)
    scale = np.linalg.norm(off[:3, :3], axis=0)
    placement = off.copy()
    placement[:3, :3] = off[:3, :3] / scale
    return placement, scale
