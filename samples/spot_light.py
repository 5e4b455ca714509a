"""Spot Light (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 5,
spotLight.cpp), ported line for line.

The directionalLight shapes at the same positions (red teapot at (0, 2, 0), blue sphere at
(0, -2, 0), green torus at (-3, 0, 0), yellow cylinder at (3, 0, 0), this time stood upright
with RotationX(pi/2) before its translation), the book materials with their power raised to
20, lit only by InitSpotLight((0, 0, -5), (0, 0, 1), WHITE): ambient 0, Theta 0.4 rad, Phi 0.9
rad, Falloff 1, attenuation (1, 0, 0). NORMALIZENORMALS and SPECULARENABLE on. The camera
sits at (0, 0, -5) looking at the origin (fov pi/2); the arrow keys would steer the spot,
and headless no key is held. Black background.

A correct frame: mostly black. The spot's outer cone has a half-angle of 25.8 degrees and its
inner cone 11.5 degrees; the teapot (about px (320,144)) and the sphere (about (320,336))
sit about 22 degrees off the axis, so only their edges nearest the screen centre - the
teapot's lower edge and the sphere's upper edge - are lit, fading outward, with small hard
highlights (power 20). The torus shows at most a faint sliver on its inner edge and the
cylinder is nearly black. Everything outside the cone is pure black: the spot's ambient is 0
and the global ambient is 0.

    python samples/spot_light.py --out spot_light.png
"""
import sys

from d3d9emu import *
from d3d9emu import app as d3d

# Globals
Device = None
Width = 640
Height = 480

Objects = [None, None, None, None]
Worlds = (D3DXMATRIX * 4)()
Mtrls = (D3DMATERIAL9 * 4)()
Spot = D3DLIGHT9()


# Framework Functions
def Setup():
    global Spot
    # Turn on lighting.
    Device.SetRenderState(D3DRS_LIGHTING, True)

    # Create objects.
    Objects[0] = D3DXCreateTeapot(Device, None, None)
    Objects[1] = D3DXCreateSphere(Device, 1.0, 20, 20, None, None)
    Objects[2] = D3DXCreateTorus(Device, 0.5, 1.0, 20, 20, None, None)
    Objects[3] = D3DXCreateCylinder(Device, 0.5, 0.5, 2.0, 20, 20, None, None)

    # Build world matrices - position the objects in world space.
    D3DXMatrixTranslation(Worlds[0], 0.0, 2.0, 0.0)
    D3DXMatrixTranslation(Worlds[1], 0.0, -2.0, 0.0)
    D3DXMatrixTranslation(Worlds[2], -3.0, 0.0, 0.0)

    Rx = D3DXMATRIX()
    D3DXMatrixRotationX(Rx, D3DX_PI * 0.5)
    D3DXMatrixTranslation(Worlds[3], 3.0, 0.0, 0.0)
    Worlds[3] = Rx * Worlds[3]

    # Setup the object's materials.
    Mtrls[0] = d3d.RED_MTRL
    Mtrls[1] = d3d.BLUE_MTRL
    Mtrls[2] = d3d.GREEN_MTRL
    Mtrls[3] = d3d.YELLOW_MTRL

    for i in range(4):
        Mtrls[i].Power = 20.0

    # Setup a spot light.
    pos = D3DXVECTOR3(0.0, 0.0, -5.0)
    dir = D3DXVECTOR3(0.0, 0.0, 1.0)
    c = d3d.WHITE
    Spot = d3d.InitSpotLight(pos, dir, c)

    # Set and Enable the spotlight.
    Device.SetLight(0, Spot)
    Device.LightEnable(0, True)

    # Set lighting related render states.
    Device.SetRenderState(D3DRS_NORMALIZENORMALS, True)
    Device.SetRenderState(D3DRS_SPECULARENABLE, True)

    # Position and aim the camera.
    position = D3DXVECTOR3(0.0, 0.0, -5.0)
    target = D3DXVECTOR3(0.0, 0.0, 0.0)
    up = D3DXVECTOR3(0.0, 1.0, 0.0)
    V = D3DXMATRIX()
    D3DXMatrixLookAtLH(V, position, target, up)
    Device.SetTransform(D3DTS_VIEW, V)

    # Set the projection matrix.
    proj = D3DXMATRIX()
    D3DXMatrixPerspectiveFovLH(proj, D3DX_PI * 0.5, Width / Height, 1.0, 1000.0)
    Device.SetTransform(D3DTS_PROJECTION, proj)

    return True


def Cleanup():
    for i in range(4):
        d3d.Release(Objects[i])


def Display(timeDelta):
    if Device:
        # Update the scene: update the spotlight's direction.
        if d3d.GetAsyncKeyState(d3d.VK_LEFT) & 0x8000:
            Spot.Direction.x -= 0.5 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_RIGHT) & 0x8000:
            Spot.Direction.x += 0.5 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_DOWN) & 0x8000:
            Spot.Direction.y -= 0.5 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_UP) & 0x8000:
            Spot.Direction.y += 0.5 * timeDelta

        # Update the light.
        Device.SetLight(0, Spot)
        Device.LightEnable(0, True)

        # Draw the scene:
        Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00000000, 1.0, 0)
        Device.BeginScene()

        for i in range(4):
            # set material and world matrix for ith object, then render the ith object.
            Device.SetMaterial(Mtrls[i])
            Device.SetTransform(D3DTS_WORLD, Worlds[i])
            Objects[i].DrawSubset(0)

        Device.EndScene()
        Device.Present(None, None, None, None)
    return True


# main
def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    global Device
    args = d3d.sample_arguments(argv, "spot_light")
    Device = d3d.InitD3D(None, Width, Height, True, args.device_type, window=args.window)
    if not Setup():
        raise SystemExit("Setup() - FAILED")
    d3d.EnterMsgLoop(Display, frames=args.frames, dt=args.dt)
    frame = d3d.Frame(Device)
    if args.out:
        d3d.SaveFrame(Device, args.out)
    Cleanup()
    Device.Release()
    return frame


if __name__ == "__main__":
    main(sys.argv[1:])
