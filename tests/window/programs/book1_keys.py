"""A book-1 program in a live window: the frame shows whether VK_LEFT is held (red clear) or
not (blue clear), with a triangle on top; each change is saved and printed once presented."""
import sys

import numpy as np

from d3d9emu import *
from d3d9emu import app as d3d

out = sys.argv[1]
Device = d3d.InitD3D(None, 320, 240, True, D3DDEVTYPE_HAL, window=True, caption="d3d9emu book1 keys")
TL = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("c", "<u4")])
tri = np.array([(20, 20, 0.5, 1, 0xFFFFFF00), (300, 60, 0.5, 1, 0xFF00FFFF), (120, 220, 0.5, 1, 0xFFFF00FF)], TL)
state = {"left": None, "frames": 0}


def Display(timeDelta):
    left = bool(d3d.GetAsyncKeyState(d3d.VK_LEFT) & 0x8000)
    Device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00C02020 if left else 0x002040A0, 1.0, 0)
    Device.BeginScene()
    Device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    Device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri, TL.itemsize)
    Device.EndScene()
    Device.Present(None, None, None, None)
    state["frames"] += 1
    if left != state["left"] and state["frames"] >= 3:
        state["left"] = left
        d3d.SaveFrame(Device, "%s/left%d.png" % (out, left))
        print("VK_LEFT %d" % left, flush=True)
    return True


code = d3d.EnterMsgLoop(Display)           # until Esc (the book's WndProc) or the window closes
print("exit %d frames %d" % (code, state["frames"]), flush=True)
