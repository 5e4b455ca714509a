"""Issue 15's porting friction: 0 means NULL for every pointer parameter, wrong input is a
TypeError/D3DError naming the parameter, captures are opaque, `--out x.jpg` writes JPEG, and the
source folder without its build says what to do."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from helpers import TL_DTYPE, TL_FVF, frame, tl_vertices
from d3d9emu import *
from d3d9emu import app
from d3d9emu.testing import make_device

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# ------------------------------------------------------------- 0 is NULL
def test_zero_is_null_for_every_pointer_parameter(tmp_path):
    dev = make_device(16, 16)
    surf = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert dev.Clear(0, 0, D3DCLEAR_TARGET, 0xFF00FF00, 1.0, 0) == D3D_OK        # Luna's form
    assert (frame(dev)[..., 1] == 255).all()
    assert dev.Present(0, 0, 0, 0) == D3D_OK
    vb = dev.CreateVertexBuffer(60, 0, TL_FVF, D3DPOOL_MANAGED, 0)
    ib = dev.CreateIndexBuffer(6, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED, 0)
    dev.SetStreamSource(0, vb, 0, 20)
    dev.SetStreamSource(0, 0, 0, 0)
    assert dev.GetStreamSource(0) == (None, 0, 0)
    dev.SetIndices(ib)
    dev.SetIndices(0)
    assert dev.GetIndices() is None
    dev.SetFVF(TL_FVF)
    dev.SetVertexDeclaration(0)
    assert dev.GetVertexDeclaration() is None
    dev.SetDepthStencilSurface(0)
    with pytest.raises(D3DError):
        dev.GetDepthStencilSurface()
    dev.SetVertexShader(0)
    dev.SetPixelShader(0)
    assert dev.GetVertexShader() is None and dev.GetPixelShader() is None
    lr = surf.LockRect(0, 0)
    assert lr.pBits.shape[0] == 16
    surf.UnlockRect()
    D3DXSaveSurfaceToFile(str(tmp_path / "f.png"), D3DXIFF_PNG, surf, 0, 0)
    assert (tmp_path / "f.png").exists()
    assert isinstance(D3DXMatrixIdentity(0), D3DXMATRIX)
    assert isinstance(D3DXVec3Normalize(0, D3DXVECTOR3(1, 0, 0)), D3DXVECTOR3)
    assert D3DXMatrixInverse(0, 0, D3DXMatrixScaling(None, 2, 2, 2))._11 == pytest.approx(0.5)
    mesh = D3DXCreateSphere(dev, 1, 8, 6)
    assert D3DXComputeNormals(mesh, 0) == D3D_OK
    dev.SetFVF(D3DFVF_XYZ)
    src = dev.CreateVertexBuffer(12 * 4, 0, D3DFVF_XYZ, D3DPOOL_MANAGED, 0)
    dev.SetStreamSource(0, src, 0, 12)
    dst = dev.CreateVertexBuffer(20 * 4, 0, TL_FVF, D3DPOOL_SYSTEMMEM, 0)
    assert dev.ProcessVertices(0, 0, 4, dst, 0, 0) == D3D_OK
    asm = "vs_2_0\ndcl_position v0\nmov oPos, v0\n"
    buf, errors = D3DXAssembleShader(asm, len(asm), 0, 0, 0)
    assert buf.GetBufferSize() > 0
    code = "float4 main(float4 p : POSITION) : POSITION { return p; }"
    assert D3DXCompileShader(code, len(code), 0, 0, "main", "vs_2_0", 0)[0].GetBufferSize() > 0
    font = D3DXCreateFont(dev, 12, 0, 400, 1, False, 0, 0, 0, 0, "Arial")
    r = RECT()
    r.right, r.bottom = 16, 16
    font.DrawText(0, "x", -1, r, 0, 0xFFFFFFFF)
    # where D3D9 refuses NULL, 0 is refused the same way, naming the parameter
    for call, words in ((lambda: dev.SetRenderTarget(0, 0), "cannot be NULL"),
                        (lambda: dev.SetMaterial(0), "pMaterial is NULL"),
                        (lambda: dev.SetLight(0, 0), "pLight is NULL"),
                        (lambda: dev.SetViewport(0), "pViewport is NULL"),
                        (lambda: dev.SetTransform(D3DTS_WORLD, 0), "pMatrix is NULL"),
                        (lambda: dev.GetFrontBufferData(0, 0), "pDestSurface is NULL"),
                        (lambda: dev.CreateVertexDeclaration(0), "NULL"),
                        (lambda: dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, 0, 20), "pVertexStreamZeroData is NULL"),
                        (lambda: dev.CreateVertexShader(0), "is NULL"), (lambda: dev.CreatePixelShader(0), "is NULL"),
                        (lambda: dev.GetRenderTargetData(0, surf), "two live surfaces"),
                        (lambda: D3DXCreateFontIndirect(dev, 0), "D3DXFONT_DESC"),
                        (lambda: D3DXSaveSurfaceToFile(str(tmp_path / "n.png"), D3DXIFF_PNG, 0, 0, 0),
                         "needs an IDirect3DSurface9"),
                        (lambda: D3DXComputeNormals(0, 0), "needs an ID3DXMesh")):
        with pytest.raises(D3DError, match=words) as e:
            call()
        assert e.value.hr == D3DERR_INVALIDCALL


# ------------------------------------------------------------- input checks
def test_input_checks_name_the_parameter(device):
    device.SetFVF(TL_FVF)
    v64 = np.zeros((3, 5), np.float64)
    with pytest.raises(TypeError, match="pVertexStreamZeroData is a float64 array"):
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v64, 20)
    with pytest.raises(D3DError, match="rows of 16 bytes"):
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, np.zeros((3, 4), np.float32), 20)
    with pytest.raises(D3DError, match="has 24-byte rows"):
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, np.zeros(3, [("p", "<f4", 4), ("c", "<u4"), ("x", "<u4")]),
                               20)
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tl_vertices([(0, 0), (9, 0), (0, 9)]), 20)
    with pytest.raises(TypeError, match="pIndexData is a int64 array"):
        device.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, np.array([0, 1, 2]), D3DFMT_INDEX16,
                                      tl_vertices([(0, 0), (9, 0), (0, 9)]), 20)
    with pytest.raises(TypeError, match="Color must be a D3DCOLOR"):
        device.Clear(0, None, D3DCLEAR_TARGET, 0.5, 1.0, 0)
    with pytest.raises(TypeError, match="Color must be a D3DCOLOR"):
        device.Clear(0, None, D3DCLEAR_TARGET, "red", 1.0, 0)
    with pytest.raises(TypeError, match="pMaterial must be a D3DMATERIAL9, not list"):
        device.SetMaterial([1, 2, 3])
    with pytest.raises(TypeError, match="D3DXMatrixRotationY: Angle must be a number"):
        D3DXMatrixRotationY(D3DXMATRIX(), "b")
    with pytest.raises(TypeError, match="pRects must hold D3DRECTs"):
        device.Clear(1, [0], D3DCLEAR_TARGET, 0, 1.0, 0)


# ------------------------------------------------------------- captures as the screen shows them
def test_captures_and_rich_display_are_opaque(tmp_path):
    dev = make_device(8, 8, D3DFMT_A8R8G8B8)
    dev.Clear(0, 0, D3DCLEAR_TARGET, 0x00000000, 1.0, 0)        # the books' clear: alpha 0
    surf = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert (surf.to_rgba()[..., 3] == 0).all()                   # the data keeps its alpha
    D3DXSaveSurfaceToFile(str(tmp_path / "data.png"), D3DXIFF_PNG, surf, None, None)
    assert Image.open(tmp_path / "data.png").mode == "RGBA"      # as D3DX writes it
    dev.capture_frames(tmp_path / "cap")
    dev.Present(None, None, None, None)
    img = Image.open(tmp_path / "cap" / "frame_00001.png")
    assert img.mode == "RGB" and img.getpixel((0, 0)) == (0, 0, 0)
    import io
    shown = Image.open(io.BytesIO(surf._repr_png_()))
    assert shown.mode == "RGB"


def test_sample_out_writes_the_format_its_extension_names(tmp_path):
    sample = os.path.join(ROOT, "samples", "color_triangle.py")
    out = tmp_path / "x.jpg"
    p = subprocess.run([sys.executable, sample, "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:3] == b"\xff\xd8\xff"                # JPEG, not PNG bytes
    assert Image.open(out).format == "JPEG"
    p = subprocess.run([sys.executable, sample, "--out", str(tmp_path / "x.gif")], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 2 and "must end in" in p.stderr
    app_dev = make_device(4, 4)
    with pytest.raises(ValueError, match="must end in"):
        app.SaveFrame(app_dev, tmp_path / "y.webp")


def test_source_folder_without_its_build_says_what_to_do(tmp_path):
    src = os.path.join(ROOT, "d3d9emu")
    shutil.copytree(src, tmp_path / "d3d9emu", ignore=shutil.ignore_patterns("_native*", "__pycache__"))
    # an editable install's import hook would find the built tree: leave only the folder's copy
    code = ("import sys; sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in repr(f).lower()]; "
            "sys.path.insert(0, '.'); import d3d9emu")
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    assert p.returncode != 0
    assert "python -m pip install -e ." in p.stderr and "not built" in p.stderr, p.stderr
