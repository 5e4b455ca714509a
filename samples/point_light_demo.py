"""Point Light Demo (the lecture's "Point Light Demo"; Luna, Introduction to 3D Game Programming
with DirectX 9.0c: A Shader Approach, chapter 10, PointLightDemo), ported line for line on book
2's framework (D3DApp, GfxStats, DirectInput) and drawn through samples/fx/pointlight.fx.

The scene: a GenTriGrid of 100x100 vertices with spacing 1 (VertexPN, every normal up), 14 red
cylinders D3DXCreateCylinder(1, 1, 6, 20, 20) stood up with RotationX(pi/2) at (+-10, 3, z)
and 14 green spheres D3DXCreateSphere(1, 20, 20) at (+-10, 7.5, z), z = -30..30 step 10; the
lecture's materials (grid BLUE/BLUE/WHITE power 16, cylinders RED/RED/WHITE 8, spheres
GREEN/GREEN/WHITE 8) and light (ambient 0.4, diffuse and specular white, attenuation (1, 0, 0));
the camera on a circle of radius 50 at height 20, angle 1.2*pi; white clear. One pass of
PointLightTech draws the grid, then each cylinder and sphere with SetMatrix x3 + CommitChanges
+ DrawSubset. The light slides along the aisle, z = 25*sin(theta), theta += dt: the default
single frame with dt = 0 leaves it at (0, 3, 0).

pointlight.fx lights per vertex with Phong's reflection vector, (R.V)^p, where the fixed-function
pipeline (samples/point_light_grid.py) uses Blinn's half vector (N.H)^p and skips the specular
term where N.L <= 0: the glare here is a compact spot around the mirror point instead of Blinn's
fan toward the bottom of the frame.

A correct frame: a white sky band across the top (above the far grid edge); the blue grid
saturated under the light at the screen centre, fading with N.L = 3/sqrt(9+r^2) toward dark blue
(0,0,102) far out; a white glare on the grid at the mirror point (about px (400,337)), fading
within about 40 pixels; two rows of red pillars topped by green balls running diagonally from
the lower right (near, x = -10, its outer sides dark red (102,0,0) and dark green (0,102,0)) to
the upper left (far, x = +10, showing its bright aisle side with white highlights); the
GfxStats text (frame rate, milliseconds, 42,002 triangles, 21,816 vertices) in black at the top
left.

Input is DirectInput's (book 2's class): W/S raise and lower the camera, mouse x orbits it,
mouse y changes the radius. Headless, d3d9emu.dinput.script plays it; --orbit DX moves the
mouse DX units in x every frame (the camera turns DX/100 radians a frame).

    python samples/point_light_demo.py --out point_light_demo.png [--frames N --dt S --orbit DX]
"""
import math
import os
import sys

from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import (BLUE, GREEN, RED, WHITE, D3DApp, DirectInput, GfxStats, GenTriGrid, InitAllVertexDeclarations,
                         DestroyAllVertexDeclarations, Mtrl, ReleaseCOM, VertexPN)

FX_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fx")


class PointLightDemo(D3DApp):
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
        self.mLightPosW = D3DXVECTOR3(0.0, 3.0, 0.0)
        self.mAttenuation012 = D3DXVECTOR3(1.0, 0.0, 0.0)
        self.mLightTheta = 0.0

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

        # Animate the light: it slides back and forth along the aisle.
        self.mLightTheta += dt
        if self.mLightTheta >= 2.0 * D3DX_PI:
            self.mLightTheta = 0.0
        self.mLightPosW.z = 25.0 * math.sin(self.mLightTheta)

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
        HR(self.mFX.SetValue(self.mhLightPos, self.mLightPosW, sizeof(D3DXVECTOR3)))
        HR(self.mFX.SetValue(self.mhAttenuation012, self.mAttenuation012, sizeof(D3DXVECTOR3)))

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
        self.mFX, errors = D3DXCreateEffectFromFile(app.gd3dDevice, os.path.join(FX_DIR, "pointlight.fx"),
                                                    None, None, D3DXSHADER_DEBUG, None)
        if errors:
            print(str(errors), file=sys.stderr)        # the book shows a MessageBox

        # Obtain handles.
        self.mhTech = self.mFX.GetTechniqueByName("PointLightTech")
        self.mhWVP = self.mFX.GetParameterByName(None, "gWVP")
        self.mhWorldInvTrans = self.mFX.GetParameterByName(None, "gWorldInvTrans")
        self.mhEyePos = self.mFX.GetParameterByName(None, "gEyePosW")
        self.mhWorld = self.mFX.GetParameterByName(None, "gWorld")
        self.mhAmbientLight = self.mFX.GetParameterByName(None, "gAmbientLight")
        self.mhDiffuseLight = self.mFX.GetParameterByName(None, "gDiffuseLight")
        self.mhSpecLight = self.mFX.GetParameterByName(None, "gSpecLight")
        self.mhLightPos = self.mFX.GetParameterByName(None, "gLightPosW")
        self.mhAttenuation012 = self.mFX.GetParameterByName(None, "gAttenuation012")
        self.mhAmbientMtrl = self.mFX.GetParameterByName(None, "gAmbientMtrl")
        self.mhDiffuseMtrl = self.mFX.GetParameterByName(None, "gDiffuseMtrl")
        self.mhSpecMtrl = self.mFX.GetParameterByName(None, "gSpecMtrl")
        self.mhSpecPower = self.mFX.GetParameterByName(None, "gSpecPower")

    def buildViewMtx(self):
        x = self.mCameraRadius * math.cos(self.mCameraRotationY)
        z = self.mCameraRadius * math.sin(self.mCameraRotationY)
        pos = D3DXVECTOR3(x, self.mCameraHeight, z)
        target = D3DXVECTOR3(0.0, 0.0, 0.0)
        up = D3DXVECTOR3(0.0, 1.0, 0.0)
        D3DXMatrixLookAtLH(self.mView, pos, target, up)

        HR(self.mFX.SetValue(self.mhEyePos, pos, sizeof(D3DXVECTOR3)))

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
    theApp = PointLightDemo(None, "Point Light Demo", args.device_type, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp

    di = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    app.gDInput = di

    return app.run_sample(theApp, args)


def main(argv=None):
    """Run the demo headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    return WinMain(app.sample_arguments(argv, "point_light_demo", shaders=True, book2=True))


if __name__ == "__main__":
    main(sys.argv[1:])
