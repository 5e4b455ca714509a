"""ID3DXMesh and the D3DXCreate* shape functions.

A mesh owns a vertex buffer, an index buffer (16-bit unless D3DXMESH_32BIT) and an attribute
buffer (one DWORD subset id per face). DrawSubset binds its declaration, stream 0 and indices
on the device - they stay set afterwards, as in D3DX (docs/behaviour.md §8.7) - and issues one
DrawIndexedPrimitive per run of consecutive faces with that attribute id. The geometry of the
shapes comes from shapes.py.
"""
import numpy as np

from .._args import to_dword, to_uint
from .._ffi import lib
from ..hresult import invalid_call
from ..resource import Unknown
from ..types import D3DDECL_END
from ..vertexdecl import IDirect3DVertexDeclaration9, elements_from_fvf, fvf_from_elements
from . import shapes

_SHAPE_FVF = lib.D3DFVF_XYZ | lib.D3DFVF_NORMAL
# A subset of more runs than this is drawn in one call from its gathered indices.
_MAX_RUN_DRAWS = 16


def _pool(options, vb):
    sysmem = lib.D3DXMESH_VB_SYSTEMMEM if vb else lib.D3DXMESH_IB_SYSTEMMEM
    managed = lib.D3DXMESH_VB_MANAGED if vb else lib.D3DXMESH_IB_MANAGED
    if options & sysmem:
        return lib.D3DPOOL_SYSTEMMEM
    if options & managed:
        return lib.D3DPOOL_MANAGED
    return lib.D3DPOOL_DEFAULT


class ID3DXMesh(Unknown):
    _interface = "ID3DXMesh"

    def __init__(self, device, num_faces, num_vertices, options, elements):
        super().__init__()
        if device is None or (type(device) is int and device == 0):
            raise invalid_call("the mesh needs a device (pD3DDevice is NULL)")
        from ..device import IDirect3DDevice9
        if not isinstance(device, IDirect3DDevice9):
            raise TypeError("pD3DDevice must be an IDirect3DDevice9, not %s" % type(device).__name__)
        device._check_alive()
        num_faces, num_vertices = to_uint(num_faces, "NumFaces"), to_uint(num_vertices, "NumVertices")
        options = to_dword(options, "Options")
        if num_faces <= 0 or num_vertices <= 0:
            raise invalid_call("a mesh needs at least one face and one vertex")
        wide = bool(options & lib.D3DXMESH_32BIT)
        if not wide and num_vertices > 0x10000:
            raise invalid_call("%d vertices need D3DXMESH_32BIT (16-bit indices)" % num_vertices)
        self._device = device
        self._options = int(options)
        self._decl = IDirect3DVertexDeclaration9(device, elements)
        self._fvf = self._decl._fvf
        self._stride = max((e.Offset + lib.d3d9emu_decltype_size(e.Type) for e in self._decl._elements
                            if e.Stream == 0), default=0)
        if any(e.Stream != 0 for e in self._decl._elements):
            raise invalid_call("mesh declarations use stream 0 only")
        self._num_faces, self._num_vertices = int(num_faces), int(num_vertices)
        self._vb = device.CreateVertexBuffer(self._num_vertices * self._stride, 0, self._fvf,
                                             _pool(options, True))
        fmt = lib.D3DFMT_INDEX32 if wide else lib.D3DFMT_INDEX16
        self._ib = device.CreateIndexBuffer(self._num_faces * 3 * (4 if wide else 2), 0, fmt,
                                            _pool(options, False))
        self._attributes = np.zeros(self._num_faces, np.uint32)
        self._subsets = None       # attribute id -> [(first face, face count, min vertex, vertex count)]
        self._gathered = {}        # attribute id -> the subset's indices, gathered (many runs)

    # -------------------------------------------------------------- queries
    def GetNumFaces(self):
        self._check_alive()
        return self._num_faces

    def GetNumVertices(self):
        self._check_alive()
        return self._num_vertices

    def GetFVF(self):
        self._check_alive()
        return self._fvf

    def GetDeclaration(self):
        self._check_alive()
        return self._decl.GetDeclaration()

    def GetNumBytesPerVertex(self):
        self._check_alive()
        return self._stride

    def GetOptions(self):
        self._check_alive()
        return self._options

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    def GetVertexBuffer(self):
        self._check_alive()
        self._vb.AddRef()
        return self._vb

    def GetIndexBuffer(self):
        self._check_alive()
        self._ib.AddRef()
        return self._ib

    # -------------------------------------------------------------- locks
    def LockVertexBuffer(self, Flags=0, type=None):
        self._check_alive()
        return self._vb.Lock(0, 0, Flags, type)

    def UnlockVertexBuffer(self):
        self._check_alive()
        return self._vb.Unlock()

    def LockIndexBuffer(self, Flags=0, type=None):
        self._check_alive()
        return self._ib.Lock(0, 0, Flags, type)

    def UnlockIndexBuffer(self):
        self._check_alive()
        self._subsets = None
        return self._ib.Unlock()

    def LockAttributeBuffer(self, Flags=0):
        """A writable uint32 view: the subset id of each face."""
        self._check_alive()
        self._subsets = None
        return self._attributes

    def UnlockAttributeBuffer(self):
        self._check_alive()
        self._subsets = None
        return lib.D3D_OK

    # -------------------------------------------------------------- drawing
    def _subset_runs(self, attrib):
        """[(first face, face count, min vertex, vertex count)] of the runs of a subset; the
        runs of every subset found at once, in numpy (a million runs take well under a second)."""
        if self._subsets is None:
            ib = self._ib.Lock(0, 0, lib.D3DLOCK_READONLY).reshape(-1, 3)
            self._ib.Unlock()
            a = self._attributes
            starts = np.flatnonzero(np.r_[True, a[1:] != a[:-1]])
            ends = np.r_[starts[1:], len(a)]
            face_lo, face_hi = ib.min(axis=1), ib.max(axis=1)
            lo = np.minimum.reduceat(face_lo, starts)
            hi = np.maximum.reduceat(face_hi, starts)
            ids = a[starts]
            runs = {}
            order = np.argsort(ids, kind="stable")
            bounds = np.flatnonzero(np.r_[True, ids[order][1:] != ids[order][:-1], True])
            for b0, b1 in zip(bounds[:-1], bounds[1:]):
                k = order[b0:b1]
                runs[int(ids[k[0]])] = list(zip(starts[k].tolist(), (ends[k] - starts[k]).tolist(), lo[k].tolist(),
                                                (hi[k] - lo[k] + 1).tolist()))
            self._subsets = runs
            self._gathered = {}
        return self._subsets.get(attrib, ())

    def _subset_indices(self, attrib):
        """The indices of every face of a subset, in face order, as one contiguous array
        (cached with the runs): a subset of many runs is drawn in one call."""
        cache = self._gathered
        if attrib not in cache:
            ib = self._ib.Lock(0, 0, lib.D3DLOCK_READONLY).reshape(-1, 3)
            self._ib.Unlock()
            cache[attrib] = np.ascontiguousarray(ib[self._attributes == attrib]).reshape(-1)
        return cache[attrib]

    def DrawSubset(self, AttribId):
        """ID3DXMesh::DrawSubset(DWORD AttribId) -> D3D_OK.

        Draw the faces whose attribute is AttribId with the device's current transforms,
        material and render states. The mesh's declaration, vertex buffer and index buffer
        stay bound afterwards, as in D3DX. A subset of a few runs of consecutive faces is one
        DrawIndexedPrimitive per run; one of many runs (an unsorted attribute buffer) is drawn
        in one call from its gathered indices - the same triangles in the same order, so the
        same pixels."""
        self._check_alive()
        attrib = AttribId if type(AttribId) is int and 0 <= AttribId <= 0xFFFFFFFF else to_dword(AttribId, "AttribId")
        dev = self._device
        dev._bind_geometry(self._decl, self._vb, self._stride, self._ib)
        runs = self._subset_runs(attrib)
        if len(runs) > _MAX_RUN_DRAWS:
            dev._draw_index_array(self._subset_indices(attrib))
            return lib.D3D_OK
        for first, count, lo, n in runs:
            dev.DrawIndexedPrimitive(lib.D3DPT_TRIANGLELIST, 0, lo, n, first * 3, count)
        return lib.D3D_OK

    def _destroy(self):
        for b in (self._vb, self._ib):
            if not b.released:
                b.Release()

    # -------------------------------------------------------------- contents
    def _set_geometry(self, vertices, faces):
        self.LockVertexBuffer(0, np.float32)[:] = vertices.ravel()
        self.UnlockVertexBuffer()
        self.LockIndexBuffer()[:] = faces.ravel()
        self.UnlockIndexBuffer()


def D3DXCreateMesh(NumFaces, NumVertices, Options, pDeclaration, pD3DDevice):
    """-> ID3DXMesh with the vertex layout of a declaration (a D3DVERTEXELEMENT9 list)."""
    try:
        elements = list(pDeclaration)
    except TypeError:
        raise TypeError("pDeclaration must be a list of D3DVERTEXELEMENT9, not %s" % type(pDeclaration).__name__) \
            from None
    return ID3DXMesh(pD3DDevice, NumFaces, NumVertices, Options, elements)


def D3DXCreateMeshFVF(NumFaces, NumVertices, Options, FVF, pD3DDevice):
    """-> ID3DXMesh with the vertex layout of an FVF code."""
    return ID3DXMesh(pD3DDevice, NumFaces, NumVertices, Options, elements_from_fvf(FVF) + [D3DDECL_END()])


def _shape_mesh(device, build, *args):
    if device is None or (type(device) is int and device == 0):
        raise invalid_call("D3DXCreate* needs a device (pDevice is NULL)")
    from ..device import IDirect3DDevice9
    if not isinstance(device, IDirect3DDevice9):
        raise TypeError("pDevice must be an IDirect3DDevice9, not %s" % type(device).__name__)
    try:
        vertices, faces = build(*args)
    except ValueError as e:
        raise invalid_call(str(e)) from None
    mesh = D3DXCreateMeshFVF(len(faces), len(vertices), lib.D3DXMESH_MANAGED, _SHAPE_FVF, device)
    mesh._set_geometry(vertices, faces)
    return mesh


# The trailing ppMesh/ppAdjacency arguments of the C calls are accepted and ignored, so
# D3DXCreateSphere(dev, 1, 20, 20, None, None) ports as well as the two-value form.
def D3DXCreateBox(pDevice, Width, Height, Depth, *unused):
    return _shape_mesh(pDevice, shapes.box, Width, Height, Depth)


def D3DXCreatePolygon(pDevice, Length, Sides, *unused):
    return _shape_mesh(pDevice, shapes.polygon, Length, Sides)


def D3DXCreateSphere(pDevice, Radius, Slices, Stacks, *unused):
    return _shape_mesh(pDevice, shapes.sphere, Radius, Slices, Stacks)


def D3DXCreateCylinder(pDevice, Radius1, Radius2, Length, Slices, Stacks, *unused):
    return _shape_mesh(pDevice, shapes.cylinder, Radius1, Radius2, Length, Slices, Stacks)


def D3DXCreateTorus(pDevice, InnerRadius, OuterRadius, Sides, Rings, *unused):
    return _shape_mesh(pDevice, shapes.torus, InnerRadius, OuterRadius, Sides, Rings)


def D3DXCreateTeapot(pDevice, *unused):
    """The Utah teapot tessellated from Newell's Bezier patches (d3d9emu's own tessellation:
    spout toward +x, lid up, about 3 units wide like D3DX's)."""
    return _shape_mesh(pDevice, shapes.teapot)


def D3DXComputeNormals(pMesh, pAdjacency=None):
    """Recompute the mesh's NORMAL0 in place: angle-weighted face normals per vertex (welding
    vertices that pAdjacency, 3 DWORDs per face, says are one point), docs/behaviour.md §8.7."""
    if not isinstance(pMesh, ID3DXMesh):
        raise invalid_call("D3DXComputeNormals needs an ID3DXMesh")
    pMesh._check_alive()
    elems = {(e.Usage, e.UsageIndex): e for e in pMesh._decl._elements}
    pos, nrm = elems.get((lib.D3DDECLUSAGE_POSITION, 0)), elems.get((lib.D3DDECLUSAGE_NORMAL, 0))
    if pos is None or nrm is None or pos.Type != lib.D3DDECLTYPE_FLOAT3 or nrm.Type != lib.D3DDECLTYPE_FLOAT3:
        raise invalid_call("D3DXComputeNormals needs FLOAT3 POSITION0 and NORMAL0 elements")
    raw = pMesh.LockVertexBuffer().reshape(pMesh._num_vertices, pMesh._stride)
    faces = pMesh.LockIndexBuffer().reshape(-1, 3)
    try:
        p = raw[:, pos.Offset:pos.Offset + 12].copy().view(np.float32)
        pAdjacency = None if pAdjacency is None or (type(pAdjacency) is int and pAdjacency == 0) else pAdjacency
        try:
            adjacency = None if pAdjacency is None else np.asarray(pAdjacency, np.int64)
        except (TypeError, ValueError, OverflowError):
            raise TypeError("pAdjacency must be 3 DWORDs per face or NULL, not %s" % type(pAdjacency).__name__) \
                from None
        try:
            n = shapes.compute_normals(p, faces, adjacency)
        except ValueError as e:
            raise invalid_call(str(e)) from None
        raw[:, nrm.Offset:nrm.Offset + 12] = np.ascontiguousarray(n, np.float32).view(np.uint8).reshape(-1, 12)
    finally:
        pMesh.UnlockIndexBuffer()
        pMesh.UnlockVertexBuffer()
    return lib.D3D_OK


__all__ = ["ID3DXMesh", "D3DXCreateMesh", "D3DXCreateMeshFVF", "D3DXCreateBox", "D3DXCreatePolygon",
           "D3DXCreateSphere", "D3DXCreateCylinder", "D3DXCreateTorus", "D3DXCreateTeapot",
           "D3DXComputeNormals"]
