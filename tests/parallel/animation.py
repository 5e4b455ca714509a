"""An animation for the parallel tests: a spinning lit teapot whose frame follows from t alone
(module-level functions, so process pools and dask workers can import or pickle them)."""
import math

from d3d9emu import *


def setup(dev):
    teapot = D3DXCreateTeapot(dev, None, None)
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    light.Diffuse = D3DXCOLOR(1.0, 1.0, 1.0, 1.0)
    light.Direction = D3DXVECTOR3(-1.0, -0.5, 1.0)
    dev.SetLight(0, light)
    dev.LightEnable(0, True)
    mtrl = D3DMATERIAL9()
    mtrl.Diffuse = D3DXCOLOR(1.0, 0.5, 0.2, 1.0)
    mtrl.Ambient = D3DXCOLOR(0.2, 0.2, 0.2, 1.0)
    dev.SetMaterial(mtrl)
    dev.SetRenderState(D3DRS_AMBIENT, 0xFF202020)
    proj = D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 4 / 3, 1.0, 100.0)
    dev.SetTransform(D3DTS_PROJECTION, proj)
    view = D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 1, -5), D3DXVECTOR3(0, 0, 0), D3DXVECTOR3(0, 1, 0))
    dev.SetTransform(D3DTS_VIEW, view)
    return teapot


def draw(dev, t, teapot):
    dev.SetTransform(D3DTS_WORLD, D3DXMatrixRotationY(None, 2.0 * math.pi * t))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.BeginScene()
    teapot.DrawSubset(0)
    dev.EndScene()


def draw_clear(dev, t):
    """No setup: a clear to a colour from t."""
    dev.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_XRGB(int(t * 10) % 256, 7, 9), 1.0, 0)
