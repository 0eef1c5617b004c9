"""Minimal numpy PLY reader/writer for the benchmark (binary little-endian and ASCII read,
binary little-endian write). Only what the benchmark needs: one vertex element with scalar
properties and an optional triangle face element (`list uchar int vertex_indices`)."""

import numpy as np

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


class Ply:
    """vertex: dict name -> 1-D array (file order); faces: (F,3) int array or None."""

    def __init__(self, vertex, faces=None, comments=()):
        self.vertex = vertex
        self.faces = faces
        self.comments = list(comments)

    @property
    def n(self):
        return len(self.vertex["x"])

    def xyz(self):
        return np.stack([self.vertex["x"], self.vertex["y"], self.vertex["z"]], 1).astype(np.float64)

    def normals(self):
        if "nx" not in self.vertex:
            return None
        return np.stack([self.vertex["nx"], self.vertex["ny"], self.vertex["nz"]], 1).astype(np.float64)

    def colors(self):
        """Float RGB in [0,1] or None."""
        if "red" not in self.vertex:
            return None
        c = np.stack([self.vertex["red"], self.vertex["green"], self.vertex["blue"]], 1).astype(np.float64)
        if self.vertex["red"].dtype.kind == "f":
            return np.clip(c, 0, 1)
        return c / 255.0


def _parse_header(f):
    lines = []
    while True:
        line = f.readline()
        if not line:
            raise ValueError("PLY header not terminated")
        line = line.decode("ascii", "replace").strip()
        lines.append(line)
        if line == "end_header":
            break
    if lines[0] != "ply":
        raise ValueError("not a PLY file")
    fmt, elements, comments = None, [], []
    for line in lines[1:-1]:
        tok = line.split()
        if not tok:
            continue
        if tok[0] == "format":
            fmt = tok[1]
        elif tok[0] == "comment":
            comments.append(line[8:])
        elif tok[0] == "element":
            elements.append({"name": tok[1], "count": int(tok[2]), "props": []})
        elif tok[0] == "property":
            if tok[1] == "list":
                elements[-1]["props"].append(("list", tok[4], _TYPES[tok[2]], _TYPES[tok[3]]))
            else:
                elements[-1]["props"].append(("scalar", tok[2], _TYPES[tok[1]]))
    return fmt, elements, comments


def read_ply(path):
    with open(path, "rb") as f:
        fmt, elements, comments = _parse_header(f)
        data = f.read()
    if fmt == "ascii":
        return _read_ascii(data, elements, comments)
    if fmt != "binary_little_endian":
        raise ValueError(f"{path}: unsupported PLY format {fmt}")
    off, vertex, faces = 0, {}, None
    for el in elements:
        props = el["props"]
        if all(p[0] == "scalar" for p in props):
            dt = np.dtype([(p[1], "<" + p[2]) for p in props])
            arr = np.frombuffer(data, dt, el["count"], off)
            off += dt.itemsize * el["count"]
            if el["name"] == "vertex":
                vertex = {p[1]: arr[p[1]].copy() for p in props}
            continue
        if len(props) == 1 and props[0][0] == "list" and el["count"] > 0:
            _, name, ct, it = props[0]
            cnt_sz, idx_sz = np.dtype(ct).itemsize, np.dtype(it).itemsize
            first = int(np.frombuffer(data, "<" + ct, 1, off)[0])
            rec = cnt_sz + first * idx_sz
            dt = np.dtype([("n", "<" + ct), ("i", "<" + it, (first,))])
            if len(data) - off >= rec * el["count"]:
                arr = np.frombuffer(data, dt, el["count"], off)
                if np.all(arr["n"] == first):
                    if el["name"] == "face":
                        faces = arr["i"].astype(np.int64)
                    off += rec * el["count"]
                    continue
            rows = []  # mixed polygon sizes: slow path, triangulate fans
            for _ in range(el["count"]):
                k = int(np.frombuffer(data, "<" + ct, 1, off)[0])
                off += cnt_sz
                idx = np.frombuffer(data, "<" + it, k, off)
                off += k * idx_sz
                for j in range(1, k - 1):
                    rows.append((idx[0], idx[j], idx[j + 1]))
            if el["name"] == "face":
                faces = np.array(rows, np.int64).reshape(-1, 3)
            continue
        if el["count"] == 0:
            continue
        raise ValueError(f"{path}: unsupported element layout {el['name']}")
    return Ply(vertex, faces, comments)


def _read_ascii(data, elements, comments):
    tokens = data.split()
    pos, vertex, faces = 0, {}, None
    for el in elements:
        if el["name"] == "vertex":
            k = len(el["props"])
            arr = np.array(tokens[pos:pos + k * el["count"]], dtype=np.float64).reshape(-1, k)
            pos += k * el["count"]
            vertex = {p[1]: arr[:, i].astype(p[2]) for i, p in enumerate(el["props"])}
        elif el["name"] == "face":
            rows = []
            for _ in range(el["count"]):
                k = int(tokens[pos])
                idx = [int(t) for t in tokens[pos + 1:pos + 1 + k]]
                pos += 1 + k
                for j in range(1, k - 1):
                    rows.append((idx[0], idx[j], idx[j + 1]))
            faces = np.array(rows, np.int64).reshape(-1, 3)
    return Ply(vertex, faces, comments)


def write_ply(path, xyz, normals=None, colors=None, extra=None, faces=None, comment=None):
    """Binary little-endian PLY. xyz (N,3) -> float; normals (N,3) -> float nx ny nz;
    colors (N,3) floats in [0,1] -> uchar red green blue; extra: dict name -> int/float array;
    faces (F,3) -> list uchar int vertex_indices."""
    n = len(xyz)
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if normals is not None:
        fields += [("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")]
    if colors is not None:
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
    extra = extra or {}
    for name, arr in extra.items():
        fields.append((name, "<i4" if np.asarray(arr).dtype.kind in "iu" else "<f4"))
    rec = np.empty(n, np.dtype(fields))
    rec["x"], rec["y"], rec["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    if normals is not None:
        rec["nx"], rec["ny"], rec["nz"] = normals[:, 0], normals[:, 1], normals[:, 2]
    if colors is not None:
        c = np.clip(np.rint(np.asarray(colors) * 255.0), 0, 255).astype(np.uint8)
        rec["red"], rec["green"], rec["blue"] = c[:, 0], c[:, 1], c[:, 2]
    for name, arr in extra.items():
        rec[name] = arr
    names = {"<f4": "float", "u1": "uchar", "<i4": "int"}
    head = ["ply", "format binary_little_endian 1.0"]
    if comment:
        head.append("comment " + comment)
    head.append(f"element vertex {n}")
    head += [f"property {names[t]} {name}" for name, t in fields]
    if faces is not None:
        head += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    head.append("end_header")
    with open(path, "wb") as f:
        f.write(("\n".join(head) + "\n").encode("ascii"))
        f.write(rec.tobytes())
        if faces is not None and len(faces):
            fr = np.empty(len(faces), np.dtype([("n", "u1"), ("i", "<i4", (3,))]))
            fr["n"] = 3
            fr["i"] = faces
            f.write(fr.tobytes())
