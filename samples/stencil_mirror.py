"""Stencil Mirror (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 8,
stencilMirror.cpp), ported line for line - without its three textures.

A floor (y = 0, z in [-10, 0]), a wall in the plane z = 0 with a gap in the middle, and a 5x5
mirror quad filling the gap; a yellow teapot at (0, 3, -7.5) in front of it; one white
directional light along (0.707, -0.707, 0.707), specular on, black background. RenderMirror
draws the mirror into the stencil buffer only (STENCILPASS REPLACE with ref 1, colour kept by
the blend ZERO / ONE, no depth write), clears the depth, and draws the teapot reflected in the
plane z = 0 (D3DXMatrixReflect) where the stencil equals 1, multiplied into the mirror's colour
(SRCBLEND DESTCOLOR, DESTBLEND ZERO) and culled clockwise since the reflection turns it inside
out. The camera orbits the origin at height 3, radius 20 (the book's A and S keys turn it, the
arrows move the teapot and zoom); this port holds A through its one frame of 0.8 s by default
(--hold, --dt), so the camera has turned 0.4 rad and stands at about (-7.8, 3, -18.4).

The book textures the floor (checker.jpg), the walls (brick0.jpg) and the mirror (ice.bmp);
d3d9emu has no textures yet, so those lines are left out and the three surfaces show their
white materials (the walls' specular at 20 %), lit by the light.

A correct frame (640x480, the defaults): black background; the floor and the wall saturate to
white (ambient 0.6 + diffuse 0.707 under the light), so the mirror in the wall's gap cannot be
told from the wall; the yellow teapot right of centre (about px (450,150)), and left of it the
smaller reflected teapot, cut off by a vertical line at the mirror's left edge (about x = 249):
its body and spout show inside the mirror, its handle would be outside and is not drawn - the
stencil at work.

    python samples/stencil_mirror.py --out stencil_mirror.png
"""
import math
import sys

from d3d9emu import *
from d3d9emu import app as d3d

# Globals
Device = None
Width = 640
Height = 480

VB = None

FloorMtrl = D3DMATERIAL9.from_buffer_copy(d3d.WHITE_MTRL)      # C++ copies the struct
WallMtrl = D3DMATERIAL9.from_buffer_copy(d3d.WHITE_MTRL)
MirrorMtrl = D3DMATERIAL9.from_buffer_copy(d3d.WHITE_MTRL)

Teapot = None
TeapotPosition = D3DXVECTOR3(0.0, 3.0, -7.5)
TeapotMtrl = D3DMATERIAL9.from_buffer_copy(d3d.YELLOW_MTRL)


# Classes and Structures
class Vertex(Structure):
    _fields_ = [("_x", FLOAT), ("_y", FLOAT), ("_z", FLOAT),
                ("_nx", FLOAT), ("_ny", FLOAT), ("_nz", FLOAT),
                ("_u", FLOAT), ("_v", FLOAT)]
    FVF = D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_TEX1


# Framework Functions
def Setup():
    global VB, Teapot
    # Make walls have low specular reflectance - 20%.
    WallMtrl.Specular = d3d.WHITE * 0.2

    # Create the teapot.
    Teapot = D3DXCreateTeapot(Device, None, None)

    # Create and specify geometry. For this sample we draw a floor and a wall with a mirror on
    # it. We put the floor, wall, and mirror geometry in one vertex buffer.
    #
    #   |----|----|----|
    #   |Wall|Mirr|Wall|
    #   |    | or |    |
    #   /--------------/
    #  /   Floor      /
    # /--------------/
    #
    VB = Device.CreateVertexBuffer(24 * sizeof(Vertex), 0, Vertex.FVF, D3DPOOL_MANAGED, None)

    v = VB.Lock(0, 0, 0, Vertex)

    # floor
    v[0] = Vertex(-7.5, 0.0, -10.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    v[1] = Vertex(-7.5, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    v[2] = Vertex(7.5, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0)

    v[3] = Vertex(-7.5, 0.0, -10.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    v[4] = Vertex(7.5, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0)
    v[5] = Vertex(7.5, 0.0, -10.0, 0.0, 1.0, 0.0, 1.0, 1.0)

    # wall
    v[6] = Vertex(-7.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[7] = Vertex(-7.5, 5.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0)
    v[8] = Vertex(-2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)

    v[9] = Vertex(-7.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[10] = Vertex(-2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)
    v[11] = Vertex(-2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 1.0)

    # Note: We leave gap in middle of walls for mirror

    v[12] = Vertex(2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[13] = Vertex(2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0)
    v[14] = Vertex(7.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)

    v[15] = Vertex(2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[16] = Vertex(7.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)
    v[17] = Vertex(7.5, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 1.0)

    # mirror
    v[18] = Vertex(-2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[19] = Vertex(-2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0)
    v[20] = Vertex(2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)

    v[21] = Vertex(-2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0)
    v[22] = Vertex(2.5, 5.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0)
    v[23] = Vertex(2.5, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 1.0)

    VB.Unlock()

    # Load Textures, set filters: checker.jpg, brick0.jpg and ice.bmp with linear filtering.
    # (Not ported: d3d9emu has no textures yet.)

    # Lights.
    lightDir = D3DXVECTOR3(0.707, -0.707, 0.707)
    color = D3DXCOLOR(1.0, 1.0, 1.0, 1.0)
    light = d3d.InitDirectionalLight(lightDir, color)

    Device.SetLight(0, light)
    Device.LightEnable(0, True)

    Device.SetRenderState(D3DRS_NORMALIZENORMALS, True)
    Device.SetRenderState(D3DRS_SPECULARENABLE, True)

    # Set Camera.
    pos = D3DXVECTOR3(-10.0, 3.0, -15.0)
    target = D3DXVECTOR3(0.0, 0.0, 0.0)
    up = D3DXVECTOR3(0.0, 1.0, 0.0)

    V = D3DXMATRIX()
    D3DXMatrixLookAtLH(V, pos, target, up)

    Device.SetTransform(D3DTS_VIEW, V)

    # Set projection matrix.
    proj = D3DXMATRIX()
    D3DXMatrixPerspectiveFovLH(proj, D3DX_PI / 4.0, Width / Height, 1.0, 1000.0)
    Device.SetTransform(D3DTS_PROJECTION, proj)

    return True


def Cleanup():
    d3d.Release(VB)
    d3d.Release(Teapot)


radius = 20.0                     # Display's static float radius
angle = (3.0 * D3DX_PI) / 2.0     # and static float angle


def Display(timeDelta):
    global radius, angle
    if Device:
        # Update the scene:
        if d3d.GetAsyncKeyState(d3d.VK_LEFT) & 0x8000:
            TeapotPosition.x -= 3.0 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_RIGHT) & 0x8000:
            TeapotPosition.x += 3.0 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_UP) & 0x8000:
            radius -= 2.0 * timeDelta
        if d3d.GetAsyncKeyState(d3d.VK_DOWN) & 0x8000:
            radius += 2.0 * timeDelta

        if d3d.GetAsyncKeyState(ord('A')) & 0x8000:
            angle -= 0.5 * timeDelta
        if d3d.GetAsyncKeyState(ord('S')) & 0x8000:
            angle += 0.5 * timeDelta

        position = D3DXVECTOR3(math.cos(angle) * radius, 3.0, math.sin(angle) * radius)
        target = D3DXVECTOR3(0.0, 0.0, 0.0)
        up = D3DXVECTOR3(0.0, 1.0, 0.0)
        V = D3DXMATRIX()
        D3DXMatrixLookAtLH(V, position, target, up)
        Device.SetTransform(D3DTS_VIEW, V)

        # Draw the scene:
        Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER | D3DCLEAR_STENCIL, 0xff000000, 1.0, 0)
        Device.BeginScene()

        RenderScene()
        RenderMirror()

        Device.EndScene()
        Device.Present(None, None, None, None)
    return True


def RenderScene():
    # draw teapot
    Device.SetMaterial(TeapotMtrl)
    # Device->SetTexture(0, 0): no texture (d3d9emu has none yet)
    W = D3DXMATRIX()
    D3DXMatrixTranslation(W, TeapotPosition.x, TeapotPosition.y, TeapotPosition.z)
    Device.SetTransform(D3DTS_WORLD, W)
    Teapot.DrawSubset(0)

    I = D3DXMATRIX()
    D3DXMatrixIdentity(I)
    Device.SetTransform(D3DTS_WORLD, I)

    Device.SetStreamSource(0, VB, 0, sizeof(Vertex))
    Device.SetFVF(Vertex.FVF)

    # draw the floor
    Device.SetMaterial(FloorMtrl)
    Device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2)

    # draw the walls
    Device.SetMaterial(WallMtrl)
    Device.DrawPrimitive(D3DPT_TRIANGLELIST, 6, 4)

    # draw the mirror
    Device.SetMaterial(MirrorMtrl)
    Device.DrawPrimitive(D3DPT_TRIANGLELIST, 18, 2)


def RenderMirror():
    # Draw Mirror quad to stencil buffer ONLY. In this way only the stencil bits that
    # correspond to the mirror will be on. Therefore, the reflected teapot can only be rendered
    # where the stencil bits are turned on, and thus on the mirror only.
    Device.SetRenderState(D3DRS_STENCILENABLE, True)
    Device.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_ALWAYS)
    Device.SetRenderState(D3DRS_STENCILREF, 0x1)
    Device.SetRenderState(D3DRS_STENCILMASK, 0xffffffff)
    Device.SetRenderState(D3DRS_STENCILWRITEMASK, 0xffffffff)
    Device.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_KEEP)
    Device.SetRenderState(D3DRS_STENCILFAIL, D3DSTENCILOP_KEEP)
    Device.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_REPLACE)

    # disable writes to the depth and back buffers
    Device.SetRenderState(D3DRS_ZWRITEENABLE, False)
    Device.SetRenderState(D3DRS_ALPHABLENDENABLE, True)
    Device.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ZERO)
    Device.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)

    # draw the mirror to the stencil buffer
    Device.SetStreamSource(0, VB, 0, sizeof(Vertex))
    Device.SetFVF(Vertex.FVF)
    Device.SetMaterial(MirrorMtrl)
    I = D3DXMATRIX()
    D3DXMatrixIdentity(I)
    Device.SetTransform(D3DTS_WORLD, I)
    Device.DrawPrimitive(D3DPT_TRIANGLELIST, 18, 2)

    # re-enable depth writes
    Device.SetRenderState(D3DRS_ZWRITEENABLE, True)

    # only draw reflected teapot to the pixels where the mirror was drawn to.
    Device.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_EQUAL)
    Device.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_KEEP)

    # position reflection
    T, R = D3DXMATRIX(), D3DXMATRIX()
    plane = D3DXPLANE(0.0, 0.0, 1.0, 0.0)  # xy plane
    D3DXMatrixReflect(R, plane)

    D3DXMatrixTranslation(T, TeapotPosition.x, TeapotPosition.y, TeapotPosition.z)

    W = T * R

    # clear depth buffer and blend the reflected teapot with the mirror
    Device.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    Device.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_DESTCOLOR)
    Device.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ZERO)

    # Finally, draw the reflected teapot
    Device.SetTransform(D3DTS_WORLD, W)
    Device.SetMaterial(TeapotMtrl)

    Device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)
    Teapot.DrawSubset(0)

    # Restore render states.
    Device.SetRenderState(D3DRS_ALPHABLENDENABLE, False)
    Device.SetRenderState(D3DRS_STENCILENABLE, False)
    Device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CCW)


# main
HOLD = {"A": ord("A"), "S": ord("S"), "LEFT": d3d.VK_LEFT, "RIGHT": d3d.VK_RIGHT, "UP": d3d.VK_UP,
        "DOWN": d3d.VK_DOWN}


def main(argv=None):
    """Render headless and save the last frame; returns it as an (H, W, 4) RGBA array. By
    default one frame of 0.8 s with A held: the camera turned 0.4 rad from straight ahead."""
    global Device, radius, angle, TeapotPosition
    args = d3d.sample_arguments(argv, "stencil_mirror", frames=1, dt=0.8, options=[
        ("--hold", dict(default="A", help="keys held down headless, comma-separated (A, S, LEFT, RIGHT, UP, "
                                          "DOWN; '' for none); default A: the camera turns left"))])
    radius, angle = 20.0, (3.0 * D3DX_PI) / 2.0
    TeapotPosition = D3DXVECTOR3(0.0, 3.0, -7.5)
    held = {HOLD[k.strip().upper()] for k in args.hold.split(",") if k.strip()}
    d3d.pressed_keys.update(held)
    try:
        Device = d3d.InitD3D(None, Width, Height, True, args.device_type, window=args.window)
        if not Setup():
            raise SystemExit("Setup() - FAILED")
        d3d.EnterMsgLoop(Display, frames=args.frames, dt=args.dt)
    finally:
        d3d.pressed_keys.difference_update(held)
    frame = d3d.Frame(Device)
    if args.out:
        d3d.SaveFrame(Device, args.out)
    Cleanup()
    Device.Release()
    return frame


if __name__ == "__main__":
    main(sys.argv[1:])
