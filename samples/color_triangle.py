"""Color Triangle (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 4),
ported line for line.

The same triangle drawn twice: on the left with flat shading (every pixel takes the colour
of the first vertex: solid red), on the right with Gouraud shading (red, green and blue
vertices blended smoothly). White background.

    python samples/color_triangle.py --out color_triangle.png
"""
import sys

from d3d9emu import *
from d3d9emu import app as d3d

# Globals
Device = None
Width = 640
Height = 480

Triangle = None      # vertex buffer to store our triangle data
World = D3DXMATRIX()


# Classes and Structures
class ColorVertex(Structure):
    _fields_ = [("_x", FLOAT), ("_y", FLOAT), ("_z", FLOAT), ("_color", D3DCOLOR)]
    FVF = D3DFVF_XYZ | D3DFVF_DIFFUSE


# Framework Functions
def Setup():
    global Triangle
    # Create the vertex buffer.
    Triangle = Device.CreateVertexBuffer(3 * sizeof(ColorVertex), D3DUSAGE_WRITEONLY,
                                         ColorVertex.FVF, D3DPOOL_MANAGED, None)

    # Fill the buffer with the triangle data.
    v = Triangle.Lock(0, 0, 0, ColorVertex)
    v[0] = ColorVertex(-1.0, 0.0, 2.0, D3DCOLOR_XRGB(255, 0, 0))
    v[1] = ColorVertex(0.0, 1.0, 2.0, D3DCOLOR_XRGB(0, 255, 0))
    v[2] = ColorVertex(1.0, 0.0, 2.0, D3DCOLOR_XRGB(0, 0, 255))
    Triangle.Unlock()

    # Set the projection matrix.
    proj = D3DXMATRIX()
    D3DXMatrixPerspectiveFovLH(proj, D3DX_PI * 0.5, Width / Height, 1.0, 1000.0)
    Device.SetTransform(D3DTS_PROJECTION, proj)

    # Turn off lighting.
    Device.SetRenderState(D3DRS_LIGHTING, False)
    return True


def Cleanup():
    d3d.Release(Triangle)


def Display(timeDelta):
    if Device:
        Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xffffffff, 1.0, 0)
        Device.BeginScene()

        Device.SetFVF(ColorVertex.FVF)
        Device.SetStreamSource(0, Triangle, 0, sizeof(ColorVertex))

        # draw the triangle to the left with flat shading
        D3DXMatrixTranslation(World, -1.25, 0.0, 0.0)
        Device.SetTransform(D3DTS_WORLD, World)

        Device.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        Device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)

        # draw the triangle to the right with gouraud shading
        D3DXMatrixTranslation(World, 1.25, 0.0, 0.0)
        Device.SetTransform(D3DTS_WORLD, World)

        Device.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_GOURAUD)
        Device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)

        Device.EndScene()
        Device.Present(None, None, None, None)
    return True


# main
def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array."""
    global Device
    args = d3d.sample_arguments(argv, "color_triangle")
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
