"""Spotlight Demo (the lecture's "Spot Light Demo"; Luna, Introduction to 3D Game Programming
with DirectX 9.0c: A Shader Approach, chapter 10, SpotlightDemo), ported line for line on book
2's framework (D3DApp, GfxStats, DirectInput) and drawn through samples/fx/spotlight.fx.

The Point Light Demo's scene, materials, light colours, attenuation (1, 0, 0), camera (radius
50, height 20, angle 1.2*pi, looking at the origin through D3DXMatrixLookAtLH) and white clear;
the light is a headlight: buildViewMtx puts gLightPosW at the eye and gLightDirW along
normalize(target - eye), with gSpotPower 16. spotlight.fx lights per vertex and multiplies the
whole colour, ambient included, by spot = max(-L.d, 0)^16. As in the book the demo never calls
SetTechnique: a new effect's first technique is current.

A correct frame: a bright disc centred on the screen (the grid at the centre about (0,0,197):
0.4 ambient + 0.37 diffuse, scaled by a spot factor near 1), falling off radially to nearly
black in the corners (about 97 at px (200,450), about 24 at the middle of the left and right
edges); the white clear above the far edge of the grid; every pillar and ball lit only where
the cone reaches, with a specular dot dead centre on each ball and a vertical streak down the
middle of each pillar (the light is at the eye), bright near the screen centre and dim
outward; the GfxStats text in black at the top left.

Input is DirectInput's (book 2's class): W/S raise and lower the camera, mouse x orbits it
(and the light with it), mouse y changes the radius, G/H raise and lower the spot power.
Headless, d3d9emu.dinput.script plays it; --orbit DX moves the mouse DX units in x every frame.

    python samples/spot_light_demo.py --out spot_light_demo.png [--frames N --dt S --orbit DX]
"""
import math
import os
import sys

from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import (BLUE, GREEN, RED, WHITE, D3DApp, DirectInput, GfxStats, GenTriGrid, InitAllVertexDeclarations,
                         DestroyAllVertexDeclarations, Mtrl, ReleaseCOM, VertexPN)

FX_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fx")


class SpotlightDemo(D3DApp):
    def __init__(self, hInstance, winCaption, devType, requestedVP):
        D3DApp.__init__(self, hInstance, winCaption, devType, requestedVP)
        if not self.checkDeviceCaps():
            print("checkDeviceCaps() Failed", file=sys.stderr)
            app.PostQuitMessage(0)

        InitAllVertexDeclarations()

        self.mGfxStats = GfxStats()

        self.mCameraRadius = 50.0
        self.mCameraRotationY = 1.2 * D3DX_PI
        self.mCameraHeight = 20.0

        self.mAmbientLight = WHITE * 0.4
        self.mDiffuseLight = WHITE
        self.mSpecLight = WHITE
        self.mAttenuation012 = D3DXVECTOR3(1.0, 0.0, 0.0)
        self.mSpotPower = 16.0

        self.mGridMtrl = Mtrl(BLUE, BLUE, WHITE, 16.0)
        self.mCylinderMtrl = Mtrl(RED, RED, WHITE, 8.0)
        self.mSphereMtrl = Mtrl(GREEN, GREEN, WHITE, 8.0)

        self.mView = D3DXMATRIX()
        self.mProj = D3DXMATRIX()

        self.mCylinder = D3DXCreateCylinder(app.gd3dDevice, 1.0, 1.0, 6.0, 20, 20, None, None)
        self.mSphere = D3DXCreateSphere(app.gd3dDevice, 1.0, 20, 20, None, None)

        self.buildGeoBuffers()
        self.buildFX()

        # drawCylinders and drawSpheres draw 14 of each.
        numCylVerts = self.mCylinder.GetNumVertices() * 14
        numSphereVerts = self.mSphere.GetNumVertices() * 14
        numCylTris = self.mCylinder.GetNumFaces() * 14
        numSphereTris = self.mSphere.GetNumFaces() * 14

        self.mGfxStats.addVertices(self.mNumGridVertices)
        self.mGfxStats.addVertices(numCylVerts)
        self.mGfxStats.addVertices(numSphereVerts)
        self.mGfxStats.addTriangles(self.mNumGridTriangles)
        self.mGfxStats.addTriangles(numCylTris)
        self.mGfxStats.addTriangles(numSphereTris)

        self.onResetDevice()

    def Release(self):
        """The book's destructor."""
        self.mGfxStats.Release()
        self.mVB = ReleaseCOM(self.mVB)
        self.mIB = ReleaseCOM(self.mIB)
        self.mFX = ReleaseCOM(self.mFX)
        self.mCylinder = ReleaseCOM(self.mCylinder)
        self.mSphere = ReleaseCOM(self.mSphere)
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

        # G and H change the spot's power (the book's code: G up, H down), kept in [1, 64].
        if app.gDInput.keyDown(DIK_G):
            self.mSpotPower += 25.0 * dt
        if app.gDInput.keyDown(DIK_H):
            self.mSpotPower -= 25.0 * dt
        if self.mSpotPower < 1.0:
            self.mSpotPower = 1.0
        if self.mSpotPower > 64.0:
            self.mSpotPower = 64.0

        # The camera position/orientation relative to world space can change every frame
        # based on input, so rebuild the view matrix every frame with the latest changes.
        self.buildViewMtx()

    def drawScene(self):
        # Clear the backbuffer and depth buffer.
        HR(app.gd3dDevice.Clear(0, 0, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffffffff, 1.0, 0))

        HR(app.gd3dDevice.BeginScene())

        # Setup the rendering FX.
        HR(self.mFX.SetValue(self.mhAmbientLight, self.mAmbientLight, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhDiffuseLight, self.mDiffuseLight, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhSpecLight, self.mSpecLight, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhAttenuation012, self.mAttenuation012, sizeof(D3DXVECTOR3)))
        HR(self.mFX.SetFloat(self.mhSpotPower, self.mSpotPower))

        # Begin passes.
        numPasses = self.mFX.Begin(0)
        for i in range(numPasses):
            HR(self.mFX.BeginPass(i))

            self.drawGrid()
            self.drawCylinders()
            self.drawSpheres()

            HR(self.mFX.EndPass())
        HR(self.mFX.End())

        self.mGfxStats.display()

        HR(app.gd3dDevice.EndScene())

        # Present the backbuffer.
        HR(app.gd3dDevice.Present(0, 0, 0, 0))

    def buildGeoBuffers(self):
        verts = []
        indices = []

        GenTriGrid(100, 100, 1.0, 1.0, D3DXVECTOR3(0.0, 0.0, 0.0), verts, indices)

        # Save vertex count and triangle count for DrawIndexedPrimitive arguments.
        self.mNumGridVertices = 100 * 100
        self.mNumGridTriangles = 99 * 99 * 2

        # Obtain a pointer to a new vertex buffer.
        self.mVB = app.gd3dDevice.CreateVertexBuffer(self.mNumGridVertices * sizeof(VertexPN), D3DUSAGE_WRITEONLY,
                                                     0, D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the grid's vertex data.
        v = self.mVB.Lock(0, 0, 0, VertexPN)
        for i in range(self.mNumGridVertices):
            v[i].pos = verts[i]
            v[i].normal = D3DXVECTOR3(0.0, 1.0, 0.0)
        HR(self.mVB.Unlock())

        # Obtain a pointer to a new index buffer.
        self.mIB = app.gd3dDevice.CreateIndexBuffer(self.mNumGridTriangles * 3 * sizeof(WORD), D3DUSAGE_WRITEONLY,
                                                    D3DFMT_INDEX16, D3DPOOL_MANAGED, None)

        # Now lock it to obtain a pointer to its internal data, and write the grid's index data.
        k = self.mIB.Lock(0, 0, 0)
        for i in range(self.mNumGridTriangles * 3):
            k[i] = indices[i]          # (WORD)indices[i]
        HR(self.mIB.Unlock())

    def buildFX(self):
        # Create the FX from a .fx file.
        self.mFX, errors = D3DXCreateEffectFromFile(app.gd3dDevice, os.path.join(FX_DIR, "spotlight.fx"),
                                                    None, None, D3DXSHADER_DEBUG, None)
        if errors:
            print(str(errors), file=sys.stderr)        # the book shows a MessageBox

        # Obtain handles.
        self.mhTech = self.mFX.GetTechniqueByName("SpotlightTech")
        self.mhWVP = self.mFX.GetParameterByName(None, "gWVP")
        self.mhWorldInvTrans = self.mFX.GetParameterByName(None, "gWorldInvTrans")
        self.mhEyePos = self.mFX.GetParameterByName(None, "gEyePosW")
        self.mhWorld = self.mFX.GetParameterByName(None, "gWorld")
        self.mhAmbientLight = self.mFX.GetParameterByName(None, "gAmbientLight")
        self.mhDiffuseLight = self.mFX.GetParameterByName(None, "gDiffuseLight")
        self.mhSpecLight = self.mFX.GetParameterByName(None, "gSpecLight")
        self.mhLightPosW = self.mFX.GetParameterByName(None, "gLightPosW")
        self.mhLightDirW = self.mFX.GetParameterByName(None, "gLightDirW")
        self.mhAttenuation012 = self.mFX.GetParameterByName(None, "gAttenuation012")
        self.mhAmbientMtrl = self.mFX.GetParameterByName(None, "gAmbientMtrl")
        self.mhDiffuseMtrl = self.mFX.GetParameterByName(None, "gDiffuseMtrl")
        self.mhSpecMtrl = self.mFX.GetParameterByName(None, "gSpecMtrl")
        self.mhSpecPower = self.mFX.GetParameterByName(None, "gSpecPower")
        self.mhSpotPower = self.mFX.GetParameterByName(None, "gSpotPower")

    def buildViewMtx(self):
        x = self.mCameraRadius * math.cos(self.mCameraRotationY)
        z = self.mCameraRadius * math.sin(self.mCameraRotationY)
        pos = D3DXVECTOR3(x, self.mCameraHeight, z)
        target = D3DXVECTOR3(0.0, 0.0, 0.0)
        up = D3DXVECTOR3(0.0, 1.0, 0.0)
        D3DXMatrixLookAtLH(self.mView, pos, target, up)

        HR(self.mFX.SetValue(self.mhEyePos, pos, sizeof(D3DXVECTOR3)))

        # Spotlight position is the same as the camera's position.
        HR(self.mFX.SetValue(self.mhLightPosW, pos, sizeof(D3DXVECTOR3)))

        # Spotlight direction is the same as the camera's forward direction.
        lightDir = target - pos
        D3DXVec3Normalize(lightDir, lightDir)
        HR(self.mFX.SetValue(self.mhLightDirW, lightDir, sizeof(D3DXVECTOR3)))

    def buildProjMtx(self):
        w = float(self.md3dPP.BackBufferWidth)
        h = float(self.md3dPP.BackBufferHeight)
        D3DXMatrixPerspectiveFovLH(self.mProj, D3DX_PI * 0.25, w / h, 1.0, 5000.0)

    def drawGrid(self):
        HR(app.gd3dDevice.SetStreamSource(0, self.mVB, 0, sizeof(VertexPN)))
        HR(app.gd3dDevice.SetIndices(self.mIB))
        HR(app.gd3dDevice.SetVertexDeclaration(VertexPN.Decl))

        W = D3DXMATRIX()
        D3DXMatrixIdentity(W)
        WIT = D3DXMATRIX()
        D3DXMatrixInverse(WIT, 0, W)
        D3DXMatrixTranspose(WIT, WIT)
        HR(self.mFX.SetMatrix(self.mhWorld, W))
        HR(self.mFX.SetMatrix(self.mhWVP, W * self.mView * self.mProj))
        HR(self.mFX.SetMatrix(self.mhWorldInvTrans, WIT))

        HR(self.mFX.SetValue(self.mhAmbientMtrl, self.mGridMtrl.ambient, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhDiffuseMtrl, self.mGridMtrl.diffuse, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhSpecMtrl, self.mGridMtrl.spec, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetFloat(self.mhSpecPower, self.mGridMtrl.specPower))

        HR(self.mFX.CommitChanges())
        HR(app.gd3dDevice.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, self.mNumGridVertices, 0,
                                               self.mNumGridTriangles))

    def drawCylinders(self):
        T = D3DXMATRIX()
        R = D3DXMATRIX()
        W = D3DXMATRIX()
        WIT = D3DXMATRIX()

        D3DXMatrixRotationX(R, D3DX_PI * 0.5)

        HR(self.mFX.SetValue(self.mhAmbientMtrl, self.mCylinderMtrl.ambient, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhDiffuseMtrl, self.mCylinderMtrl.diffuse, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhSpecMtrl, self.mCylinderMtrl.spec, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetFloat(self.mhSpecPower, self.mCylinderMtrl.specPower))
        for z in range(-30, 31, 10):
            for x in (-10.0, 10.0):
                D3DXMatrixTranslation(T, x, 3.0, float(z))
                D3DXMatrixMultiply(W, R, T)
                D3DXMatrixInverse(WIT, 0, W)
                D3DXMatrixTranspose(WIT, WIT)
                HR(self.mFX.SetMatrix(self.mhWVP, W * self.mView * self.mProj))
                HR(self.mFX.SetMatrix(self.mhWorld, W))
                HR(self.mFX.SetMatrix(self.mhWorldInvTrans, WIT))
                HR(self.mFX.CommitChanges())
                HR(self.mCylinder.DrawSubset(0))

    def drawSpheres(self):
        W = D3DXMATRIX()
        WIT = D3DXMATRIX()

        HR(self.mFX.SetValue(self.mhAmbientMtrl, self.mSphereMtrl.ambient, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhDiffuseMtrl, self.mSphereMtrl.diffuse, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetValue(self.mhSpecMtrl, self.mSphereMtrl.spec, sizeof(D3DXCOLOR)))
        HR(self.mFX.SetFloat(self.mhSpecPower, self.mSphereMtrl.specPower))
        for z in range(-30, 31, 10):
            for x in (-10.0, 10.0):
                D3DXMatrixTranslation(W, x, 7.5, float(z))
                D3DXMatrixInverse(WIT, 0, W)
                D3DXMatrixTranspose(WIT, WIT)
                HR(self.mFX.SetMatrix(self.mhWVP, W * self.mView * self.mProj))
                HR(self.mFX.SetMatrix(self.mhWorld, W))
                HR(self.mFX.SetMatrix(self.mhWorldInvTrans, WIT))
                HR(self.mFX.CommitChanges())
                HR(self.mSphere.DrawSubset(0))


def WinMain(args):
    theApp = SpotlightDemo(None, "Spotlight Demo", args.device_type, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp

    di = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    app.gDInput = di

    return app.run_sample(theApp, args)


def main(argv=None):
    """Run the demo headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    return WinMain(app.sample_arguments(argv, "spot_light_demo", shaders=True, book2=True))


if __name__ == "__main__":
    main(sys.argv[1:])
