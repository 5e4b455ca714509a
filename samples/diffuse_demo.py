"""Diffuse Demo (Luna, Introduction to 3D Game Programming with DirectX 9.0c: A Shader Approach,
chapter 10, DiffuseDemo), ported line for line on book 2's framework (D3DApp, GfxStats,
DirectInput) and drawn through samples/fx/diffuse.fx.

D3DXCreateTeapot with world identity; the camera on a circle of radius 10 at height 5, angle
1.2*pi; light grey clear (0xffeeeeee). gLightVecW (0, 0, -1) points toward the light (which
sits on the -z side), the material's diffuse colour is blue, the light's white. The vertex
shader computes max(N.L, 0) (Md*Ld).rgb per vertex, alpha Md.a; the pixel shader passes it on.

A correct frame: a blue teapot, spout to the right, on the light grey background, lit from the
-z side: the parts facing the light bright blue (up to (0,0,255)), fading with N.L to pure
black (0,0,0) on the side away from the light (there is no ambient term); the GfxStats text
(2,256 triangles, 1,178 vertices) in black at the top left.

Input is DirectInput's (book 2's class): W/S raise and lower the camera, mouse x orbits it,
mouse y changes the radius; headless, --orbit DX moves the mouse DX units in x every frame.

    python samples/diffuse_demo.py --out diffuse_demo.png [--frames N --dt S --orbit DX]
"""
import math
import os
import sys

from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import BLUE, WHITE, D3DApp, DirectInput, GfxStats, ReleaseCOM

FX_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fx")


class DiffuseDemo(D3DApp):
    def __init__(self, hInstance, winCaption, devType, requestedVP):
        D3DApp.__init__(self, hInstance, winCaption, devType, requestedVP)
        if not self.checkDeviceCaps():
            print("checkDeviceCaps() Failed", file=sys.stderr)
            app.PostQuitMessage(0)

        self.mGfxStats = GfxStats()

        self.mCameraRadius = 10.0
        self.mCameraRotationY = 1.2 * D3DX_PI
        self.mCameraHeight = 5.0

        self.mLightVecW = D3DXVECTOR3(0.0, 0.0, -1.0)
        self.mDiffuseMtrl = D3DXCOLOR(0.0, 0.0, 1.0, 1.0)
        self.mDiffuseLight = D3DXCOLOR(1.0, 1.0, 1.0, 1.0)

        self.mWorld = D3DXMATRIX()
        self.mView = D3DXMATRIX()
        self.mProj = D3DXMATRIX()
        D3DXMatrixIdentity(self.mWorld)

        self.mTeapot = D3DXCreateTeapot(app.gd3dDevice, None)

        self.buildFX()

        self.mGfxStats.addVertices(self.mTeapot.GetNumVertices())
        self.mGfxStats.addTriangles(self.mTeapot.GetNumFaces())

        self.onResetDevice()

    def Release(self):
        """The book's destructor."""
        self.mGfxStats.Release()
        self.mFX = ReleaseCOM(self.mFX)
        self.mTeapot = ReleaseCOM(self.mTeapot)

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

        # Setup the rendering FX.
        HR(self.mFX.SetTechnique(self.mhTech))
        HR(self.mFX.SetMatrix(self.mhWVP, self.mWorld * self.mView * self.mProj))
        worldInverseTranspose = D3DXMATRIX()
        D3DXMatrixInverse(worldInverseTranspose, 0, self.mWorld)
        D3DXMatrixTranspose(worldInverseTranspose, worldInverseTranspose)
        HR(self.mFX.SetMatrix(self.mhWorldInverseTranspose, worldInverseTranspose))
        HR(self.mFX.SetValue(self.mhLightVecW, self.mLightVecW, sizeof(D3DXVECTOR3)))
        HR(self.mFX.SetValue(self.mhDiffuseMtrl, self.mDiffuseMtrl, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhDiffuseLight, self.mDiffuseLight, sizeof(D3DXCOLOR)))

        # Begin passes.
        numPasses = self.mFX.Begin(0)
        for i in range(numPasses):
            HR(self.mFX.BeginPass(i))
            HR(self.mTeapot.DrawSubset(0))
            HR(self.mFX.EndPass())
        HR(self.mFX.End())

        self.mGfxStats.display()

        HR(app.gd3dDevice.EndScene())

        # Present the backbuffer.
        HR(app.gd3dDevice.Present(0, 0, 0, 0))

    def buildFX(self):
        # Create the FX from a .fx file.
        self.mFX, errors = D3DXCreateEffectFromFile(app.gd3dDevice, os.path.join(FX_DIR, "diffuse.fx"),
                                                    None, None, D3DXSHADER_DEBUG, None)
        if errors:
            print(str(errors), file=sys.stderr)        # the book shows a MessageBox

        # Obtain handles.
        self.mhTech = self.mFX.GetTechniqueByName("DiffuseTech")
        self.mhWVP = self.mFX.GetParameterByName(None, "gWVP")
        self.mhLightVecW = self.mFX.GetParameterByName(None, "gLightVecW")
        self.mhDiffuseMtrl = self.mFX.GetParameterByName(None, "gDiffuseMtrl")
        self.mhDiffuseLight = self.mFX.GetParameterByName(None, "gDiffuseLight")
        self.mhWorldInverseTranspose = self.mFX.GetParameterByName(None, "gWorldInverseTranspose")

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
    theApp = DiffuseDemo(None, "Diffuse Demo", args.device_type, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp

    di = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    app.gDInput = di

    return app.run_sample(theApp, args)


def main(argv=None):
    """Run the demo headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    return WinMain(app.sample_arguments(argv, "diffuse_demo", shaders=True, book2=True))


if __name__ == "__main__":
    main(sys.argv[1:])
