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


class EdgeIndex:
    """The mesh's undirected edges, the faces using each, and its boundary loops, built once so
    that the boundary loops left by removing a few vertices are counted locally: only edges of
    removed faces change their face count, and only loops touching them can change."""

    def __init__(self, n, faces):
        self.n, self.faces = n, faces
        e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
        self.edges, inv, self.count = np.unique(e, axis=0, return_inverse=True,
                                                return_counts=True)
        self.face_edges = inv.reshape(3, len(faces)).T  # (F, 3) edge ids
        f = len(faces)
        self.vertex_faces = sparse.csr_matrix(
            (np.ones(3 * f, np.int8), (faces.T.ravel(), np.tile(np.arange(f), 3))),
            shape=(n, f))
        be = np.flatnonzero(self.count == 1)
        self.loop_of_vertex = np.full(n, -1)
        if len(be):
            g = sparse.coo_matrix((np.ones(len(be)), tuple(self.edges[be].T)), shape=(n, n))
            _, lab = csgraph.connected_components(g, directed=False)
            bv = np.unique(self.edges[be])
            self.loop_of_vertex[bv] = lab[bv]
        self.boundary = self.count == 1

    def loops_added(self, removed):
        """Boundary loops after removing `removed` (vertex ids) minus before."""
        rf = np.unique(self.vertex_faces[removed].indices)
        fe = self.face_edges[rf].ravel()
        eids, dec = np.unique(fe, return_counts=True)
        left = self.count[eids] - dec
        new_b = eids[left == 1]
        gone = eids[left == 0]
        touched = np.unique(self.edges[np.concatenate([new_b, gone])])
        loops = np.unique(self.loop_of_vertex[touched])
        loops = loops[loops >= 0]
        # Edges of the touched original loops that survive, plus the new boundary edges.
        if len(loops):
            lv = np.isin(self.loop_of_vertex, loops)
            old = np.flatnonzero(self.boundary & lv[self.edges[:, 0]])
            old = np.setdiff1d(old, eids)
            sub = np.concatenate([new_b, old])
        else:
            sub = new_b
        if len(sub) == 0:
            return -len(loops)
        verts, local = np.unique(self.edges[sub], return_inverse=True)
        local = local.reshape(-1, 2)
        g = sparse.coo_matrix((np.ones(len(sub)), (local[:, 0], local[:, 1])),
                              shape=(len(verts), len(verts)))
        ncomp, _ = csgraph.connected_components(g, directed=False)
        return ncomp - len(loops)


def try_ball_hole(xyz, edge_index, graph, centre_idx, radius, kd, min_removed=20):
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
    if edge_index.loops_added(removed) != 1:
        return None
    return removed


def rim_of(faces, removed_mask):
    """Kept vertices sharing a face with a removed vertex."""
    touching = removed_mask[faces].any(1)
    rim = np.unique(faces[touching])
    return rim[~removed_mask[rim]]
