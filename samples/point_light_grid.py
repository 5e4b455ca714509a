"""Point Light Grid (the lecture's "Point Light Demo"; Luna, Introduction to 3D Game Programming
with DirectX 9.0c: A Shader Approach, chapter 10, PointLightDemo), ported to the
fixed-function pipeline, Gouraud and per-pixel Phong side by side.

The book's scene: a GenTriGrid of 100x100 vertices with spacing 1 (VertexPN, every normal up,
a vertex declaration, DWORD indices copied into a 16-bit index buffer), 14 red cylinders
D3DXCreateCylinder(1, 1, 6, 20, 20) stood up with RotationX(pi/2) and translated to
(+-10, 3, z), 14 green spheres D3DXCreateSphere(1, 20, 20) at (+-10, 7.5, z), z = -30..30 step
10; the lecture's Mtrl values (grid BLUE/BLUE/WHITE power 16, cylinders RED/RED/WHITE 8,
spheres GREEN/GREEN/WHITE 8) sent with SetMaterial (emissive black); camera on a circle of
radius 50 at height 20, angle 1.2*pi, fov pi/4, near 1, far 5000; white clear. The book draws
it through pointlight.fx; here the same light is a D3DLIGHT_POINT at (0, 3, 0) with ambient 0.4,
diffuse 1, specular 1, attenuation (1, 0, 0) and Range 1000 (covering the scene), global
ambient 0 (the light's ambient carries the 0.4), SPECULARENABLE TRUE. As in the demo the light
slides along the aisle, z = 25*sin(theta), theta += dt; the default single frame with dt = 0
leaves it at (0, 3, 0).

One difference from the .fx: the fixed-function pipeline's specular term uses Blinn's half
vector, (N.H)^p, while pointlight.fx uses the Phong reflection vector, (R.V)^p. Both peak at
the mirror point, but the lobes differ in shape. With the light only 3 units above the grid,
for grid points between the light and the camera L and V nearly cancel sideways, H stays close
to the normal, and the Blinn glare stretches from the mirror point all the way to the bottom
of the frame as a whitish fan (red and green still about 107 at the bottom centre, where the
.fx's (R.V)^16 gives about 6). The highlights on the pillars and balls are broader too, and
there is no specular where N.L <= 0 (D3D skips it there; the .fx does not).

--shade gouraud draws the per-vertex lighting of the book, --shade phong the same scene with
D3DRS_SHADEMODE = D3DSHADE_PHONG (d3d9emu's extension: the same fixed-function equation,
Blinn half vector included, evaluated per pixel from interpolated camera-space positions and
normals; "Phong" is the shading, not the reflection model), each 800x600. The default,
--shade both, makes one 1600x600 back buffer and draws the scene twice through two 800x600
viewports (Clear clears just the viewport): Gouraud on the left, Phong on the right.

A correct frame (each half): a white sky band across the top (above the far grid edge, y < 142
at px x = 333); a large blue grid, saturated blue under the light at the centre of the half
(px (400,300)), fading with N.L = 3/sqrt(9+r^2) toward dark blue (0,0,102) far out (about 185
at r = 9, 130 at r = 25, 126 in the bottom corners); a white specular glare peaking on the grid
at the mirror point px (400,337) and fanning out toward the bottom edge; two rows of red pillars
topped by green balls running diagonally from the lower right (near) to the upper left (far).
The far row (x = +10) shows its aisle side, bright red and green with white highlights; the near
row (x = -10) shows its outer side, flat dark red (102,0,0) and dark green (0,102,0). The Phong
half has the same colours, with a smooth glare (no traces of the grid's triangle diagonals),
and narrower, cleaner highlight streaks on the pillars and spots on the balls instead of
per-face bands.

    python samples/point_light_grid.py --out point_light_grid.png [--shade both|gouraud|phong]
"""
import math
import sys

from d3d9emu import *
from d3d9emu import app as d3d

Device = None
Width = 800          # one view; --shade both makes the back buffer twice as wide
Height = 600
Shade = "both"

# d3dUtil.h
WHITE = D3DXCOLOR(1.0, 1.0, 1.0, 1.0)
BLACK = D3DXCOLOR(0.0, 0.0, 0.0, 1.0)
RED = D3DXCOLOR(1.0, 0.0, 0.0, 1.0)
GREEN = D3DXCOLOR(0.0, 1.0, 0.0, 1.0)
BLUE = D3DXCOLOR(0.0, 0.0, 1.0, 1.0)


class Mtrl:
    def __init__(self, a=WHITE, d=WHITE, s=WHITE, power=8.0):
        self.ambient = a
        self.diffuse = d
        self.spec = s
        self.specPower = power


def GenTriGrid(numVertRows, numVertCols, dx, dz, center, verts, indices):
    numVertices = numVertRows * numVertCols
    numCellRows = numVertRows - 1
    numCellCols = numVertCols - 1

    numTris = numCellRows * numCellCols * 2

    width = float(numCellCols) * dx
    depth = float(numCellRows) * dz

    # Build vertices: the grid on the xz-plane, row by row from the top (+z) down, centred on
    # the origin, then translated to 'center'.
    verts[:] = [D3DXVECTOR3() for _ in range(numVertices)]

    # Offsets to translate the grid from quadrant 4 to the centre of the coordinate system.
    xOffset = -width * 0.5
    zOffset = depth * 0.5

    T = D3DXMATRIX()
    D3DXMatrixTranslation(T, center.x, center.y, center.z)
    k = 0
    for i in range(numVertRows):
        for j in range(numVertCols):
            # Negate the depth coordinate to put it in quadrant four, then offset to centre
            # it about the coordinate system.
            verts[k].x = j * dx + xOffset
            verts[k].z = -i * dz + zOffset
            verts[k].y = 0.0

            # Translate so that the centre of the grid is at 'center'.
            D3DXVec3TransformCoord(verts[k], verts[k], T)

            k += 1  # next vertex

    # Build indices: two clockwise triangles per quad.
    indices[:] = [0] * (numTris * 3)
    k = 0
    for i in range(numCellRows):
        for j in range(numCellCols):
            indices[k] = i * numVertCols + j
            indices[k + 1] = i * numVertCols + j + 1
            indices[k + 2] = (i + 1) * numVertCols + j

            indices[k + 3] = (i + 1) * numVertCols + j
            indices[k + 4] = i * numVertCols + j + 1
            indices[k + 5] = (i + 1) * numVertCols + j + 1

            k += 6  # next quad


# Vertex.h
class VertexPN(Structure):
    _fields_ = [("pos", D3DXVECTOR3), ("normal", D3DXVECTOR3)]
    Decl = None


VertexPNElements = [
    D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
    D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_NORMAL, 0),
    D3DDECL_END(),
]

# PointLightDemo members
mNumGridVertices = 0
mNumGridTriangles = 0
mVB = None
mIB = None
mCylinder = None
mSphere = None

mLightPosW = D3DXVECTOR3(0.0, 3.0, 0.0)
mLightTheta = 0.0
mAmbientLight = WHITE * 0.4
mDiffuseLight = WHITE
mSpecLight = WHITE
mAttenuation012 = D3DXVECTOR3(1.0, 0.0, 0.0)

mGridMtrl = Mtrl(BLUE, BLUE, WHITE, 16.0)
mCylinderMtrl = Mtrl(RED, RED, WHITE, 8.0)
mSphereMtrl = Mtrl(GREEN, GREEN, WHITE, 8.0)

mCameraRotationY = 1.2 * D3DX_PI
mCameraRadius = 50.0
mCameraHeight = 20.0
mView = D3DXMATRIX()
mProj = D3DXMATRIX()


def buildGeoBuffers():
    global mNumGridVertices, mNumGridTriangles, mVB, mIB
    verts = []
    indices = []

    GenTriGrid(100, 100, 1.0, 1.0, D3DXVECTOR3(0.0, 0.0, 0.0), verts, indices)

    # Save vertex count and triangle count for DrawIndexedPrimitive arguments.
    mNumGridVertices = 100 * 100
    mNumGridTriangles = 99 * 99 * 2

    # Obtain a new vertex buffer and write the grid's vertex data.
    mVB = Device.CreateVertexBuffer(mNumGridVertices * sizeof(VertexPN), D3DUSAGE_WRITEONLY,
                                    0, D3DPOOL_MANAGED, None)
    v = mVB.Lock(0, 0, 0, VertexPN)
    for i in range(mNumGridVertices):
        v[i].pos = verts[i]
        v[i].normal = D3DXVECTOR3(0.0, 1.0, 0.0)
    mVB.Unlock()

    # Obtain a new index buffer and write the grid's index data.
    mIB = Device.CreateIndexBuffer(mNumGridTriangles * 3 * sizeof(WORD), D3DUSAGE_WRITEONLY,
                                   D3DFMT_INDEX16, D3DPOOL_MANAGED, None)
    k = mIB.Lock(0, 0, 0)
    for i in range(mNumGridTriangles * 3):
        k[i] = indices[i]      # (WORD)indices[i]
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


def setLight():
    # pointlight.fx's gAmbientLight, gDiffuseLight, gSpecLight, gLightPosW and gAttenuation012
    # as one fixed-function point light.
    light = D3DLIGHT9()
    ZeroMemory(light, sizeof(light))
    light.Type = D3DLIGHT_POINT
    light.Ambient = mAmbientLight
    light.Diffuse = mDiffuseLight
    light.Specular = mSpecLight
    light.Position = mLightPosW
    light.Range = 1000.0
    light.Attenuation0 = mAttenuation012.x
    light.Attenuation1 = mAttenuation012.y
    light.Attenuation2 = mAttenuation012.z
    Device.SetLight(0, light)
    Device.LightEnable(0, True)


def setMtrl(m):
    # pointlight.fx's gAmbientMtrl, gDiffuseMtrl, gSpecMtrl and gSpecPower as a D3DMATERIAL9.
    mtrl = D3DMATERIAL9()
    mtrl.Ambient = m.ambient
    mtrl.Diffuse = m.diffuse
    mtrl.Specular = m.spec
    mtrl.Emissive = BLACK
    mtrl.Power = m.specPower
    Device.SetMaterial(mtrl)


def Setup():
    VertexPN.Decl = Device.CreateVertexDeclaration(VertexPNElements)

    global mCylinder, mSphere
    mCylinder = D3DXCreateCylinder(Device, 1.0, 1.0, 6.0, 20, 20, None, None)
    mSphere = D3DXCreateSphere(Device, 1.0, 20, 20, None, None)

    buildGeoBuffers()
    buildProjMtx()

    Device.SetRenderState(D3DRS_LIGHTING, True)
    Device.SetRenderState(D3DRS_AMBIENT, 0)
    Device.SetRenderState(D3DRS_SPECULARENABLE, True)
    return True


def Cleanup():
    d3d.Release(mVB)
    d3d.Release(mIB)
    d3d.Release(mCylinder)
    d3d.Release(mSphere)
    d3d.Release(VertexPN.Decl)


def updateScene(dt):
    global mLightTheta
    # No input headless: the camera keeps its starting place. The light slides along the aisle.
    mLightTheta += dt
    if mLightTheta >= 2.0 * D3DX_PI:
        mLightTheta = 0.0
    mLightPosW.z = 25.0 * math.sin(mLightTheta)

    buildViewMtx()


def drawGrid():
    Device.SetStreamSource(0, mVB, 0, sizeof(VertexPN))
    Device.SetIndices(mIB)
    Device.SetVertexDeclaration(VertexPN.Decl)

    W = D3DXMATRIX()
    D3DXMatrixIdentity(W)
    Device.SetTransform(D3DTS_WORLD, W)
    setMtrl(mGridMtrl)

    Device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, mNumGridVertices, 0, mNumGridTriangles)


def drawCylinders():
    T = D3DXMATRIX()
    R = D3DXMATRIX()

    D3DXMatrixRotationX(R, D3DX_PI * 0.5)

    setMtrl(mCylinderMtrl)
    for z in range(-30, 31, 10):
        D3DXMatrixTranslation(T, -10.0, 3.0, float(z))
        Device.SetTransform(D3DTS_WORLD, R * T)
        mCylinder.DrawSubset(0)

        D3DXMatrixTranslation(T, 10.0, 3.0, float(z))
        Device.SetTransform(D3DTS_WORLD, R * T)
        mCylinder.DrawSubset(0)


def drawSpheres():
    T = D3DXMATRIX()

    setMtrl(mSphereMtrl)
    for z in range(-30, 31, 10):
        D3DXMatrixTranslation(T, -10.0, 7.5, float(z))
        Device.SetTransform(D3DTS_WORLD, T)
        mSphere.DrawSubset(0)

        D3DXMatrixTranslation(T, 10.0, 7.5, float(z))
        Device.SetTransform(D3DTS_WORLD, T)
        mSphere.DrawSubset(0)


def views():
    """(viewport, shade mode) for each view: one view, or Gouraud left and Phong right."""
    modes = {"gouraud": [D3DSHADE_GOURAUD], "phong": [D3DSHADE_PHONG],
             "both": [D3DSHADE_GOURAUD, D3DSHADE_PHONG]}[Shade]
    out = []
    for i, mode in enumerate(modes):
        vp = D3DVIEWPORT9()
        vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ = i * Width, 0, Width, Height, 0.0, 1.0
        out.append((vp, mode))
    return out


def drawScene():
    Device.BeginScene()

    Device.SetTransform(D3DTS_VIEW, mView)
    Device.SetTransform(D3DTS_PROJECTION, mProj)
    setLight()

    for vp, mode in views():
        # Clear clears the current viewport only.
        Device.SetViewport(vp)
        Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffffffff, 1.0, 0)
        Device.SetRenderState(D3DRS_SHADEMODE, mode)

        drawGrid()
        drawCylinders()
        drawSpheres()

    Device.EndScene()
    Device.Present(None, None, None, None)


def Display(timeDelta):
    updateScene(timeDelta)
    drawScene()
    return True


def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array
    (1600x600 for --shade both, 800x600 otherwise)."""
    global Device, Shade, mLightTheta
    args = d3d.sample_arguments(argv, "point_light_grid", options=[(
        "--shade", dict(choices=("both", "gouraud", "phong"), default="both",
                        help="Gouraud (per vertex), Phong (per pixel), or both side by side (default)"))])
    Shade = args.shade
    mLightTheta = 0.0
    mLightPosW.z = 0.0
    Device = d3d.InitD3D(None, Width * (2 if Shade == "both" else 1), Height, True, args.device_type,
                         window=args.window)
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
