"""A binary little-endian PLY reader for the tests, independent of the library: it follows the header's
properties, so the tests keep working when the writer adds one."""
import struct

_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h", "ushort": "H",
          "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I", "float": "f", "float32": "f",
          "double": "d", "float64": "d"}


def read(path):
    """(vertices, faces): vertices a list of (x, y, z); faces a list of dicts holding 'vertex_indices' and every
    other face property ('label', 'object', 'material', ...) by name."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    head = data[:end].decode("ascii").splitlines()
    assert "format binary_little_endian 1.0" in head, path
    elements, cur = [], None
    for line in head:
        w = line.split()
        if w and w[0] == "element":
            cur = (w[1], int(w[2]), [])
            elements.append(cur)
        elif w and w[0] == "property":
            cur[2].append((w[-1], None if w[1] != "list" else _TYPES[w[2]], _TYPES[w[-2]]))
    off, out = end, {}
    for name, count, props in elements:
        rows = []
        for _ in range(count):
            row = {}
            for pname, ctype, t in props:
                if ctype:
                    (n,) = struct.unpack_from("<" + ctype, data, off)
                    off += struct.calcsize(ctype)
                    row[pname] = struct.unpack_from("<%d%s" % (n, t), data, off)
                    off += n * struct.calcsize(t)
                else:
                    (row[pname],) = struct.unpack_from("<" + t, data, off)
                    off += struct.calcsize(t)
            rows.append(row)
        out[name] = rows
    verts = [(r["x"], r["y"], r["z"]) for r in out.get("vertex", [])]
    return verts, out.get("face", [])
