"""Directional Light (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 5,
directionalLight.cpp), ported line for line.

Four D3DX shapes, each with its own book material (power 2): a red teapot at (0, 2, 0), a blue
sphere at (0, -2, 0), a green torus at (-3, 0, 0) and a yellow cylinder at (3, 0, 0), lit by
InitDirectionalLight((1, -0, 0.25), WHITE): ambient 0.6, diffuse 1, specular 0.6, the
direction not unit length (Direct3D normalizes it). NORMALIZENORMALS on, SPECULARENABLE off.
The camera orbits the origin (angle 3*pi/2, height 5, radius 7, so the eye is at (0, 5, -7));
the arrow keys would move it, and headless no key is held. Black background.

A correct frame: teapot centred about px (320,113), sphere (320,337), the torus ring facing
the camera at about (118,240), the cylinder seen end-on at about (522,240). The light comes
from -x (and a little from -z), so every object's left side is saturated full colour and its
right side sits at 60 % (red 153, blue 153, ...), with a smooth terminator between. No
highlights.

    python samples/directional_light.py --out directional_light.png
"""
import math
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


# Framework Functions
def Setup():
    # Create objects.
    Objects[0] = D3DXCreateTeapot(Device, None, None)
    Objects[1] = D3DXCreateSphere(Device, 1.0, 20, 20, None, None)
    Objects[2] = D3DXCreateTorus(Device, 0.5, 1.0, 20, 20, None, None)
    Objects[3] = D3DXCreateCylinder(Device, 0.5, 0.5, 2.0, 20, 20, None, None)

    # Build world matrices - position the objects in world space.
    D3DXMatrixTranslation(Worlds[0], 0.0, 2.0, 0.0)
    D3DXMatrixTranslation(Worlds[1], 0.0, -2.0, 0.0)
    D3DXMatrixTranslation(Worlds[2], -3.0, 0.0, 0.0)
    D3DXMatrixTranslation(Worlds[3], 3.0, 0.0, 0.0)

    # Setup the object's materials.
    Mtrls[0] = d3d.RED_MTRL
    Mtrls[1] = d3d.BLUE_MTRL
    Mtrls[2] = d3d.GREEN_MTRL
    Mtrls[3] = d3d.YELLOW_MTRL

    # Setup a directional light.
    dir = D3DXVECTOR3(1.0, -0.0, 0.25)
    c = d3d.WHITE
    dirLight = d3d.InitDirectionalLight(dir, c)

    # Set and Enable the light.
    Device.SetLight(0, dirLight)
    Device.LightEnable(0, True)

    # Set lighting related render states.
    Device.SetRenderState(D3DRS_NORMALIZENORMALS, True)
    Device.SetRenderState(D3DRS_SPECULARENABLE, False)

    # Set the projection matrix.
    proj = D3DXMATRIX()
    D3DXMatrixPerspectiveFovLH(proj, D3DX_PI * 0.25, Width / Height, 1.0, 1000.0)
    Device.SetTransform(D3DTS_PROJECTION, proj)

    return True


def Cleanup():
    for i in range(4):
        d3d.Release(Objects[i])


# Display's static locals
angle = (3.0 * D3DX_PI) / 2.0
height = 5.0


def Display(timeDelta):
    global angle, height
    if Device:
        # Update the scene: update camera position.
        if d3d.GetAsyncKeyState(d3d.VK_LEFT) & 0x8000:
            angle -= 0.5 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_RIGHT) & 0x8000:
            angle += 0.5 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_UP) & 0x8000:
            height += 5.0 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_DOWN) & 0x8000:
            height -= 5.0 * timeDelta

        position = D3DXVECTOR3(math.cos(angle) * 7.0, height, math.sin(angle) * 7.0)
        target = D3DXVECTOR3(0.0, 0.0, 0.0)
        up = D3DXVECTOR3(0.0, 1.0, 0.0)
        V = D3DXMATRIX()
        D3DXMatrixLookAtLH(V, position, target, up)
        Device.SetTransform(D3DTS_VIEW, V)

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
    global Device, angle, height
    args = d3d.sample_arguments(argv, "directional_light")
    angle, height = (3.0 * D3DX_PI) / 2.0, 5.0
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
