"""Color Cube (the lecture's "Color Cube Demo"; Luna, Introduction to 3D Game Programming with
DirectX 9.0c: A Shader Approach, chapter 9, ColoredCubeDemo), ported line for line.

Eight VertexCol corners, each with its own D3DCOLOR, a vertex declaration with a
D3DDECLTYPE_D3DCOLOR element, an index buffer of 12 clockwise triangles, lighting off. The
book draws it through color.fx, whose shaders only pass the vertex colour through; the same
frame comes out of the fixed-function pipeline with WorldxViewxProjection set as transforms.
A correct frame: the cube in the middle of a light grey background, three faces visible (top,
-z, -x); the nearest vertical edge runs from a black top corner down to a white bottom corner,
and the faces blend black-red-green-white, black-yellow-blue-white and black-red-cyan-yellow.

    python samples/color_cube.py --out color_cube.png
"""
import math
import sys

from d3d9emu import *
from d3d9emu import app as d3d

Device = None
Width = 800
Height = 600

WHITE = D3DCOLOR_XRGB(255, 255, 255)
BLACK = D3DCOLOR_XRGB(0, 0, 0)
RED = D3DCOLOR_XRGB(255, 0, 0)
GREEN = D3DCOLOR_XRGB(0, 255, 0)
BLUE = D3DCOLOR_XRGB(0, 0, 255)
YELLOW = D3DCOLOR_XRGB(255, 255, 0)
CYAN = D3DCOLOR_XRGB(0, 255, 255)
MAGENTA = D3DCOLOR_XRGB(255, 0, 255)


class VertexCol(Structure):
    _fields_ = [("_x", FLOAT), ("_y", FLOAT), ("_z", FLOAT), ("_color", D3DCOLOR)]
    Decl = None


VertexColElements = [
    D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
    D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_D3DCOLOR, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, 0),
    D3DDECL_END(),
]

mVB = None
mIB = None
mCameraRotationY = 1.2 * D3DX_PI
mCameraRadius = 10.0
mCameraHeight = 5.0
mView = D3DXMATRIX()
mProj = D3DXMATRIX()


def buildVertexBuffer():
    global mVB
    mVB = Device.CreateVertexBuffer(8 * sizeof(VertexCol), D3DUSAGE_WRITEONLY, 0, D3DPOOL_MANAGED, None)
    # fill the VB with color vertex
    v = mVB.Lock(0, 0, 0, VertexCol)
    v[0] = VertexCol(-1.0, -1.0, -1.0, WHITE)
    v[1] = VertexCol(-1.0, 1.0, -1.0, BLACK)
    v[2] = VertexCol(1.0, 1.0, -1.0, RED)
    v[3] = VertexCol(1.0, -1.0, -1.0, GREEN)
    v[4] = VertexCol(-1.0, -1.0, 1.0, BLUE)
    v[5] = VertexCol(-1.0, 1.0, 1.0, YELLOW)
    v[6] = VertexCol(1.0, 1.0, 1.0, CYAN)
    v[7] = VertexCol(1.0, -1.0, 1.0, MAGENTA)
    mVB.Unlock()


def buildIndexBuffer():
    global mIB
    mIB = Device.CreateIndexBuffer(36 * sizeof(WORD), D3DUSAGE_WRITEONLY, D3DFMT_INDEX16, D3DPOOL_MANAGED, None)
    k = mIB.Lock(0, 0, 0)
    # Front face.
    k[0], k[1], k[2] = 0, 1, 2
    k[3], k[4], k[5] = 0, 2, 3
    # Back face.
    k[6], k[7], k[8] = 4, 6, 5
    k[9], k[10], k[11] = 4, 7, 6
    # Left face.
    k[12], k[13], k[14] = 4, 5, 1
    k[15], k[16], k[17] = 4, 1, 0
    # Right face.
    k[18], k[19], k[20] = 3, 2, 6
    k[21], k[22], k[23] = 3, 6, 7
    # Top face.
    k[24], k[25], k[26] = 1, 5, 6
    k[27], k[28], k[29] = 1, 6, 2
    # Bottom face.
    k[30], k[31], k[32] = 4, 0, 3
    k[33], k[34], k[35] = 4, 3, 7
    mIB.Unlock()


def buildViewMtx():
    x = mCameraRadius * math.cos(mCameraRotationY)
    z = mCameraRadius * math.sin(mCameraRotationY)
    pos = D3DXVECTOR3(x, mCameraHeight, z)
    target = D3DXVECTOR3(0.0, 0.0, 0.0)
    up = D3DXVECTOR3(0.0, 1.0, 0.0)
    D3DXMatrixLookAtLH(mView, pos, target, up)


def buildProjMtx():
    w = float(Width)
    h = float(Height)
    D3DXMatrixPerspectiveFovLH(mProj, D3DX_PI * 0.25, w / h, 1.0, 5000.0)


def Setup():
    VertexCol.Decl = Device.CreateVertexDeclaration(VertexColElements)
    buildVertexBuffer()
    buildIndexBuffer()
    buildProjMtx()
    # disable lighting
    Device.SetRenderState(D3DRS_LIGHTING, False)
    return True


def Cleanup():
    d3d.Release(mVB)
    d3d.Release(mIB)
    d3d.Release(VertexCol.Decl)


def Display(timeDelta):
    buildViewMtx()
    Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffeeeeee, 1.0, 0)
    Device.BeginScene()

    # Let Direct3D know the vertex buffer, index buffer and vertex declaration we are using.
    Device.SetStreamSource(0, mVB, 0, sizeof(VertexCol))
    Device.SetIndices(mIB)
    Device.SetVertexDeclaration(VertexCol.Decl)

    # color.fx multiplies by gWVP = View x Proj; the fixed-function pipeline does the same.
    Device.SetTransform(D3DTS_VIEW, mView)
    Device.SetTransform(D3DTS_PROJECTION, mProj)
    Device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 8, 0, 12)

    Device.EndScene()
    Device.Present(None, None, None, None)


def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    global Device
    args = d3d.sample_arguments(argv, "color_cube")
    Device = d3d.InitD3D(None, Width, Height, True, args.device_type, window=args.window)
    Setup()
    d3d.EnterMsgLoop(Display, frames=args.frames, dt=args.dt)
    frame = d3d.Frame(Device)
    if args.out:
        d3d.SaveFrame(Device, args.out)
    Cleanup()
    Device.Release()
    return frame


if __name__ == "__main__":
    main(sys.argv[1:])
