"""Colored Cube Demo (the lecture's "Color Cube Demo"; Luna, Introduction to 3D Game Programming
with DirectX 9.0c: A Shader Approach, chapter 9, ColoredCubeDemo), ported line for line on book
2's framework (D3DApp, GfxStats, DirectInput) and drawn through samples/fx/color.fx.

Eight VertexCol corners of the cube [-1, 1]^3 (Vertex.h: POSITION0 FLOAT3 and COLOR0 as a
D3DDECLTYPE_D3DCOLOR element), each with its own colour, 36 16-bit indices (12 clockwise
triangles), world identity; the camera on a circle of radius 10 at height 5, angle 1.2*pi;
light grey clear (0xffeeeeee). ColorVS transforms by gWVP and passes the vertex colour (the
D3DCOLOR unpacked to float4 (r, g, b, a) in [0, 1]) through; samples/color_cube.py draws the
same frame through the fixed-function pipeline.

A correct frame: the cube in the middle of the light grey background, three faces visible (top,
-z, -x); the nearest vertical edge runs from a black top corner (about px (417,279)) down to a
white bottom corner (about (415,406)); the faces blend black-red-green-white (right),
black-yellow-blue-white (left) and black-red-cyan-yellow (top, the cyan corner about
(387,208)); the GfxStats text (12 triangles, 8 vertices) in black at the top left.

Input is DirectInput's (book 2's class): W/S raise and lower the camera, mouse x orbits it,
mouse y changes the radius; headless, --orbit DX moves the mouse DX units in x every frame.

    python samples/colored_cube_demo.py --out colored_cube_demo.png [--frames N --dt S --orbit DX]
"""
import math
import os
import sys

from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import (BLACK, BLUE, CYAN, GREEN, MAGENTA, RED, WHITE, YELLOW, D3DApp, DestroyAllVertexDeclarations,
                         DirectInput, GfxStats, InitAllVertexDeclarations, ReleaseCOM, VertexCol)

FX_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fx")


class ColoredCubeDemo(D3DApp):
    def __init__(self, hInstance, winCaption, devType, requestedVP):
        D3DApp.__init__(self, hInstance, winCaption, devType, requestedVP)
        if not self.checkDeviceCaps():
            print("checkDeviceCaps() Failed", file=sys.stderr)
            app.PostQuitMessage(0)

        InitAllVertexDeclarations()

        self.mGfxStats = GfxStats()

        self.mCameraRadius = 10.0
        self.mCameraRotationY = 1.2 * D3DX_PI
        self.mCameraHeight = 5.0

        self.mView = D3DXMATRIX()
        self.mProj = D3DXMATRIX()

        self.buildVertexBuffer()
        self.buildIndexBuffer()
        self.buildFX()

        self.mGfxStats.addVertices(8)
        self.mGfxStats.addTriangles(12)

        self.onResetDevice()

    def Release(self):
        """The book's destructor."""
        self.mGfxStats.Release()
        self.mVB = ReleaseCOM(self.mVB)
        self.mIB = ReleaseCOM(self.mIB)
        self.mFX = ReleaseCOM(self.mFX)
        DestroyAllVertexDeclarations()
    def checkDeviceCaps(self):
        caps = app.gd3dDevice.GetDeviceCaps()
        # Check for vertex shader version 2.0 support.
        if caps.VertexShaderVersion < D3DVS_VERSION(2, 0):
            return False
        # Check for pixel shader version 2.0 support.
        if caps.PixelShaderVersion < D3DPS_VERSION(2, 0):
            return False
        return True

    def onLostDevice(self):
        self.mGfxStats.onLostDevice()
        HR(self.mFX.OnLostDevice())

    def onResetDevice(self):
        self.mGfxStats.onResetDevice()
        HR(self.mFX.OnResetDevice())

        # The aspect ratio depends on the back buffer dimensions, which can change after a
        # reset, so rebuild the projection matrix.
        self.buildProjMtx()

    def updateScene(self, dt):
        self.mGfxStats.update(dt)

        # Get snapshot of input devices.
        app.gDInput.poll()

        # Check input.
        if app.gDInput.keyDown(DIK_W):
            self.mCameraHeight += 25.0 * dt
        if app.gDInput.keyDown(DIK_S):
            self.mCameraHeight -= 25.0 * dt

        # Divide by 50 to make mouse less sensitive.
        self.mCameraRotationY += app.gDInput.mouseDX() / 100.0
        self.mCameraRadius += app.gDInput.mouseDY() / 25.0

        # If we rotate over 360 degrees, just roll back to 0.
        if abs(self.mCameraRotationY) >= 2.0 * D3DX_PI:
            self.mCameraRotationY = 0.0

        # Don't let radius get too small.
        if self.mCameraRadius < 5.0:
            self.mCameraRadius = 5.0

        # The camera position/orientation relative to world space can change every frame
        # based on input, so rebuild the view matrix every frame with the latest changes.
        self.buildViewMtx()

    def drawScene(self):
        # Clear the backbuffer and depth buffer.
        HR(app.gd3dDevice.Clear(0, 0, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffeeeeee, 1.0, 0))

        HR(app.gd3dDevice.BeginScene())

        # Let Direct3D know the vertex buffer, index buffer and vertex declaration we are using.
        HR(app.gd3dDevice.SetStreamSource(0, self.mVB, 0, sizeof(VertexCol)))
        HR(app.gd3dDevice.SetIndices(self.mIB))
        HR(app.gd3dDevice.SetVertexDeclaration(VertexCol.Decl))

        # Setup the rendering FX.
        HR(self.mFX.SetTechnique(self.mhTech))
        HR(self.mFX.SetMatrix(self.mhWVP, self.mView * self.mProj))

        # Begin passes.
        numPasses = self.mFX.Begin(0)
        for i in range(numPasses):
            HR(self.mFX.BeginPass(i))
            HR(app.gd3dDevice.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 8, 0, 12))
            HR(self.mFX.EndPass())
        HR(self.mFX.End())

        self.mGfxStats.display()

        HR(app.gd3dDevice.EndScene())

        # Present the backbuffer.
        HR(app.gd3dDevice.Present(0, 0, 0, 0))

    def buildVertexBuffer(self):
        # Obtain a pointer to a new vertex buffer.
        self.mVB = app.gd3dDevice.CreateVertexBuffer(8 * sizeof(VertexCol), D3DUSAGE_WRITEONLY, 0,
                                                     D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the cube's vertex data.
        v = self.mVB.Lock(0, 0, 0, VertexCol)
        v[0] = VertexCol(-1.0, -1.0, -1.0, WHITE)
        v[1] = VertexCol(-1.0, 1.0, -1.0, BLACK)
        v[2] = VertexCol(1.0, 1.0, -1.0, RED)
        v[3] = VertexCol(1.0, -1.0, -1.0, GREEN)
        v[4] = VertexCol(-1.0, -1.0, 1.0, BLUE)
        v[5] = VertexCol(-1.0, 1.0, 1.0, YELLOW)
        v[6] = VertexCol(1.0, 1.0, 1.0, CYAN)
        v[7] = VertexCol(1.0, -1.0, 1.0, MAGENTA)
        HR(self.mVB.Unlock())

    def buildIndexBuffer(self):
        # Obtain a pointer to a new index buffer.
        self.mIB = app.gd3dDevice.CreateIndexBuffer(36 * sizeof(WORD), D3DUSAGE_WRITEONLY, D3DFMT_INDEX16,
                                                    D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the cube's index data.
        k = self.mIB.Lock(0, 0, 0)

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

        HR(self.mIB.Unlock())

    def buildFX(self):
        # Create the FX from a .fx file.
        self.mFX, errors = D3DXCreateEffectFromFile(app.gd3dDevice, os.path.join(FX_DIR, "color.fx"),
                                                    None, None, D3DXSHADER_DEBUG, None)
        if errors:
            print(str(errors), file=sys.stderr)        # the book shows a MessageBox

        # Obtain handles.
        self.mhTech = self.mFX.GetTechniqueByName("ColorTech")
        self.mhWVP = self.mFX.GetParameterByName(None, "gWVP")

    def buildViewMtx(self):
        x = self.mCameraRadius * math.cos(self.mCameraRotationY)
        z = self.mCameraRadius * math.sin(self.mCameraRotationY)
        pos = D3DXVECTOR3(x, self.mCameraHeight, z)
        target = D3DXVECTOR3(0.0, 0.0, 0.0)
        up = D3DXVECTOR3(0.0, 1.0, 0.0)
        D3DXMatrixLookAtLH(self.mView, pos, target, up)

    def buildProjMtx(self):
        w = float(self.md3dPP.BackBufferWidth)
        h = float(self.md3dPP.BackBufferHeight)
        D3DXMatrixPerspectiveFovLH(self.mProj, D3DX_PI * 0.25, w / h, 1.0, 5000.0)


def WinMain(args):
    theApp = ColoredCubeDemo(None, "Colored Cube Demo", args.device_type, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp

    di = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    app.gDInput = di

    return app.run_sample(theApp, args)


def main(argv=None):
    """Run the demo headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    return WinMain(app.sample_arguments(argv, "colored_cube_demo", shaders=True, book2=True))


if __name__ == "__main__":
    main(sys.argv[1:])
