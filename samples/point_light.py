"""Point Light (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 5,
pointLight.cpp), ported line for line.

The directionalLight scene (red teapot at (0, 2, 0), blue sphere at (0, -2, 0), green torus at
(-3, 0, 0), yellow cylinder at (3, 0, 0), book materials of power 2) lit instead by
InitPointLight((0, 0, 0), WHITE): a white point light at the centre of the scene, ambient 0.6,
Range 1000, attenuation (1, 0, 0), so there is no fall-off with distance. NORMALIZENORMALS on,
SPECULARENABLE off. Same orbiting camera (eye (0, 5, -7) at the start), black background.

A correct frame: the same layout as directional_light, but each object is lit on the side
facing the centre of the scene - the teapot's underside, the sphere's top, the torus's right
(+x) side and the cylinder's left side are saturated - and the outer sides sit at 60 % colour
(red 153 and so on). No highlights.

    python samples/point_light.py --out point_light.png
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

    # Setup a point light.
    pos = D3DXVECTOR3(0.0, 0.0, 0.0)
    c = d3d.WHITE
    point = d3d.InitPointLight(pos, c)

    # Set and Enable the light.
    Device.SetLight(0, point)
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
    args = d3d.sample_arguments(argv, "point_light")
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
