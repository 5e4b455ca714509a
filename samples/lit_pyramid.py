"""Lit Pyramid (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 5,
litPyramid.cpp), ported line for line.

A four-sided pyramid (12 XYZ|NORMAL vertices with hand-computed face normals, no base) under
one white directional light travelling toward +x, white material with power 5, specular and
normal renormalization on, turning about y by timeDelta each frame. Black background.

The book's Display rotates by y and *then* adds timeDelta, so frame n shows y = (n-1)*dt.
The default command runs 2 frames with dt = 0.6 s, so the saved frame shows y = 0.6 rad
(at y = 0 the side faces are edge-on and only one flat grey face shows). A correct frame at
y = 0.6: apex at about px (320,160); the left (front) face, turned toward the light, is pure
white (ambient 0.6 + diffuse 0.4 + specular saturates); the right face gets ambient only and
is flat grey 153 (0.6 * 255); back faces are culled.

    python samples/lit_pyramid.py --out lit_pyramid.png
"""
import sys

from d3d9emu import *
from d3d9emu import app as d3d

# Globals
Device = None
Width = 640
Height = 480

Pyramid = None


# Classes and Structures
class Vertex(Structure):
    _fields_ = [("_x", FLOAT), ("_y", FLOAT), ("_z", FLOAT),
                ("_nx", FLOAT), ("_ny", FLOAT), ("_nz", FLOAT)]
    FVF = D3DFVF_XYZ | D3DFVF_NORMAL


# Framework Functions
def Setup():
    global Pyramid
    # Turn on lighting.
    Device.SetRenderState(D3DRS_LIGHTING, True)

    # Create the vertex buffer for the pyramid.
    Pyramid = Device.CreateVertexBuffer(12 * sizeof(Vertex), D3DUSAGE_WRITEONLY,
                                        Vertex.FVF, D3DPOOL_MANAGED, None)

    # Fill the vertex buffer with pyramid data.
    v = Pyramid.Lock(0, 0, 0, Vertex)

    # front face
    v[0] = Vertex(-1.0, 0.0, -1.0, 0.0, 0.707, -0.707)
    v[1] = Vertex(0.0, 1.0, 0.0, 0.0, 0.707, -0.707)
    v[2] = Vertex(1.0, 0.0, -1.0, 0.0, 0.707, -0.707)

    # left face
    v[3] = Vertex(-1.0, 0.0, 1.0, -0.707, 0.707, 0.0)
    v[4] = Vertex(0.0, 1.0, 0.0, -0.707, 0.707, 0.0)
    v[5] = Vertex(-1.0, 0.0, -1.0, -0.707, 0.707, 0.0)

    # right face
    v[6] = Vertex(1.0, 0.0, -1.0, 0.707, 0.707, 0.0)
    v[7] = Vertex(0.0, 1.0, 0.0, 0.707, 0.707, 0.0)
    v[8] = Vertex(1.0, 0.0, 1.0, 0.707, 0.707, 0.0)

    # back face
    v[9] = Vertex(1.0, 0.0, 1.0, 0.0, 0.707, 0.707)
    v[10] = Vertex(0.0, 1.0, 0.0, 0.0, 0.707, 0.707)
    v[11] = Vertex(-1.0, 0.0, 1.0, 0.0, 0.707, 0.707)

    Pyramid.Unlock()

    # Create and set the material.
    mtrl = D3DMATERIAL9()
    mtrl.Ambient = d3d.WHITE
    mtrl.Diffuse = d3d.WHITE
    mtrl.Specular = d3d.WHITE
    mtrl.Emissive = d3d.BLACK
    mtrl.Power = 5.0

    Device.SetMaterial(mtrl)

    # Setup a directional light.
    dir = D3DLIGHT9()
    ZeroMemory(dir, sizeof(dir))
    dir.Type = D3DLIGHT_DIRECTIONAL
    dir.Diffuse = d3d.WHITE
    dir.Specular = d3d.WHITE * 0.3
    dir.Ambient = d3d.WHITE * 0.6
    dir.Direction = D3DXVECTOR3(1.0, 0.0, 0.0)

    # Set and Enable the light.
    Device.SetLight(0, dir)
    Device.LightEnable(0, True)

    # Turn on specular lighting and instruct Direct3D to renormalize normals.
    Device.SetRenderState(D3DRS_NORMALIZENORMALS, True)
    Device.SetRenderState(D3DRS_SPECULARENABLE, True)

    # Position and aim the camera.
    pos = D3DXVECTOR3(0.0, 1.0, -3.0)
    target = D3DXVECTOR3(0.0, 0.0, 0.0)
    up = D3DXVECTOR3(0.0, 1.0, 0.0)
    V = D3DXMATRIX()
    D3DXMatrixLookAtLH(V, pos, target, up)
    Device.SetTransform(D3DTS_VIEW, V)

    # Set the projection matrix.
    proj = D3DXMATRIX()
    D3DXMatrixPerspectiveFovLH(proj, D3DX_PI * 0.5, Width / Height, 1.0, 1000.0)
    Device.SetTransform(D3DTS_PROJECTION, proj)

    return True


def Cleanup():
    d3d.Release(Pyramid)


y = 0.0      # Display's static float y


def Display(timeDelta):
    global y
    if Device:
        # Update the scene: rotate the pyramid.
        yRot = D3DXMATRIX()
        D3DXMatrixRotationY(yRot, y)
        y += timeDelta
        if y >= 6.28:
            y = 0.0
        Device.SetTransform(D3DTS_WORLD, yRot)

        # Draw the scene:
        Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00000000, 1.0, 0)
        Device.BeginScene()

        Device.SetStreamSource(0, Pyramid, 0, sizeof(Vertex))
        Device.SetFVF(Vertex.FVF)

        # Draw the four side faces.
        Device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 4)

        Device.EndScene()
        Device.Present(None, None, None, None)
    return True


# main
def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array.
    The defaults (2 frames, dt 0.6) leave the last frame at y = 0.6 rad."""
    global Device, y
    args = d3d.sample_arguments(argv, "lit_pyramid", frames=2, dt=0.6)
    y = 0.0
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
