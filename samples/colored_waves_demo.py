"""Colored Waves Demo (Luna, Introduction to 3D Game Programming with DirectX 9.0c: A Shader
Approach, chapter 9, ColoredWavesDemo), ported line for line on book 2's framework (D3DApp,
GfxStats, DirectInput) and drawn through samples/fx/heightcolor.fx.

A GenTriGrid of 100x100 VertexPos vertices with spacing 0.5 (49.5 x 49.5 units, 19,602
triangles); the camera on a circle of radius 25 at height 15, angle 1.2*pi; white clear. The
vertex shader displaces each vertex to y = sum of two circular sine waves 0.8 sin(d - t) +
0.2 sin(8d - 8t + 1) of the distance d from the origin and the time gTime (the demo adds dt
every frame), with static arrays and a two-iteration loop, and colours it by |y| in bands:
<= 0.2 black, <= 0.5 blue, <= 0.8 green, <= 1.0 red, else yellow. The pass sets FillMode =
WireFrame, and End puts solid fill back.

A correct frame: a wireframe grid seen from above at an angle, filling the lower part of the
frame on white, rippling in concentric rings around its centre (the origin, at the screen
centre): yellow and red crests, green and blue flanks, black troughs near y = 0, the rings
closer together and smaller where the short wave dominates; the GfxStats text (19,602
triangles, 10,000 vertices) in black at the top left. --frames N --dt S move the waves outward
(gTime = N*S).

Input is DirectInput's (book 2's class): W/S raise and lower the camera, mouse x orbits it,
mouse y changes the radius; headless, --orbit DX moves the mouse DX units in x every frame.

    python samples/colored_waves_demo.py --out colored_waves_demo.png [--frames N --dt S --orbit DX]
"""
import math
import os
import sys

from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import (D3DApp, DestroyAllVertexDeclarations, DirectInput, GenTriGrid, GfxStats,
                         InitAllVertexDeclarations, ReleaseCOM, VertexPos)

FX_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fx")


class ColoredWavesDemo(D3DApp):
    def __init__(self, hInstance, winCaption, devType, requestedVP):
        D3DApp.__init__(self, hInstance, winCaption, devType, requestedVP)
        if not self.checkDeviceCaps():
            print("checkDeviceCaps() Failed", file=sys.stderr)
            app.PostQuitMessage(0)

        InitAllVertexDeclarations()

        self.mGfxStats = GfxStats()

        self.mCameraRadius = 25.0
        self.mCameraRotationY = 1.2 * D3DX_PI
        self.mCameraHeight = 15.0
        self.mTime = 0.0

        self.mView = D3DXMATRIX()
        self.mProj = D3DXMATRIX()

        self.buildGeoBuffers()
        self.buildFX()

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

        # Accumulate time for simulation.
        self.mTime += dt

        # The camera position/orientation relative to world space can change every frame
        # based on input, so rebuild the view matrix every frame with the latest changes.
        self.buildViewMtx()

    def drawScene(self):
        # Clear the backbuffer and depth buffer.
        HR(app.gd3dDevice.Clear(0, 0, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffffffff, 1.0, 0))

        HR(app.gd3dDevice.BeginScene())

        # Let Direct3D know the vertex buffer, index buffer and vertex declaration we are using.
        HR(app.gd3dDevice.SetStreamSource(0, self.mVB, 0, sizeof(VertexPos)))
        HR(app.gd3dDevice.SetIndices(self.mIB))
        HR(app.gd3dDevice.SetVertexDeclaration(VertexPos.Decl))

        # Setup the rendering FX.
        HR(self.mFX.SetTechnique(self.mhTech))
        HR(self.mFX.SetMatrix(self.mhWVP, self.mView * self.mProj))
        HR(self.mFX.SetFloat(self.mhTime, self.mTime))

        # Begin passes.
        numPasses = self.mFX.Begin(0)
        for i in range(numPasses):
            HR(self.mFX.BeginPass(i))
            HR(app.gd3dDevice.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, self.mNumVertices, 0,
                                                   self.mNumTriangles))
            HR(self.mFX.EndPass())
        HR(self.mFX.End())

        self.mGfxStats.display()

        HR(app.gd3dDevice.EndScene())

        # Present the backbuffer.
        HR(app.gd3dDevice.Present(0, 0, 0, 0))

    def buildGeoBuffers(self):
        verts = []
        indices = []

        GenTriGrid(100, 100, 0.5, 0.5, D3DXVECTOR3(0.0, 0.0, 0.0), verts, indices)

        # Save vertex count and triangle count for DrawIndexedPrimitive arguments.
        self.mNumVertices = 100 * 100
        self.mNumTriangles = 99 * 99 * 2

        self.mGfxStats.addVertices(self.mNumVertices)
        self.mGfxStats.addTriangles(self.mNumTriangles)

        # Obtain a pointer to a new vertex buffer.
        self.mVB = app.gd3dDevice.CreateVertexBuffer(self.mNumVertices * sizeof(VertexPos), D3DUSAGE_WRITEONLY,
                                                     0, D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the grid's vertex data.
        v = self.mVB.Lock(0, 0, 0, VertexPos)
        for i in range(self.mNumVertices):
            v[i].pos = verts[i]
        HR(self.mVB.Unlock())

        # Obtain a pointer to a new index buffer.
        self.mIB = app.gd3dDevice.CreateIndexBuffer(self.mNumTriangles * 3 * sizeof(WORD), D3DUSAGE_WRITEONLY,
                                                    D3DFMT_INDEX16, D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the grid's index data.
        k = self.mIB.Lock(0, 0, 0)
        for i in range(self.mNumTriangles * 3):
            k[i] = indices[i]          # (WORD)indices[i]
        HR(self.mIB.Unlock())

    def buildFX(self):
        # Create the FX from a .fx file.
        self.mFX, errors = D3DXCreateEffectFromFile(app.gd3dDevice, os.path.join(FX_DIR, "heightcolor.fx"),
                                                    None, None, D3DXSHADER_DEBUG, None)
        if errors:
            print(str(errors), file=sys.stderr)        # the book shows a MessageBox

        # Obtain handles.
        self.mhTech = self.mFX.GetTechniqueByName("HeightColorTech")
        self.mhWVP = self.mFX.GetParameterByName(None, "gWVP")
        self.mhTime = self.mFX.GetParameterByName(None, "gTime")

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
    theApp = ColoredWavesDemo(None, "Colored Waves Demo", args.device_type, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp

    di = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    app.gDInput = di

    return app.run_sample(theApp, args)


def main(argv=None):
    """Run the demo headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    return WinMain(app.sample_arguments(argv, "colored_waves_demo", shaders=True, book2=True))


if __name__ == "__main__":
    main(sys.argv[1:])
