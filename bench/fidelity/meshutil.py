"""Mesh helpers for building cases: vertex graph, boundary loops, ball holes."""

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph
from scipy.spatial import cKDTree


def mean_spacing(xyz):
    """Mean nearest-neighbour distance (the benchmark's s)."""
    d, _ = cKDTree(xyz).query(xyz, k=2)
    return float(d[:, 1].mean())


def vertex_graph(n, faces):
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    g = sparse.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    return ((g + g.T) > 0).astype(np.int8)


def boundary_edges(faces):
    """Undirected edges used by exactly one face, (E,2) sorted pairs."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e = np.sort(e, axis=1)
    u, c = np.unique(e, axis=0, return_counts=True)
    return u[c == 1]


def boundary_loops(n, faces):
    """Connected components of the boundary-edge graph: list of vertex index arrays."""
    be = boundary_edges(faces)
    if len(be) == 0:
        return []
    g = sparse.coo_matrix((np.ones(len(be)), (be[:, 0], be[:, 1])), shape=(n, n))
    ncomp, lab = csgraph.connected_components(g, directed=False)
    verts = np.unique(be)
    loops = {}
    for v in verts:
        loops.setdefault(lab[v], []).append(v)
    return [np.array(sorted(l)) for l in loops.values()]


def vertex_normals(xyz, faces):
    fn = np.cross(xyz[faces[:, 1]] - xyz[faces[:, 0]], xyz[faces[:, 2]] - xyz[faces[:, 0]])
    vn = np.zeros_like(xyz)
    for k in range(3):
        np.add.at(vn, faces[:, k], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-30)


def try_ball_hole(xyz, faces, graph, n_loops_before, centre_idx, radius, kd, min_removed=20):
    """Removes the vertices within `radius` of vertex `centre_idx`. Returns the removed
    vertex indices if the hole is disc-like (removed vertices are one connected piece of the
    mesh and removing them adds exactly one boundary loop), else None."""
    removed = np.array(sorted(kd.query_ball_point(xyz[centre_idx], radius)))
    if len(removed) < min_removed:
        return None
    sub = graph[removed][:, removed]
    ncomp, _ = csgraph.connected_components(sub, directed=False)
    if ncomp != 1:
        return None
    mask = np.zeros(len(xyz), bool)
    mask[removed] = True
    kept_faces = faces[~mask[faces].any(1)]
    if len(boundary_loops(len(xyz), kept_faces)) - n_loops_before != 1:
        return None
    return removed


def rim_of(faces, removed_mask):
    """Kept vertices sharing a face with a removed vertex."""
    touching = removed_mask[faces].any(1)
    rim = np.unique(faces[touching])
    return rim[~removed_mask[rim]]
