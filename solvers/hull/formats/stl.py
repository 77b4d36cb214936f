"""STL reader and writer (ASCII and binary).

The ASCII reader tokenises a block of whole facets at a time and checks each
block against the facet grammar (list slices and one numpy conversion per
block), so the 116k-facet DTC file parses in under a second and a hostile
file is refused within its first bad block, in bounded memory. Facet normals
stored in the file are ignored: orientation comes from the vertex order, which
the mesh checks then verify (and fix) against the enclosed volume.
"""
from __future__ import annotations

import re
import struct
from pathlib import Path

import numpy as np

from ...errors import InputError
from ..mesh import Mesh
from ._io import MAX_FACETS


def parse_stl(data: bytes, name: str = "stl", field: str = "hull.mesh", max_facets: int | None = None) -> Mesh:
    """Parse STL bytes (binary or ASCII, detected) into a triangle soup :class:`Mesh`; more than
    ``max_facets`` (default :data:`MAX_FACETS`) facets are refused."""
    limit = MAX_FACETS if max_facets is None else int(max_facets)
    if len(data) >= 84:
        (count,) = struct.unpack("<I", data[80:84])
        if len(data) == 84 + 50 * count:
            return _parse_binary(data, count, name, field, limit)
    if data[:5].lower() == b"solid" and b"facet" in data[:4096]:
        return _parse_ascii(data, name, field, limit)
    # a binary file whose size does not match its own facet count
    if len(data) < 84:
        raise InputError(field, f"{name}: too short to be an STL file ({len(data)} bytes)")
    (count,) = struct.unpack("<I", data[80:84])
    if count > limit:
        raise InputError(field, f"{name}: binary STL announces {count} facets, more than the limit {limit}")
    expected = 84 + 50 * count
    if len(data) < expected:
        raise InputError(field, f"{name}: truncated binary STL: {count} facets announced need {expected} "
                                f"bytes, file has {len(data)}")
    return _parse_binary(data[:expected], count, name, field, limit)


def _finish(tri: np.ndarray, name: str, field: str) -> Mesh:
    if not np.all(np.isfinite(tri)):
        raise InputError(field, f"{name}: vertex coordinates contain NaN or infinite values")
    n = len(tri)
    if n == 0:
        raise InputError(field, f"{name}: no facets")
    v = tri.reshape(-1, 3)
    f = np.arange(3 * n, dtype=np.int64).reshape(n, 3)
    return Mesh(v, f, name)


def _parse_binary(data: bytes, count: int, name: str, field: str, limit: int) -> Mesh:
    if count > limit:
        raise InputError(field, f"{name}: binary STL has {count} facets, more than the limit {limit}")
    rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    arr = np.frombuffer(data, dtype=rec, count=count, offset=84)
    return _finish(arr["v"].astype(float), name, field)


#: Bytes of ASCII STL tokenised at a time: the reader's working memory is a few times this,
#: whatever the file holds (one-character tokens, one huge token, junk between facets).
CHUNK_BYTES = 1 << 20

#: The 21 tokens of an ASCII facet: keywords at fixed places, numbers (None) between them.
_FACET_GRAMMAR = (b"facet", b"normal", None, None, None, b"outer", b"loop",
                  b"vertex", None, None, None, b"vertex", None, None, None, b"vertex", None, None, None,
                  b"endloop", b"endfacet")
_FACET_TOKENS = len(_FACET_GRAMMAR)
_KEYWORDS = [(j, kw) for j, kw in enumerate(_FACET_GRAMMAR) if kw is not None]
_VERTEX_COLUMNS = [j for j in range(7, 19) if _FACET_GRAMMAR[j] is None]
# "solid name" and "endsolid name" lines (names are free text): dropped before tokenising
_SOLID_LINE = re.compile(rb"(?m)^[ \t]*(?:end)?solid\b[^\r\n]*")


def _parse_ascii(data: bytes, name: str, field: str, max_facets: int) -> Mesh:
    """ASCII STL, read facet block by facet block: each block of at most :data:`CHUNK_BYTES` ends
    at an ``endfacet`` and must be whole facets of exactly the STL grammar (triangles), so a
    hostile file is refused within its first bad block and the facet limit stops the reading."""
    if b"endsolid" not in data[-4096:]:
        raise InputError(field, f"{name}: ASCII STL truncated: no 'endsolid' at the end")
    blocks: list[np.ndarray] = []
    n_facets = 0
    pos = 0
    while True:
        cut = data.rfind(b"endfacet", pos, pos + CHUNK_BYTES)
        if cut < 0:
            if len(data) - pos > CHUNK_BYTES:
                raise InputError(field, f"{name}: no complete facet ('endfacet') in {CHUNK_BYTES // 1024} kB "
                                 f"after byte {pos}: not an ASCII STL of triangles")
            tail = _tokens(data[pos:])
            if tail:
                raise InputError(field, f"{name}: after facet {n_facets}: expected 'facet' or 'endsolid', "
                                 f"found {_show(tail[0])}")
            break
        end = cut + len(b"endfacet")
        toks = _tokens(data[pos:end])
        n = len(toks) // _FACET_TOKENS
        if len(toks) % _FACET_TOKENS or any(toks[j::_FACET_TOKENS].count(kw) != n for j, kw in _KEYWORDS):
            raise InputError(field, f"{name}: {_grammar_break(toks, n_facets)}")
        n_facets += n
        if n_facets > max_facets:
            raise InputError(field, f"{name}: more than the limit of {max_facets} facets")
        try:
            xyz = np.array([toks[j::_FACET_TOKENS] for j in _VERTEX_COLUMNS], dtype=float)
        except ValueError:
            raise InputError(field, f"{name}: non-numeric vertex coordinate in ASCII STL "
                             f"(facets {n_facets - n + 1}-{n_facets})") from None
        blocks.append(xyz.T.reshape(n, 3, 3))
        pos = end
    if not blocks:
        raise InputError(field, f"{name}: no facets")
    return _finish(np.concatenate(blocks), name, field)


def _tokens(chunk: bytes) -> list[bytes]:
    if b"solid" in chunk:
        chunk = _SOLID_LINE.sub(b" ", chunk)
    return chunk.split()


def _show(token: bytes) -> str:
    text = token[:20].decode("ascii", "replace")
    return repr(text + ("..." if len(token) > 20 else ""))


def _grammar_break(toks: list[bytes], facets_before: int) -> str:
    """Where a block departs from the facet grammar (the error path only: one block at most)."""
    for i, tok in enumerate(toks):
        k, j = divmod(i, _FACET_TOKENS)
        want = _FACET_GRAMMAR[j]
        if want is not None and tok != want:
            return f"facet {facets_before + k + 1}: expected {want.decode()!r}, found {_show(tok)}" + (
                " (ASCII STL facets are triangles)" if want == b"endloop" and tok == b"vertex" else "")
    return f"facet {facets_before + len(toks) // _FACET_TOKENS + 1}: truncated"


def _triangles(mesh: Mesh) -> np.ndarray:
    f = mesh.faces
    tri = mesh.is_triangle
    t = [f[:, [0, 1, 2]], f[~tri][:, [0, 2, 3]]]
    return mesh.vertices[np.vstack(t)]


def write_stl(mesh: Mesh, path, binary: bool = True) -> Path:
    """Write ``mesh`` (quads split in two triangles) as STL; returns the path."""
    p = Path(path)
    tri = _triangles(mesh)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    ln = np.linalg.norm(n, axis=1)
    n = np.divide(n, ln[:, None], out=np.zeros_like(n), where=ln[:, None] > 0)
    if binary:
        rec = np.zeros(len(tri), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")]))
        rec["n"] = n
        rec["v"] = tri
        header = (f"fairway {mesh.name}"[:80]).encode("ascii", "replace").ljust(80, b" ")
        p.write_bytes(header + struct.pack("<I", len(tri)) + rec.tobytes())
    else:
        lines = [f"solid {mesh.name}"]
        for nn, t in zip(n, tri, strict=True):
            lines.append(f" facet normal {nn[0]:.7g} {nn[1]:.7g} {nn[2]:.7g}\n  outer loop")
            lines.extend(f"   vertex {a:.9g} {b:.9g} {c:.9g}" for a, b, c in t)
            lines.append("  endloop\n endfacet")
        lines.append(f"endsolid {mesh.name}\n")
        p.write_text("\n".join(lines))
    return p
