"""The project's fuzzer: seeded random calls over the whole API surface, each batch in a child
process (not a test; the suite runs a short seeded run in tests/unit/test_api_fuzz.py).

    python tools/fuzz.py --calls 1000000 [--seed 0] [--batch 2000] [--jobs 2] [--timeout 60]
    python tools/fuzz.py --replay finding.json          # re-run a shrunk reproducer

Each batch makes a device (HAL or REF, random size, formats, thread count) and a pool of
objects (buffers, declarations, surfaces, meshes, shaders, state blocks), then calls methods of
the pool's objects and the D3DX functions with arguments drawn from edge values: 0, 1, huge,
negative, NaN, inf, denormals, numpy scalars of every width, floats where ints go, strings,
None, lists, wrong structures, buffers of the wrong size - and, most of the time, plausible
values, so that the calls reach past the first check. Shader bytecode (random programs from
d3d9emu.shader.generate, bit-flipped and truncated), assembler text and HLSL source (the
samples' effects, mutated) go through CreateVertexShader / CreatePixelShader /
D3DXAssembleShader / D3DXDisassembleShader / D3DXCompileShader / D3DXCreateEffect[Ex], and
draws run with the shaders bound (on the REF device, and on the HAL through its C shader VM).
Each pool holds two of the samples' effects, a constant table and an effect pool; the ID3DXEffect and ID3DXConstantTable methods are called
with their handles (parameters, members, elements, annotations, techniques, passes, functions,
constants - some of the other effect's), their names, values of every shape, Begin/BeginPass/
EndPass/End in any order. --stats FILE writes the results of every method and function.

Every call is classified: ok, D3DError, a clear TypeError/ValueError (its message names a
parameter of the call), another exception (a finding), a crash (the child died) or a hang (no
answer within --timeout). At the end of each batch the child draws a known frame on a fresh
state and checks it (a wrong frame is a finding). Findings are shrunk: the batch's calls are
cut down (delta debugging, each candidate replayed in a fresh child) to the fewest that still
give the same failure, and written as JSON (replay with --replay) and as a Python reproducer.
Prints one JSON summary line; exits 1 on any finding.
"""
import argparse
import inspect
import json
import math
import os
import random
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# ------------------------------------------------------------------ argument generation
# An argument is a JSON-able description, built by the parent and materialised in the child:
#   ["i", n] int; ["f", x] float (or "nan"/"inf"/"-inf"); ["b", bool]; ["np", dtype, value];
#   ["s", text]; ["n"] None; ["obj", kind, k] the pool's k-th object of a kind;
#   ["st", name, {field: arg}] a structure; ["arr", dtype, n, fill] a numpy array;
#   ["bytes", n]; ["list", [args]]; ["tok", kind, seed, mutation] shader tokens;
#   ["asm", seed, mutation]; ["hlsl", k, mutation]; ["c", name] a constant of the package.

HUGE = [2 ** 31 - 1, 2 ** 31, 2 ** 32 - 1, 2 ** 32, 2 ** 40, 2 ** 63, 2 ** 64, 10 ** 30]
EDGE_INTS = [0, 1, 2, 3, 4, 7, 16, 255, 256, 65535, 65536, -1, -2, -2 ** 31, -2 ** 31 - 1] + HUGE
EDGE_FLOATS = ["nan", "inf", "-inf", 0.0, -0.0, 1.0, -1.0, 0.5, 1e-45, 1e-38, 3.4028235e38, 1e39, 1e308, -1e300]
NP_INTS = ["int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"]
NP_FLOATS = ["float16", "float32", "float64"]
OBJECT_KINDS = ["device", "vb", "ib", "decl", "surface", "rt", "ds", "mesh", "vs", "ps", "sb", "buffer", "font",
                "effect", "ctab", "epool"]
HANDLE_KINDS = ["param", "tech", "pass", "func", "annot", "const"]
PROFILES = ["vs_1_1", "vs_2_0", "vs_2_a", "vs_3_0", "ps_2_0", "ps_2_b", "ps_3_0", "ps_1_4", "fx_2_0", "tx_1_0", "xx_9_9"]
STRUCTS = ["D3DMATERIAL9", "D3DLIGHT9", "D3DVIEWPORT9", "RECT", "D3DRECT", "D3DXMATRIX", "D3DXVECTOR3",
           "D3DXVECTOR4", "D3DXVECTOR2", "D3DXCOLOR", "D3DXQUATERNION", "D3DXPLANE", "D3DPRESENT_PARAMETERS",
           "D3DVERTEXELEMENT9", "D3DXFONT_DESC"]

# plausible values by parameter name
DOMAINS = {
    "PrimitiveType": [1, 2, 3, 4, 5, 6, 4, 5, 6, 0, 7], "Type": [0, 1, 2, 3, 4, 5, 6], "State": None,
    "StreamNumber": [0, 0, 0, 1, 15, 16], "Stride": [0, 12, 16, 20, 24, 28, 32, 508, 512],
    "VertexStreamZeroStride": [12, 16, 20, 24, 28, 32, 0, 4],
    "Format": None, "IndexDataFormat": [101, 102, 0, 21], "Pool": [0, 1, 2, 3, 4],
    "Usage": [0, 8, 0x200, 1, 2], "FVF": None, "Flags": [0, 1, 2, 3, 4, 7, 0x10, 0x2000],
    "Index": [0, 1, 2, 7, 8, 100, 2 ** 32 - 1], "Enable": [0, 1, True, False, 128],
    "RenderTargetIndex": [0, 1], "iSwapChain": [0, 1], "iBackBuffer": [0, 1, 3],
    "Width": [1, 2, 16, 64, 100, 0, 8192, 8193], "Height": [1, 2, 16, 64, 100, 0, 8192, 8193],
    "Length": [1, 12, 60, 600, 6000, 0, 2 ** 31], "Count": [0, 1, 2, 3],
    "MultiSample": [0, 1], "BaseVertexIndex": [0, 1, -1, -3, 100], "MinVertexIndex": [0, 1],
    "NumVertices": [0, 3, 4, 24, 1000], "StartVertex": [0, 1, 2, 3, 100],
    "PrimitiveCount": [0, 1, 2, 3, 8, 100, 1000, 5000], "primCount": [0, 1, 2, 3, 12, 100],
    "startIndex": [0, 1, 3, 6], "StartRegister": [0, 1, 4, 255, 256, 8191, 224], "Vector4fCount": [0, 1, 2, 4],
    "Vector4iCount": [0, 1, 2, 16], "BoolCount": [0, 1, 2, 16], "AttribId": [0, 1, 2],
    "NumFaces": [1, 2, 12, 100], "NumVertices_mesh": [3, 8, 100], "Options": [0, 0x220, 1, 0x200],
    "Slices": [1, 2, 3, 8, 20], "Stacks": [1, 2, 3, 8, 20], "Sides": [1, 2, 3, 8], "Rings": [1, 2, 3, 8],
    "OffsetInBytes": [0, 4, 8, 12, 3, 600], "OffsetToLock": [0, 4, 12], "SizeToLock": [0, 4, 12, 60],
    "SrcStartIndex": [0, 1, 3], "DestIndex": [0, 1], "VertexCount": [0, 1, 3, 4],
}
FLOAT_NAMES = {"Z", "Angle", "Radius", "Radius1", "Radius2", "Length_f", "Width_f", "Height_f", "Depth",
               "InnerRadius", "OuterRadius", "s", "f", "Yaw", "Pitch", "Roll", "zn", "zf", "fovy", "Aspect",
               "x", "y", "z", "w", "t", "sx", "sy", "sz"}


class ArgGen:
    def __init__(self, rng, consts):
        self.rng = rng
        self.consts = consts           # {prefix: [values]} of the package's constants

    def edge(self):
        r = self.rng
        k = r.random()
        if k < 0.3:
            return ["i", r.choice(EDGE_INTS)]
        if k < 0.45:
            f = r.choice(EDGE_FLOATS)
            return ["f", f]
        if k < 0.6:
            return ["np", r.choice(NP_INTS), r.choice([0, 1, 3, 255, 65535, -1, 2 ** 31, 2 ** 32 - 1])]
        if k < 0.65:
            return ["np", r.choice(NP_FLOATS), r.choice([0.5, 1.0, "nan", "inf", 1e30])]
        if k < 0.7:
            return ["b", r.random() < 0.5]
        if k < 0.76:
            return ["s", r.choice(["", "a", "red", "0", "1.5", "\x00"])]
        if k < 0.82:
            return ["n"]
        if k < 0.86:
            return ["list", [["i", 1], ["f", 2.0]] if r.random() < 0.5 else []]
        if k < 0.9:
            return ["bytes", r.choice([0, 1, 4, 20, 60, 600, 4096])]
        if k < 0.95:
            return ["st", r.choice(STRUCTS), {}]
        return ["obj", r.choice(OBJECT_KINDS), r.randrange(3)]

    def plausible(self, name, kind):
        r = self.rng
        special = self.effect_arg(name, kind)
        if special is not None:
            return special
        if name in DOMAINS and DOMAINS[name] is not None:
            return ["i", r.choice(DOMAINS[name])]
        if name == "State":
            if "Transform" in kind:
                return ["i", r.choice([2, 3, 256, 257, 16, 23, 0, 511, 512])]
            return ["c", r.choice(self.consts["D3DRS_"])]
        if name == "Value":
            v = r.random()
            if v < 0.5:
                return ["i", r.choice([0, 1, 2, 3, 4, 5, 8, 0xF, 0xFFFFFFFF, 0x3F800000])]
            return ["f", r.choice([0.0, 1.0, 2.0, 64.0, 1e-6, 300.0])]
        if name == "FVF":
            return ["i", r.choice([0x42, 0x44, 0x12, 0x2, 0x4, 0x52, 0x142, 0x112, 0x400, 0xFFFFFFFF, 0x1])]
        if name == "Format":
            return ["c", r.choice(self.consts["D3DFMT_"])]
        if name in ("Color",):
            return ["i", r.choice([0, 0xFF000000, 0xFFFF0000, 0x12345678, 0xFFFFFFFF])]
        if name in ("Stencil",):
            return ["i", r.choice([0, 1, 255, 256])]
        if name.startswith("pp") or name in ("pOut",):
            return ["n"] if r.random() < 0.5 else ["st", r.choice(STRUCTS), {}]
        if name.startswith("p") and name[1:2].isupper():
            return self.pointer(name)
        if name in FLOAT_NAMES or name[:1].islower():
            return ["f", r.choice([0.0, 0.5, 1.0, 2.0, -1.0, 10.0, 3.14159])]
        return ["i", r.choice([0, 1, 2, 3, 4, 16, 64])]

    def effect_arg(self, name, kind):
        """Plausible arguments of the effect and constant-table API and of the HLSL entry points
        (handles of the pool's effects, their names, values of the parameters' sizes)."""
        r = self.rng
        if name in ("hParameter", "hConstant", "hObject", "hTechnique", "hPass", "hFunction"):
            k = r.random()
            if k < 0.12:
                return ["n"]
            if k < 0.3:
                return ["hname", r.randrange(64)]
            want = {"hParameter": "param", "hConstant": "const", "hTechnique": "tech", "hPass": "pass",
                    "hFunction": "func"}.get(name)
            if want is None or r.random() < 0.15:
                want = r.choice(HANDLE_KINDS)
            return ["h", want, r.randrange(64)]
        if name in ("pName", "pSemantic"):
            return ["hname", r.randrange(64)] if r.random() < 0.7 else ["s", r.choice(["", "POSITION", "x", "P0"])]
        if name in ("Pass",):
            return ["i", r.choice([0, 0, 1, 2])]
        if name == "SrcDataLen":
            return ["srclen"] if r.random() < 0.7 else r.choice([["n"], ["i", 0], ["i", 10], ["i", 2 ** 40]])
        if name == "pSrcData":
            if "Assemble" in kind:
                return ["asm", r.randrange(10 ** 6), r.randrange(4)] if r.random() < 0.9 else \
                    ["hlsl", r.randrange(50), r.randrange(4)]
            if "Effect" in kind or "Compile" in kind:
                return ["hlsl", r.randrange(50), r.choice([0, 0, 1, 2, 3])]     # intact half the time
            return None
        if name == "pFunctionName":
            return ["entry", r.randrange(50), r.randrange(4)] if r.random() < 0.85 else ["s", r.choice(["", "main"])]
        if name == "pProfile":
            return ["profile", r.randrange(50), r.randrange(4)] if r.random() < 0.7 else ["s", r.choice(PROFILES)]
        if name in ("pDefines", "pInclude", "pSkipConstants", "pPool", "pComments"):
            k = r.random()
            if k < 0.75:
                return ["n"]
            if name == "pPool":
                return ["obj", "epool", 0]
            if name == "pSkipConstants":
                return ["hname", r.randrange(64)]
            if name == "pDefines":
                return ["macros", r.randrange(4)]
            return self.edge()
        if name == "pData":
            return r.choice([["arr", "float32", r.choice([1, 3, 4, 16]), 1.0], ["bytes", r.choice([0, 4, 16, 64, 4096])],
                             ["st", "D3DXMATRIX", {}], ["st", "D3DXVECTOR4", {}], ["list", [["f", 1.0]] * 4]])
        if name in ("Bytes", "Count") and ("Array" in kind or "Value" in kind):
            return ["i", r.choice([0, 1, 2, 3, 4, 12, 16, 64, 65, 2 ** 31])]
        if name in ("pb", "pn", "pf"):
            v = {"pb": ["b", True], "pn": ["i", 3], "pf": ["f", 0.5]}[name]
            return r.choice([["list", [v] * r.choice([0, 1, 2, 4, 16])], ["arr", "float32", 4, 1.0], ["n"]])
        if name in ("b", "n"):
            return r.choice([["i", 0], ["i", 1], ["b", True], ["i", -1]])
        if name == "pVector":
            return r.choice([["st", "D3DXVECTOR4", {}], ["list", [["st", "D3DXVECTOR4", {}]] * r.choice([1, 2, 3])],
                             ["st", "D3DXVECTOR3", {}]])
        if name == "ppMatrix":
            return ["list", [["st", "D3DXMATRIX", {}]] * r.choice([0, 1, 2, 4])]
        if name == "pMatrix" and "Array" in kind:
            return r.choice([["list", [["st", "D3DXMATRIX", {}]] * r.choice([0, 1, 2, 4])], ["st", "D3DXMATRIX", {}]])
        if name == "pString":
            return ["s", r.choice(["", "text", "\x00"])]
        if name == "pTexture":
            return ["n"]
        if name == "pShader" and "Disassemble" in kind:
            return ["tok", r.choice(["vs", "ps"]), r.randrange(10 ** 6), r.randrange(4)]
        if name == "EnableColorCode":
            return ["b", r.random() < 0.2]
        return None

    def pointer(self, name):
        r = self.rng
        n = name.lower()
        table = [
            ("vertexstreamzerodata", lambda: ["arr", r.choice(["float32", "float32", "float64", "uint8", "tl"]),
                                              r.choice([0, 3, 4, 30, 300, 3000, 30000]), r.choice([0.0, 1.0, 100.0, "nan"])]),
            ("indexdata", lambda: (["arr", r.choice(["uint16", "uint32", "int64"]), r.choice([0, 3, 6, 30, 3000]),
                                    r.choice([0, 1, 2, 5, 70000])] if name == "pIndexData" else ["obj", "ib", r.randrange(3)])),
            ("streamdata", lambda: ["obj", "vb", r.randrange(3)]),
            ("rendertarget", lambda: ["obj", r.choice(["rt", "surface", "ds"]), r.randrange(2)]),
            ("zstencil", lambda: ["obj", r.choice(["ds", "rt"]), r.randrange(2)]),
            ("surface", lambda: ["obj", r.choice(["surface", "rt", "ds"]), r.randrange(2)]),
            ("decl", lambda: ["obj", "decl", r.randrange(3)]),
            ("vertexelements", lambda: ["decl_elems", r.randrange(6)]),
            ("declaration", lambda: ["decl_elems", r.randrange(6)]),
            ("material", lambda: ["st", "D3DMATERIAL9", {"Power": ["f", r.choice([0.0, 8.0, "nan"])]}]),
            ("light", lambda: ["st", "D3DLIGHT9", {"Type": ["i", r.choice([0, 1, 2, 3, 4])],
                                                   "Range": ["f", r.choice([0.0, 10.0, "inf"])],
                                                   "Attenuation0": ["f", r.choice([0.0, 1.0, -1.0])]}]),
            ("viewport", lambda: ["st", "D3DVIEWPORT9", {"X": ["i", r.choice([0, 1, 10, 2 ** 31])],
                                                         "Width": ["i", r.choice([0, 1, 10, 64, 1000])],
                                                         "Height": ["i", r.choice([0, 1, 10, 64])],
                                                         "MaxZ": ["f", r.choice([1.0, 0.0, "nan"])]}]),
            ("rects", lambda: ["list", [["st", "D3DRECT", {"x1": ["i", r.choice([0, 5, -5, 2 ** 31 - 1])],
                                                           "x2": ["i", r.choice([0, 10, 100, -2 ** 31])],
                                                           "y2": ["i", r.choice([0, 10, 100])]}]]]),
            ("rect", lambda: ["st", "RECT", {"left": ["i", r.choice([0, 10, 100, -5])],
                                             "top": ["i", r.choice([0, 10, 200, -2 ** 31])],
                                             "right": ["i", r.choice([0, 5, 50, 2 ** 31 - 1])],
                                             "bottom": ["i", r.choice([0, 5, 50])]}]),
            ("matrix", lambda: ["st", "D3DXMATRIX", {"_11": ["f", r.choice([1.0, 0.0, "nan", 1e30])],
                                                     "_44": ["f", r.choice([1.0, 0.0, -1.0])],
                                                     "_34": ["f", r.choice([0.0, 1.0])]}]),
            ("plane", lambda: ["list", [["f", 1.0], ["f", 0.0], ["f", 0.0], ["f", r.choice([0.0, "nan"])]]]),
            ("function", lambda: ["tok", r.choice(["vs", "ps"]), r.randrange(10 ** 6), r.randrange(4)]),
            ("shader", lambda: ["obj", r.choice(["vs", "ps"]), r.randrange(2)]),
            ("constantdata", lambda: ["arr", r.choice(["float32", "int32", "float64"]), r.choice([0, 4, 16, 64]),
                                      r.choice([1.0, "nan"])]),
            ("srcdata", lambda: r.choice([["asm", r.randrange(10 ** 6), r.randrange(4)],
                                          ["hlsl", r.randrange(50), r.randrange(4)]])),
            ("srcfile", lambda: ["s", r.choice(["", "nofile.hlsl"])]),
            ("mesh", lambda: ["obj", "mesh", r.randrange(2)]),
            ("device", lambda: ["obj", "device", 0]),
            ("v", lambda: ["st", r.choice(["D3DXVECTOR3", "D3DXVECTOR4", "D3DXVECTOR2"]), {}]),
            ("m", lambda: ["st", "D3DXMATRIX", {}]),
            ("q", lambda: ["st", "D3DXQUATERNION", {}]),
            ("c", lambda: ["st", "D3DXCOLOR", {}]),
            ("p", lambda: ["st", "D3DXPLANE", {}]),
        ]
        for key, make in table:
            if key in n:
                return make()
        return self.edge()

    def args_for(self, params, kind):
        out = []
        # the compilers' arguments are edge values less often, so more sources get compiled
        # (and the draws, so more of them reach C)
        p_edge = 0.05 if kind.startswith(("D3DXCompile", "D3DXCreateEffect", "D3DXAssemble")) else \
            0.07 if kind.startswith("Draw") else 0.15
        for name in params:
            out.append(self.edge() if self.rng.random() < p_edge else self.plausible(name, kind))
        # UP draws unbind stream 0 (as D3D9 does): rebind it to something drawable half the time
        if kind == "SetStreamSource" and len(params) == 4 and self.rng.random() < 0.5:
            out = [["i", 0], ["obj", "vb", self.rng.choice([0, 2])], ["i", self.rng.choice([0, 0, 20])],
                   ["i", self.rng.choice([20, 16])]]
        # index data of the index format's width, most of the time
        if "pIndexData" in params and "IndexDataFormat" in params and self.rng.random() < 0.7:
            fmt, data = out[params.index("IndexDataFormat")], out[params.index("pIndexData")]
            if fmt[0] == "i" and fmt[1] in (101, 102) and data[0] == "arr":
                data[1] = "uint16" if fmt[1] == 101 else "uint32"
        # an HLSL entry point and profile coherent with the source, most of the time
        if "pSrcData" in params and out[params.index("pSrcData")][0] == "hlsl":
            src = out[params.index("pSrcData")]
            for i, name in enumerate(params):
                if out[i][0] in ("entry", "profile"):
                    out[i] = [out[i][0], src[1], out[i][2]]
        return out


# ------------------------------------------------------------------ the calls
def _surface(module):
    """(kind, method name, parameter names) of every public method of the pool's objects, and
    ("fn", name, params) of the module-level D3DX functions."""
    import d3d9emu
    from d3d9emu.d3dx.mesh import ID3DXMesh
    from d3d9emu.d3dx.font import ID3DXFont
    from d3d9emu.d3dx.buffer import ID3DXBuffer
    classes = {"device": d3d9emu.IDirect3DDevice9, "vb": d3d9emu.IDirect3DVertexBuffer9,
               "ib": d3d9emu.IDirect3DIndexBuffer9, "decl": d3d9emu.IDirect3DVertexDeclaration9,
               "surface": d3d9emu.IDirect3DSurface9, "mesh": ID3DXMesh, "vs": d3d9emu.IDirect3DVertexShader9,
               "ps": d3d9emu.IDirect3DPixelShader9, "sb": d3d9emu.IDirect3DStateBlock9, "buffer": ID3DXBuffer,
               "font": ID3DXFont, "effect": d3d9emu.ID3DXEffect, "ctab": d3d9emu.ID3DXConstantTable,
               "epool": d3d9emu.ID3DXEffectPool}
    calls = []
    skip = {"Release", "set_threads", "capture_frames", "Reset"}      # Reset and Release: below, rarely
    for kind, cls in classes.items():
        for name in dir(cls):
            if name.startswith("_") or name in skip:
                continue
            fn = getattr(cls, name)
            if not callable(fn) or isinstance(fn, property):
                continue
            try:
                params = [p for p in inspect.signature(fn).parameters if p != "self"]
                sig = inspect.signature(fn)
                params = [p.name for p in sig.parameters.values()
                          if p.name != "self" and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
            except (TypeError, ValueError):
                continue
            calls.append((kind, name, params))
    for name in d3d9emu.__all__:
        obj = getattr(d3d9emu, name)
        if not callable(obj) or isinstance(obj, type) or name in ("Direct3DCreate9", "DirectInput8Create",
                                                                 "D3DXCompileShaderFromFile",
                                                                 "D3DXAssembleShaderFromFile", "HR"):
            continue
        try:
            sig = inspect.signature(obj)
        except (TypeError, ValueError):
            continue
        params = [p.name for p in sig.parameters.values() if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
        calls.append(("fn", name, params))
    return calls


def make_batch(seed, n):
    """The description of one batch: the device and n calls."""
    import d3d9emu
    rng = random.Random(seed)
    consts = {p: [getattr(d3d9emu, c) for c in d3d9emu.__all__ if c.startswith(p) and isinstance(getattr(d3d9emu, c), int)]
              for p in ("D3DRS_", "D3DFMT_")}
    gen = ArgGen(rng, consts)
    surface = _surface(d3d9emu)
    weights = []
    for kind, name, params in surface:
        w = 1.0
        if kind == "device":
            w = 6.0 if name.startswith(("Draw", "Set", "Clear")) else 2.0
            w *= 2.0 if name == "SetStreamSource" else 1.0
        elif kind == "fn" and name.startswith("D3DX") and ("Matrix" in name or "Vec" in name or "Quaternion" in name
                                                            or "Plane" in name or "Color" in name):
            w = 0.4
        elif kind == "fn" and ("Shader" in name or "Create" in name):
            w = 3.0
        elif kind in ("effect", "ctab"):
            w = 1.5
        weights.append(w)
    dev = {"devtype": rng.choice([1, 1, 1, 2]), "w": rng.choice([1, 2, 17, 64, 200]), "h": rng.choice([1, 3, 16, 48, 150]),
           "fmt": rng.choice([21, 22]), "depth": rng.choice([75, 80, 77, 71, 82, None]),
           "threads": rng.choice([1, 2, 0]), "flags": rng.choice([0x40, 0x20, 0x80, 0x40 | 0x4]),
           "shaders": rng.random() < 0.5, "hal_shaders": rng.random() < 0.6, "fvf": rng.choice([0, 1, 1, 2])}
    calls = []
    while len(calls) < n:
        kind, name, params = rng.choices(surface, weights)[0]
        target = ["obj", kind, rng.randrange(2)] if kind != "fn" else ["fn"]
        args = gen.args_for(params, name)
        calls.append([target, name, args])
        if name.endswith("UP") and kind == "device" and rng.random() < 0.6 and len(calls) < n:
            # a UP draw leaves stream 0 unbound (D3D9): programs rebind it before their next draw
            calls.append([["obj", "device", 0], "SetStreamSource",
                          [["i", 0], ["obj", "vb", rng.choice([0, 2])], ["i", 0], ["i", rng.choice([20, 16])]]])
    return {"seed": seed, "device": dev, "calls": calls}


# ------------------------------------------------------------------ the child
def _materialise(a, pool, ctx):
    import numpy as np
    import d3d9emu
    t = a[0]
    if t == "i":
        return a[1]
    if t == "f":
        return float(a[1]) if isinstance(a[1], str) else a[1]
    if t == "b":
        return a[1]
    if t == "np":
        v = float(a[2]) if isinstance(a[2], str) else a[2]
        with np.errstate(all="ignore"):
            try:
                return np.array(v).astype(a[1])[()]
            except (OverflowError, ValueError):
                return np.array(0).astype(a[1])[()]
    if t == "s":
        return a[1]
    if t == "n":
        return None
    if t == "c":
        return a[1]
    if t == "bytes":
        return bytes(a[1])
    if t == "list":
        return [_materialise(x, pool, ctx) for x in a[1]]
    if t == "obj":
        objs = pool.get(a[1]) or []
        return objs[a[2] % len(objs)] if objs else None
    if t == "st":
        cls = getattr(d3d9emu, a[1])
        obj = cls()
        if a[1] == "D3DXMATRIX" or a[1] == "D3DMATRIX":
            for i in range(4):
                obj.m[i][i] = 1.0
        for f, v in a[2].items():
            try:
                setattr(obj, f, _materialise(v, pool, ctx))
            except (TypeError, ValueError, OverflowError, AttributeError):
                pass
        return obj
    if t == "arr":
        dtype, n, fill = a[1], a[2], a[3]
        fill = float(fill) if isinstance(fill, str) else fill
        if dtype == "tl":
            v = np.zeros(n, [("p", "<f4", 4), ("c", "<u4")])
            rng = np.random.default_rng(n)
            v["p"][:, :2] = rng.uniform(-20, 300, (n, 2))
            v["p"][:, 2] = rng.uniform(-0.5, 1.5, n)
            v["p"][:, 3] = 1.0
            v["c"] = 0xFF8040C0
            return v
        with np.errstate(all="ignore"):
            arr = np.full(n * (5 if "float" in dtype else 1), fill).astype(dtype)
        if "int" in dtype and n:
            arr[:] = np.arange(len(arr)) % max(1, int(fill) if fill == fill and abs(fill) < 1e9 else 1)
        return arr
    if t == "decl_elems":
        k = a[1]
        E = d3d9emu.D3DVERTEXELEMENT9
        L = d3d9emu
        sets = [
            [E(0, 0, L.D3DDECLTYPE_FLOAT4, 0, L.D3DDECLUSAGE_POSITIONT, 0), E(0, 16, L.D3DDECLTYPE_D3DCOLOR, 0, L.D3DDECLUSAGE_COLOR, 0)],
            [E(0, 0, L.D3DDECLTYPE_FLOAT3, 0, L.D3DDECLUSAGE_POSITION, 0), E(0, 12, L.D3DDECLTYPE_FLOAT3, 0, L.D3DDECLUSAGE_NORMAL, 0)],
            [E(0, 0, L.D3DDECLTYPE_FLOAT3, 0, L.D3DDECLUSAGE_POSITION, 0), E(1, 0, L.D3DDECLTYPE_D3DCOLOR, 0, L.D3DDECLUSAGE_COLOR, 0)],
            [E(0, 0, L.D3DDECLTYPE_SHORT4N, 0, L.D3DDECLUSAGE_POSITION, 0), E(0, 8, L.D3DDECLTYPE_FLOAT16_4, 0, L.D3DDECLUSAGE_COLOR, 1)],
            [E(15, 500, L.D3DDECLTYPE_UBYTE4N, 0, L.D3DDECLUSAGE_POSITION, 0)],
            [E(0, 0, 17, 0, 0, 0)],
        ]
        return sets[k % len(sets)] + [d3d9emu.D3DDECL_END()]
    if t == "tok":
        from d3d9emu.shader import encode
        from d3d9emu.shader.generate import random_program
        kind, seed, mutation = a[1], a[2], a[3]
        versions = {"vs": ["vs_1_1", "vs_2_0", "vs_2_x", "vs_3_0"], "ps": ["ps_1_1", "ps_1_4", "ps_2_0", "ps_2_x", "ps_3_0"]}
        r = random.Random(seed)
        try:
            toks = list(encode(random_program(seed, r.choice(versions[kind]))))
        except Exception:  # noqa: BLE001 - a generator limit is not what is fuzzed here
            toks = [0xFFFE0200, 0x0000FFFF]
        return _mutate_tokens(toks, r, mutation)
    if t == "asm":
        from d3d9emu.shader import encode
        from d3d9emu.shader.disasm import disassemble
        from d3d9emu.shader.generate import random_program
        r = random.Random(a[1])
        try:
            text = disassemble(encode(random_program(a[1], r.choice(["vs_2_0", "ps_2_0", "vs_3_0", "ps_1_4"]))))
        except Exception:  # noqa: BLE001
            text = "vs_2_0\nmov oPos, v0\n"
        return _mutate_text(text, r, a[2])
    if t in ("entry", "profile"):
        pairs = _hlsl_entries(ctx, a[1])
        if not pairs:
            return "main" if t == "entry" else "vs_2_0"
        prof, entry = pairs[a[2] % len(pairs)]
        return entry if t == "entry" else prof
    if t == "srclen":
        return SRCLEN
    if t == "h":
        hs = pool.get("h_" + a[1]) or []
        return hs[a[2] % len(hs)] if hs else None
    if t == "hname":
        names = pool.get("h_names") or ["gWVP"]
        return names[a[1] % len(names)]
    if t == "macros":
        M = d3d9emu.D3DXMACRO
        sets = [[M("X", "1"), M(None, None)], [M("gWVP", "gWorld")], [M("", "")], [None, M("A", None)]]
        return sets[a[1] % len(sets)]
    if t == "hlsl":
        r = random.Random(a[1])
        srcs = ctx.setdefault("hlsl", _hlsl_sources())
        return _mutate_text(srcs[a[1] % len(srcs)], r, a[2]) if srcs else "float4 main() : COLOR { return 1; }"
    raise ValueError("unknown argument description %r" % (a,))


SRCLEN = object()        # SrcDataLen: the length of the call's pSrcData, filled in once it is made


def _hlsl_entries(ctx, k):
    """(profile, entry) pairs of the k-th HLSL source's `compile` statements."""
    import re
    srcs = ctx.setdefault("hlsl", _hlsl_sources())
    if not srcs:
        return []
    return re.findall(r"compile\s+(\w+)\s+(\w+)\s*\(", srcs[k % len(srcs)])


def _fill_srclen(values, params):
    if not any(v is SRCLEN for v in values):
        return values
    src = values[params.index("pSrcData")] if "pSrcData" in params else None
    n = len(src.encode() if isinstance(src, str) else src) if isinstance(src, (str, bytes)) else None
    return [n if v is SRCLEN else v for v in values]


def _mutate_tokens(toks, r, mutation):
    if mutation == 0 or not toks:
        return toks
    t = list(toks)
    for _ in range(r.randrange(1, 4)):
        op = r.randrange(4)
        i = r.randrange(len(t))
        if op == 0:
            t[i] ^= 1 << r.randrange(32)
        elif op == 1:
            t = t[:i]
        elif op == 2:
            t.insert(i, r.choice([0, 0xFFFF, 0xFFFE, 0x80000000, r.getrandbits(32)]))
        else:
            t[i] = r.getrandbits(32)
        if not t:
            break
    return t


def _mutate_text(text, r, mutation):
    if mutation == 0 or not text:
        return text
    s = text
    for _ in range(r.randrange(1, 5)):
        i = r.randrange(len(s) + 1)
        op = r.randrange(5)
        if op == 0:
            s = s[:i] + s[i + 1:]
        elif op == 1:
            s = s[:i] + r.choice(["(", ")", "{", "}", ";", ",", "[", "]", "1e99", "-", ".", "float4", "\n", "#", "x"]) + s[i:]
        elif op == 2:
            j = r.randrange(len(s) + 1)
            s = s[:i] + s[j:j + 40] + s[i:]
        elif op == 3:
            s = s[:i]
        else:
            s = s.replace(r.choice(["float", "return", "mul", ";", "0", "1", "c0", "r0", "v0"]),
                          r.choice(["int", "", "(", "9999999999", "r99", "c300", "half"]), 1)
        if not s:
            break
    return s


def _hlsl_sources():
    root = os.path.join(os.path.dirname(HERE), "samples", "fx")
    out = []
    if os.path.isdir(root):
        for name in sorted(os.listdir(root)):
            if name.endswith((".fx", ".hlsl")):
                with open(os.path.join(root, name), encoding="utf-8", errors="replace") as f:
                    out.append(f.read())
    return out


def _build_pool(desc):
    import numpy as np
    import d3d9emu
    from d3d9emu.testing import make_device
    L = d3d9emu
    d = desc["device"]
    dev = make_device(d["w"], d["h"], d["fmt"], d["depth"], devtype=d["devtype"], threads=d["threads"],
                      flags=d["flags"])
    pool = {"device": [dev]}
    tl = L.D3DFVF_XYZRHW | L.D3DFVF_DIFFUSE
    pool["vb"] = [dev.CreateVertexBuffer(n, 0, f, L.D3DPOOL_MANAGED, None) for n, f in ((600, tl), (60, 0x12), (20000, 0x42))]
    for vb in pool["vb"]:
        vb.Lock(0, 0, 0)[:] = np.random.default_rng(1).integers(0, 256, vb.size, dtype=np.uint8)
        vb.Unlock()
    pool["ib"] = [dev.CreateIndexBuffer(n, 0, f, L.D3DPOOL_MANAGED, None) for n, f in ((60, 101), (400, 102), (6, 101))]
    for ib in pool["ib"]:
        v = ib.Lock(0, 0, 0)
        v[:] = np.arange(len(v)) % 7
        ib.Unlock()
    pool["decl"] = [dev.CreateVertexDeclaration(_materialise(["decl_elems", k], {}, {})) for k in range(4)]
    pool["rt"] = [dev.CreateRenderTarget(w, h, L.D3DFMT_A8R8G8B8, 0, 0, False, None) for w, h in ((32, 32), (300, 7))]
    pool["ds"] = [dev.CreateDepthStencilSurface(w, h, f, 0, 0, False, None) for w, h, f in ((32, 32, 80), (400, 400, 75))]
    pool["surface"] = [dev.CreateOffscreenPlainSurface(d["w"], d["h"], L.D3DFMT_A8R8G8B8, L.D3DPOOL_SYSTEMMEM, None),
                       dev.GetBackBuffer(0, 0, 0)]
    pool["mesh"] = [L.D3DXCreateBox(dev, 1, 1, 1), L.D3DXCreateSphere(dev, 1, 6, 4)]
    # a drawable state to start from (the batch's calls change it), so most draws get past the
    # first checks and into C: pre-transformed or transformed vertices, stream 0 and indices bound
    # (before the state block, which Apply restores)
    if d.get("fvf", 1) == 1:
        dev.SetFVF(tl)
        dev.SetStreamSource(0, pool["vb"][0], 0, 20)
    elif d.get("fvf") == 2:
        dev.SetFVF(L.D3DFVF_XYZ | L.D3DFVF_DIFFUSE)
        dev.SetStreamSource(0, pool["vb"][2], 0, 16)
    dev.SetIndices(pool["ib"][0])
    pool["sb"] = [dev.CreateStateBlock(L.D3DSBT_ALL)]
    pool["font"] = [L.D3DXCreateFont(dev, 12, 0, 400, 1, False, 0, 0, 0, 0, "Arial")]
    pool["vs"], pool["ps"] = [], []
    for kind, seed in (("vs", 1), ("vs", 2), ("ps", 1), ("ps", 2)):
        try:
            toks = _materialise(["tok", kind, seed, 0], {}, {})
            pool[kind].append((dev.CreateVertexShader if kind == "vs" else dev.CreatePixelShader)(toks))
        except L.D3DError:
            pass
    pool["buffer"] = [L.D3DXCreateBuffer(64)]
    _effect_pool(dev, pool, desc["seed"])
    if d.get("shaders") and (d["devtype"] == L.D3DDEVTYPE_REF or d.get("hal_shaders")):
        # draws with shaders bound (the HAL runs them through its C shader VM)
        if pool["vs"]:
            dev.SetVertexShader(pool["vs"][0])
        if pool["ps"]:
            dev.SetPixelShader(pool["ps"][0])
    return dev, pool


def _effect_pool(dev, pool, seed):
    """Two of the samples' effects (created as the demos create them), a constant table of one of
    their vertex shaders, an effect pool, and the handles of all of them (parameters, members,
    elements, annotations, techniques, passes, functions, constants) with their names."""
    import d3d9emu as L
    ctx = {}
    srcs = ctx.setdefault("hlsl", _hlsl_sources())
    r = random.Random(seed)
    pool["epool"] = [L.D3DXCreateEffectPool()]
    pool["effect"], pool["ctab"] = [], []
    hs = {k: [] for k in HANDLE_KINDS}
    names = []
    for k in r.sample(range(len(srcs)), min(2, len(srcs))):
        src = srcs[k]
        try:
            e, _ = L.D3DXCreateEffect(dev, src, len(src), None, None, 0, pool["epool"][0] if r.random() < 0.3 else None)
        except L.D3DError:
            continue
        pool["effect"].append(e)
        todo = [e.GetParameter(None, i) for i in range(e.GetDesc().Parameters)]
        while todo:
            p = todo.pop()
            if p is None or len(hs["param"]) > 200:
                continue
            hs["param"].append(p)
            pd = e.GetParameterDesc(p)
            names.append(pd.Name)
            todo += [e.GetParameter(p, i) for i in range(pd.StructMembers)]
            todo += [e.GetParameterElement(p, i) for i in range(pd.Elements)]
            hs["annot"] += [e.GetAnnotation(p, i) for i in range(pd.Annotations)]
        for i in range(e.GetDesc().Techniques):
            t = e.GetTechnique(i)
            hs["tech"].append(t)
            td = e.GetTechniqueDesc(t)
            names.append(td.Name)
            hs["pass"] += [e.GetPass(t, j) for j in range(td.Passes)]
        hs["func"] += [e.GetFunction(i) for i in range(e.GetDesc().Functions)]
        for prof, entry in _hlsl_entries(ctx, k):
            if prof.startswith("vs") and not pool["ctab"]:
                try:
                    pool["ctab"].append(L.D3DXCompileShader(src, len(src), None, None, entry, prof, 0)[2])
                except L.D3DError:
                    pass
    for ct in pool["ctab"]:
        for i in range(ct.GetDesc().Constants):
            h = ct.GetConstant(None, i)
            hs["const"].append(h)
            names.append(ct.GetConstantDesc(h)[0].Name if isinstance(ct.GetConstantDesc(h), (list, tuple))
                         else ct.GetConstantDesc(h).Name)
    for k, v in hs.items():
        pool["h_" + k] = [h for h in v if h is not None]
    pool["h_names"] = names + ["nosuch", ""]


# Python's own messages (a bug slipping through, not a rule stated to the user)
_PYTHON_PHRASES = ("object is not", "has no attribute", "unsupported operand", "cannot be interpreted",
                   "argument must be", "object does not support", "can't multiply", "invalid literal",
                   "not supported between", "takes ", "required argument", "Cannot cast", "object of type",
                   "could not convert", "out of bounds for", "unhashable", "index out of range")


def _clear_type_error(e, params):
    """A TypeError/ValueError raised on purpose: it names a parameter of the call (or the rule,
    in d3d9emu's words) and is not one of Python's own messages."""
    msg = str(e)
    if any(p in msg for p in _PYTHON_PHRASES):
        return False
    return (any(p and p in msg for p in params) or " must be " in msg or " holds a " in msg or " need" in msg or
            ", not " in msg)


def _known_frame(dev):
    """Draw a known triangle on a freshly reset state; -> whether the frame is right."""
    import numpy as np
    import d3d9emu as L
    pp = dev._pp
    if getattr(dev, "_sb_recording", None) is not None:
        dev.EndStateBlock()            # a batch may end while recording a state block
    dev.set_options(force_generic=False, simd=True, strict=False)   # the known frame: the default mode
    dev.Reset(L.D3DPRESENT_PARAMETERS.from_buffer_copy(pp))
    dev.SetVertexShader(None)
    dev.SetPixelShader(None)
    w, h = pp.BackBufferWidth, pp.BackBufferHeight
    dev.Clear(0, None, L.D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
    v = np.zeros(3, [("p", "<f4", 4), ("c", "<u4")])
    v["p"] = [(0, 0, 0.5, 1), (2 * w + 2, 0, 0.5, 1), (0, 2 * h + 2, 0.5, 1)]
    v["c"] = 0xFF00FF00
    dev.SetRenderState(L.D3DRS_ZENABLE, 0)
    dev.SetRenderState(L.D3DRS_CULLMODE, L.D3DCULL_NONE)
    dev.SetFVF(L.D3DFVF_XYZRHW | L.D3DFVF_DIFFUSE)
    dev.DrawPrimitiveUP(L.D3DPT_TRIANGLELIST, 1, v, 20)
    rgba = dev.GetBackBuffer(0, 0, 0).to_rgba()
    return bool((rgba[..., 1] == 255).all() and not rgba[..., 0].any())


def child_main():
    """Run batches read from stdin (one JSON per line); one JSON result line per call."""
    import warnings
    warnings.simplefilter("ignore")
    import d3d9emu
    from d3d9emu import D3DError
    surface = {(k, n): p for k, n, p in _surface(d3d9emu)}
    for line in sys.stdin:
        desc = json.loads(line)
        ctx = {}
        out = sys.stdout
        try:
            dev, pool = _build_pool(desc)
        except D3DError as e:
            out.write(json.dumps({"setup": "d3derror", "msg": str(e)[:200]}) + "\n")
            out.flush()
            continue
        for k, (target, name, args) in enumerate(desc["calls"]):
            if target[0] == "fn":
                fn = getattr(d3d9emu, name)
                params = surface.get(("fn", name), [])
            else:
                obj = _materialise(target, pool, ctx)
                if obj is None:
                    out.write(json.dumps({"k": k, "r": "skip"}) + "\n")
                    continue
                fn = getattr(obj, name)
                params = surface.get((target[1], name), [])
            try:
                values = _fill_srclen([_materialise(a, pool, ctx) for a in args], params)
            except Exception as e:  # noqa: BLE001 - the fuzzer's own argument could not be made
                out.write(json.dumps({"k": k, "r": "skip", "msg": repr(e)[:100]}) + "\n")
                continue
            res = "ok"
            msg = ""
            try:
                r = fn(*values)
                _adopt(r, pool)
            except D3DError as e:
                res = "d3derror"
                msg = str(e)[:100]
            except (TypeError, ValueError) as e:
                res = "typeerror" if _clear_type_error(e, params) else "other"
                msg = "%s: %s" % (type(e).__name__, e)
                if res == "other":
                    import traceback
                    msg += " | " + "".join(traceback.format_exception(e, limit=-3)).replace("\n", " ")[-600:]
            except Exception as e:  # noqa: BLE001 - the finding
                import traceback
                res, msg = "other", "%s: %s" % (type(e).__name__, e)
                msg += " | " + "".join(traceback.format_exception(e, limit=-3)).replace("\n", " ")[-600:]
            out.write(json.dumps({"k": k, "r": res, "msg": msg[:900]}) + "\n")
            out.flush()
        try:
            ok = _known_frame(pool["device"][0])
        except Exception as e:  # noqa: BLE001
            ok = False
            out.write(json.dumps({"k": -1, "r": "other", "msg": "known frame: %r" % e}) + "\n")
        out.write(json.dumps({"end": True, "frame_ok": ok}) + "\n")
        out.flush()


def _adopt(r, pool):
    """Objects a call returned join the pool (a created buffer is fuzzed next)."""
    import d3d9emu
    kinds = {d3d9emu.IDirect3DVertexBuffer9: "vb", d3d9emu.IDirect3DIndexBuffer9: "ib",
             d3d9emu.IDirect3DVertexDeclaration9: "decl", d3d9emu.IDirect3DSurface9: "surface",
             d3d9emu.ID3DXMesh: "mesh", d3d9emu.IDirect3DVertexShader9: "vs", d3d9emu.IDirect3DPixelShader9: "ps",
             d3d9emu.IDirect3DStateBlock9: "sb", d3d9emu.ID3DXBuffer: "buffer", d3d9emu.ID3DXEffect: "effect",
             d3d9emu.ID3DXConstantTable: "ctab"}
    for x in (r if isinstance(r, tuple) else (r,)):
        kind = kinds.get(type(x))
        if kind is not None and len(pool.setdefault(kind, [])) < 8:
            pool[kind].append(x)


# ------------------------------------------------------------------ the parent
STATS = None                   # --stats: {kind.method: {result: count}}
STATS_LOCK = __import__("threading").Lock()


def run_batch(desc, timeout, env=None):
    """Run one batch in a fresh child; -> (counts, findings). A finding: (kind, call index, message)."""
    p = subprocess.Popen([sys.executable, os.path.abspath(__file__), "--child"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    p.stdin.write(json.dumps(desc) + "\n")
    p.stdin.close()
    counts = {"ok": 0, "d3derror": 0, "typeerror": 0, "other": 0, "crash": 0, "hang": 0, "skip": 0, "frame": 0}
    findings = []
    last = -1
    import selectors
    sel = selectors.DefaultSelector()
    sel.register(p.stdout, selectors.EVENT_READ)
    ended = False
    buf = ""
    deadline = time.monotonic() + timeout
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            p.kill()
            p.wait()
            counts["hang"] += 1
            findings.append(("hang", last + 1, "no answer within %ds after call %d" % (timeout, last)))
            break
        if not sel.select(min(left, 1.0)):
            if p.poll() is not None and not buf:
                break
            continue
        chunk = os.read(p.stdout.fileno(), 65536).decode()
        if not chunk:
            break
        buf += chunk
        while "\n" in buf:
            line, buf = buf.split("\n", 1)
            r = json.loads(line)
            deadline = time.monotonic() + timeout          # each call gets the timeout
            if "setup" in r:
                ended = True
                continue
            if r.get("end"):
                ended = True
                if not r["frame_ok"]:
                    counts["frame"] += 1
                    findings.append(("frame", last + 1, "the known frame was wrong after the batch"))
                continue
            last = max(last, r["k"])
            counts[r["r"]] += 1
            if STATS is not None and 0 <= r["k"] < len(desc["calls"]):
                c = desc["calls"][r["k"]]
                key = (c[0][1] if c[0][0] == "obj" else "fn") + "." + c[1]
                with STATS_LOCK:
                    STATS.setdefault(key, {}).setdefault(r["r"], 0)
                    STATS[key][r["r"]] += 1
            if r["r"] == "other":
                findings.append(("other", r["k"], r["msg"]))
    sel.close()
    rc = p.wait()
    err = p.stderr.read()
    if not ended and counts["hang"] == 0:
        counts["crash"] += 1
        findings.append(("crash", last + 1, "child exited %s after call %d: %s" % (rc, last, err[-1500:])))
    elif err and ("ERROR: AddressSanitizer" in err or "runtime error:" in err or "ThreadSanitizer" in err):
        counts["crash"] += 1
        findings.append(("crash", last + 1, "sanitizer report: %s" % err[-1500:]))
    return counts, findings


def _signature(f):
    """What makes two findings the same: the kind and, for exceptions, the type and the deepest
    d3d9emu source line it came from."""
    kind, _, msg = f
    if kind != "other":
        return kind, ""
    import re
    where = re.findall(r'd3d9emu/([\w/]+\.py)", line (\d+)', msg)
    return kind, msg.split(":")[0] + (" at %s:%s" % where[-1] if where else msg.split(" | ")[0][:60])


def shrink(desc, finding, timeout, env=None, budget=60):
    """The fewest calls (in order) of the batch that still give the same failure."""
    kind, k, _ = finding
    calls = desc["calls"][:k + 1]
    want = _signature(finding)

    def fails(cs):
        d = dict(desc, calls=cs)
        _, fs = run_batch(d, timeout, env)
        return any(_signature(f) == want for f in fs)

    n = 2
    tries = 0
    while len(calls) >= 2 and tries < budget:
        chunk = max(1, len(calls) // n)
        reduced = False
        for i in range(0, len(calls), chunk):
            cand = calls[:i] + calls[i + chunk:]
            if not cand:
                continue
            tries += 1
            if fails(cand):
                calls, n, reduced = cand, max(n - 1, 2), True
                break
            if tries >= budget:
                break
        if not reduced:
            if chunk == 1:
                break
            n = min(len(calls), n * 2)
    return dict(desc, calls=calls)


def reproducer(desc):
    """The shrunk batch as a Python script (the argument descriptions materialised by this tool)."""
    return ("# d3d9emu fuzzer reproducer: python tools/fuzz.py --replay this.json\n" +
            json.dumps(desc, indent=1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--batch", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds one call may take")
    ap.add_argument("--out", default="fuzz_findings", help="folder for the shrunk findings")
    ap.add_argument("--no-shrink", action="store_true")
    ap.add_argument("--max-findings", type=int, default=10, help="findings shrunk and written")
    ap.add_argument("--replay")
    ap.add_argument("--stats", help="write the results of each method and function (JSON) to this file")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child_main()
        return 0
    if args.replay:
        with open(args.replay) as f:
            text = f.read()
        desc = json.loads(text[text.index("{"):])
        counts, findings = run_batch(desc, args.timeout)
        print(json.dumps({"counts": counts, "findings": findings}))
        return 1 if findings else 0
    global STATS
    if args.stats:
        STATS = {}
    t0 = time.time()
    total = {}
    all_findings = []
    batches = [(args.seed * 1000003 + b, min(args.batch, args.calls - b * args.batch))
               for b in range((args.calls + args.batch - 1) // args.batch)]
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max(1, args.jobs)) as ex:
        descs = [make_batch(s, n) for s, n in batches]
        for desc, (counts, findings) in zip(descs, ex.map(lambda d: run_batch(d, args.timeout), descs)):
            for key, v in counts.items():
                total[key] = total.get(key, 0) + v
            seen = set()
            for f in findings:
                sig = _signature(f)
                if sig in seen:
                    continue
                seen.add(sig)
                all_findings.append((desc, f))
    order = {"crash": 0, "hang": 1, "frame": 2, "other": 3}
    all_findings.sort(key=lambda df: order[df[1][0]])
    unique, seen = [], set()
    for desc, f in all_findings:
        if _signature(f) not in seen:
            seen.add(_signature(f))
            unique.append((desc, f))
    shrunk = []
    for desc, f in unique[:args.max_findings]:
        small = desc if args.no_shrink else shrink(desc, f, args.timeout)
        os.makedirs(args.out, exist_ok=True)
        path = os.path.join(args.out, "finding_%d_%d.json" % (desc["seed"], f[1]))
        with open(path, "w") as fh:
            fh.write(reproducer(small))
        shrunk.append({"kind": f[0], "where": _signature(f)[1], "message": f[2][:900], "calls": len(small["calls"]),
                       "file": path})
    calls = sum(v for k, v in total.items() if k in ("ok", "d3derror", "typeerror", "other", "skip"))
    if STATS is not None:
        with open(args.stats, "w") as fh:
            json.dump(dict(sorted(STATS.items())), fh, indent=0)
    print(json.dumps({"calls": calls, "batches": len(batches), "seconds": round(time.time() - t0, 1),
                      "counts": total, "findings": shrunk}))
    return 1 if all_findings else 0


if __name__ == "__main__":
    sys.exit(main())
