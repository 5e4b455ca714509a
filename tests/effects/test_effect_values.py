"""ID3DXEffect parameter values against D3DX's rules on Windows.

Wine's dlls/d3dx9_36/tests/effect.c test_effect_parameter_value runs every Get*/Set* on every
shape of float and int parameter (scalars, float1..4, float1x1..float4x4, arrays of two of each)
and checks, on Windows, which calls succeed and what values come back. The effect below
declares the same shapes; `expected_*` below restate those rules (in this file's own words:
which shapes a call accepts, how values convert between float, int and bool, where SetInt and
SetVector pack or unpack a D3DCOLOR) and every call is checked against them, after the
parameter is reset to its initial value."""
import itertools

import numpy as np
import pytest

from d3d9emu import (D3DError, D3DXCreateEffect, D3DXMATRIX, D3DXPC_MATRIX_ROWS, D3DXPC_OBJECT, D3DXPC_SCALAR,
                     D3DXPC_VECTOR, D3DXPT_FLOAT, D3DXPT_INT, D3DXPT_PIXELSHADER, D3DXPT_STRING,
                     D3DXPT_TEXTURE2D, D3DXPT_VERTEXSHADER, D3DXVECTOR4, D3DERR_INVALIDCALL)
from effect_devices import bregs, effect_device, fregs, iregs, tokens

SHAPES = [("", 1, 1, D3DXPC_SCALAR)] + [(str(c), 1, c, D3DXPC_VECTOR) for c in range(1, 5)] + \
    [("%dx%d" % (r, c), r, c, D3DXPC_MATRIX_ROWS) for r in range(1, 5) for c in range(1, 5)]


def params_of(base):
    """[(name, hlsl type, rows, cols, class, elements, initial values)]"""
    out = []
    for k, (suffix, r, c, cls) in enumerate(SHAPES):
        for elements in (0, 2):
            n = r * c * max(1, elements)
            if base == "float":
                vals = [np.float32(k + 1 + 0.01 * (i + 1) + 0.001 * elements) for i in range(n)]
            else:
                vals = [int(10 * k + i - 3 * elements) for i in range(n)]
            name = "%s%s%s" % (base[0], suffix.replace("x", ""), "_2" if elements else "")
            out.append((name, base + suffix, r, c, cls, elements, vals))
    return out


PARAMS = params_of("float") + params_of("int")


def source():
    lines = []
    for name, t, r, c, cls, el, vals in PARAMS:
        init = ", ".join(repr(float(v)) if isinstance(v, np.floating) else str(v) for v in vals)
        lines.append("%s %s%s = {%s};" % (t, name, "[2]" if el else "", init))
    return "\n".join(lines) + "\ntechnique t { pass p { } }\n"


SRC = source()


@pytest.fixture(scope="module")
def effect():
    dev = effect_device()
    fx, _ = D3DXCreateEffect(dev, SRC, len(SRC), None, None, 0, None)
    return fx


def fails(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    assert e.value.hr == D3DERR_INVALIDCALL


# ---- the rules -------------------------------------------------------------------------------
def is_1x1(pr):
    name, t, r, c, cls, el, vals = pr
    return not el and r == 1 and c == 1


def color_target(pr):
    """Float parameters whose Get/SetInt read and write a D3DCOLOR: float3, float4, float3x1, float4x1."""
    name, t, r, c, cls, el, vals = pr
    return not el and t.startswith("float") and ((cls == D3DXPC_VECTOR and c in (3, 4)) or
                                                 (cls == D3DXPC_MATRIX_ROWS and r in (3, 4) and c == 1))


def conv(value, to_float):
    """A value stored into a parameter of float (to_float) or int type: int from float truncates."""
    return np.float32(value) if to_float else int(np.trunc(np.float64(value)))


def pack(vals):
    def ch(x):
        return int(min(max(float(x), 0.0), 1.0) * 255.0)
    v = ch(vals[2]) | ch(vals[1]) << 8 | ch(vals[0]) << 16 | (ch(vals[3]) << 24 if len(vals) > 3 else 0)
    return v - (1 << 32) if v >= 1 << 31 else v


def current(fx, name, pr):
    """The parameter's values as numbers, read through GetValue's raw bytes."""
    raw = fx.GetValue(name, 4 * len(pr[6]))
    return list(np.frombuffer(raw, np.float32 if pr[1].startswith("float") else np.int32))


def reset(fx, pr):
    arr = np.asarray(pr[6], np.float32 if pr[1].startswith("float") else np.int32)
    fx.SetValue(pr[0], arr, arr.nbytes)


# ---- descriptions and getters ----------------------------------------------------------------
@pytest.mark.parametrize("pr", PARAMS, ids=[p[0] for p in PARAMS])
def test_description_and_getters(effect, pr):
    fx = effect
    name, t, r, c, cls, el, vals = pr
    isf = t.startswith("float")
    d = fx.GetParameterDesc(fx.GetParameterByName(None, name))
    assert (d.Name, d.Semantic, d.Class, d.Type, d.Rows, d.Columns, d.Elements, d.Annotations, d.StructMembers,
            d.Flags, d.Bytes) == (name, None, cls, D3DXPT_FLOAT if isf else D3DXPT_INT, r, c, el, 0, 0, 0,
                                  4 * len(vals))
    reset(fx, pr)
    assert current(fx, name, pr) == list(vals)
    fails(fx.GetValue, name, 4 * len(vals) - 1)
    # GetBool / GetInt / GetFloat
    if is_1x1(pr):
        assert fx.GetBool(name) == bool(vals[0])
        assert fx.GetInt(name) == int(np.trunc(vals[0]))
        assert fx.GetFloat(name) == np.float32(vals[0])
    else:
        fails(fx.GetBool, name)
        fails(fx.GetFloat, name)
        if color_target(pr):
            assert fx.GetInt(name) == pack(vals)
        else:
            fails(fx.GetInt, name)
    n = len(vals)
    assert list(fx.GetFloatArray(name, n)) == [np.float32(v) for v in vals]
    assert list(fx.GetIntArray(name, n)) == [int(np.trunc(v)) for v in vals]
    assert list(fx.GetBoolArray(name, n)) == [int(bool(v)) for v in vals]
    # GetVector
    if not el and cls in (D3DXPC_SCALAR, D3DXPC_VECTOR):
        v = list(fx.GetVector(name))
        if not isf and n == 1:
            u = vals[0] & 0xFFFFFFFF
            want = [((u >> 16) & 255) / 255, ((u >> 8) & 255) / 255, (u & 255) / 255, ((u >> 24) & 255) / 255]
            assert np.allclose(v, want)
        else:
            assert v == [np.float32(x) for x in vals] + [0.0] * (4 - n)
    else:
        fails(fx.GetVector, name)
    for count in range(0, el + 2):
        if count == 0:
            assert fx.GetVectorArray(name, 0) == []
        elif count <= el and cls == D3DXPC_VECTOR:
            got = fx.GetVectorArray(name, count)
            for k in range(count):
                assert list(got[k]) == [np.float32(x) for x in vals[k * c:(k + 1) * c]] + [0.0] * (4 - c)
        else:
            fails(fx.GetVectorArray, name, count)
    # GetMatrix / GetMatrixTranspose / GetMatrixArray
    if not el and cls == D3DXPC_MATRIX_ROWS:
        m = np.zeros((4, 4), np.float32)
        m[:r, :c] = np.float32(vals).reshape(r, c)
        assert (np.array(fx.GetMatrix(name).m) == m).all()
        assert (np.array(fx.GetMatrixTranspose(name).m) == m.T).all()
    else:
        fails(fx.GetMatrix, name)
        if not el and cls in (D3DXPC_SCALAR, D3DXPC_VECTOR):
            m = np.zeros((4, 4), np.float32)
            m[0, :c] = np.float32(vals)
            assert (np.array(fx.GetMatrixTranspose(name).m) == m).all()     # a vector comes back as row 1
        else:
            fails(fx.GetMatrixTranspose, name)
    for count in range(0, el + 2):
        if count == 0:
            assert fx.GetMatrixArray(name, 0) == []
        elif count <= el and cls == D3DXPC_MATRIX_ROWS:
            got = fx.GetMatrixArray(name, count)
            for k in range(count):
                m = np.zeros((4, 4), np.float32)
                m[:r, :c] = np.float32(vals[k * r * c:(k + 1) * r * c]).reshape(r, c)
                assert (np.array(got[k].m) == m).all()
        else:
            fails(fx.GetMatrixArray, name, count)


# ---- setters ------------------------------------------------------------------------------------
IN4 = np.float32([-1.33 + 1.12 * k for k in range(4)])
IN16 = np.float32([1.33 + 1.12 * k for k in range(48)])


@pytest.mark.parametrize("pr", PARAMS, ids=[p[0] for p in PARAMS])
def test_setters(effect, pr):
    fx = effect
    name, t, r, c, cls, el, vals = pr
    isf = t.startswith("float")
    n = len(vals)
    base = list(vals)

    def after(fn, *args, expect=None):
        """Run a setter from the initial value; expect: the values after it, or None for
        INVALIDCALL and no change."""
        reset(fx, pr)
        if expect is None:
            fails(fn, *args)
            assert current(fx, name, pr) == base
        else:
            fn(*args)
            got = current(fx, name, pr)
            assert got == [conv(x, isf) for x in expect], (fn.__name__, got, expect)

    # SetBool(5): TRUE
    after(fx.SetBool, name, 5, expect=[1] + base[1:] if is_1x1(pr) else None)
    # SetBoolArray of 1, 2, 3...: bool targets 0/1, int and float targets keep the numbers
    after(fx.SetBoolArray, name, list(range(1, n + 1)), n, expect=list(range(1, n + 1)))
    # SetInt(0x1fbf02ff)
    iv = 0x1FBF02FF
    if is_1x1(pr):
        after(fx.SetInt, name, iv, expect=[iv] + base[1:])
    elif color_target(pr):
        comps = [((iv >> 16) & 255) / 255, ((iv >> 8) & 255) / 255, (iv & 255) / 255, ((iv >> 24) & 255) / 255]
        after(fx.SetInt, name, iv, expect=[np.float32(x) for x in comps[:n]] + base[4:])
    else:
        after(fx.SetInt, name, iv)
    ints = [123456 + 23 * k for k in range(n)]
    after(fx.SetIntArray, name, ints, n, expect=ints)
    after(fx.SetFloat, name, 1.33, expect=[np.float32(1.33)] + base[1:] if is_1x1(pr) else None)
    after(fx.SetFloatArray, name, IN16[:n], n, expect=list(IN16[:n]))
    # SetVector: scalars and vectors; an int scalar takes a packed D3DCOLOR
    if not el and cls in (D3DXPC_SCALAR, D3DXPC_VECTOR):
        if not isf and n == 1:
            after(fx.SetVector, name, D3DXVECTOR4(*IN4), expect=[pack(IN4)])
        else:
            after(fx.SetVector, name, D3DXVECTOR4(*IN4), expect=list(IN4[:c]))
    else:
        after(fx.SetVector, name, D3DXVECTOR4(*IN4))
    for count in range(0, el + 1):
        vecs = [D3DXVECTOR4(*IN16[4 * k:4 * k + 4]) for k in range(count)]
        if el and cls == D3DXPC_VECTOR:
            want = list(base)
            for k in range(count):
                want[k * c:(k + 1) * c] = list(IN16[4 * k:4 * k + c])
            after(fx.SetVectorArray, name, vecs, count, expect=want)
        else:
            after(fx.SetVectorArray, name, vecs, count)
    m16 = IN16[:16].reshape(4, 4)
    if not el and cls == D3DXPC_MATRIX_ROWS:
        after(fx.SetMatrix, name, D3DXMATRIX(*m16.ravel()), expect=list(m16[:r, :c].ravel()))
        after(fx.SetMatrixTranspose, name, D3DXMATRIX(*m16.ravel()), expect=list(m16.T[:r, :c].ravel()))
    else:
        after(fx.SetMatrix, name, D3DXMATRIX(*m16.ravel()))
        after(fx.SetMatrixTranspose, name, D3DXMATRIX(*m16.ravel()))
    for count in range(0, el + 1):
        mats = [D3DXMATRIX(*IN16[16 * k:16 * k + 16]) for k in range(count)]
        if cls == D3DXPC_MATRIX_ROWS:
            want = list(base)
            for k in range(count):
                mk = IN16[16 * k:16 * k + 16].reshape(4, 4)
                want[k * r * c:(k + 1) * r * c] = list(mk[:r, :c].ravel())
            after(fx.SetMatrixArray, name, mats, count, expect=want)
            after(fx.SetMatrixPointerArray, name, mats, count, expect=want)
        else:
            after(fx.SetMatrixArray, name, mats, count)
            after(fx.SetMatrixPointerArray, name, mats, count)
    # SetValue needs the whole parameter
    arr = np.asarray(base, np.float32 if isf else np.int32)
    fails(fx.SetValue, name, arr, arr.nbytes - 1)


def test_null_handles_are_invalid(effect):
    fx = effect
    for call, args in [(fx.SetBool, (True,)), (fx.GetBool, ()), (fx.SetInt, (1,)), (fx.GetInt, ()),
                       (fx.SetFloat, (1.0,)), (fx.GetFloat, ()), (fx.SetVector, (D3DXVECTOR4(),)),
                       (fx.GetVector, ()), (fx.SetMatrix, (D3DXMATRIX(),)), (fx.GetMatrix, ()),
                       (fx.SetValue, (b"\0" * 64, 64)), (fx.GetValue, (64,)), (fx.SetFloatArray, ([1.0], 1)),
                       (fx.SetMatrixArray, ([D3DXMATRIX()], 1)), (fx.SetMatrixPointerArray, ([], 0))]:
        fails(call, None, *args)
    assert fx.GetMatrixPointerArray(None, 0) == []
    fails(fx.GetFloat, "nothing_called_this")


def test_same_value_setters_do_not_mark_changes():
    """Wine test_effect_commitchanges: SetFloat / SetInt with the value already there send nothing
    at CommitChanges; SetValue and SetFloatArray always do."""
    dev = effect_device()
    src = ("float4x4 m; float a = 92; float b[2] = {92, 93};\n"
           "float4 VS(float4 p : POSITION) : POSITION { return mul(p, m) * a + b[0] + b[1]; }\n"
           "technique t { pass p { VertexShader = compile vs_2_0 VS(); } }")
    fx, _ = D3DXCreateEffect(dev, src, len(src), None, None, 0, None)
    fx.Begin(0)
    fx.BeginPass(0)
    for call, args, sends in [(fx.SetFloat, ("a", 92.0), False), (fx.SetFloat, ("a", 93.0), True),
                              (fx.SetInt, ("a", 93), False), (fx.SetFloat, ("b[1]", 93.0), False),
                              (fx.SetValue, ("a", np.float32([93.0]), 4), True),
                              (fx.SetFloatArray, ("b", [92.0], 1), True)]:
        dev.calls.clear()
        call(*args)
        fx.CommitChanges()
        sent = [k for k in dev.calls if k[0] == "SetVertexShaderConstantF"]
        assert bool(sent) == sends, (call.__name__, args)
    fx.EndPass()
    fx.End()


OBJ_SRC = """
string s = "test";
string s_2[2] = {"test1", "test2"};
texture2D tex;
Vertexshader v;
Vertexshader v_2[2];
Pixelshader p;
Pixelshader p_2[2];
technique t { pass p { } }
"""


def test_object_parameters():
    """Wine test_effect_parameter_value (object blob) and test_effect_setvalue_object."""
    dev = effect_device()
    fx, _ = D3DXCreateEffect(dev, OBJ_SRC, len(OBJ_SRC), None, None, 0, None)
    ptr = 8
    for name, typ, el in [("s", D3DXPT_STRING, 0), ("s_2", D3DXPT_STRING, 2), ("tex", D3DXPT_TEXTURE2D, 0),
                          ("v", D3DXPT_VERTEXSHADER, 0), ("v_2", D3DXPT_VERTEXSHADER, 2),
                          ("p", D3DXPT_PIXELSHADER, 0), ("p_2", D3DXPT_PIXELSHADER, 2)]:
        d = fx.GetParameterDesc(name)
        assert (d.Class, d.Type, d.Rows, d.Columns, d.Elements, d.Bytes) == (D3DXPC_OBJECT, typ, 0, 0, el,
                                                                              ptr * max(1, el))
        for call in (fx.GetBool, fx.GetInt, fx.GetFloat, fx.GetVector, fx.GetMatrix):
            fails(call, name)
        fails(fx.GetFloatArray, name, 1)
    assert fx.GetString("s") == "test" and fx.GetValue("s_2", 2 * ptr) == ["test1", "test2"]
    fx.SetString("s", "test_string_1")
    assert fx.GetString("s") == "test_string_1"
    fails(fx.SetValue, "s", "x", ptr - 1)
    fx.SetValue("s", "test_longer_string_2", ptr)
    assert fx.GetValue("s", ptr) == "test_longer_string_2"
    fx.SetValue("s_2", ["a", "b"], 2 * ptr)
    assert fx.GetValue("s_2", 2 * ptr) == ["a", "b"]

    class Tex:
        refs = 1

        def AddRef(self):
            self.refs += 1
            return self.refs

        def Release(self):
            self.refs -= 1
            return self.refs
    tex = Tex()
    fx.SetValue("tex", tex, ptr)
    assert tex.refs == 2 and fx.GetValue("tex", ptr) is tex        # the effect holds a reference
    fx.SetTexture("tex", None)
    assert tex.refs == 1 and fx.GetTexture("tex") is None
    fx.SetTexture("tex", tex)
    t2 = fx.GetTexture("tex")
    assert t2 is tex and tex.refs == 3                                # GetTexture adds a reference
    fails(fx.SetTexture, "s", tex)
    fails(fx.SetString, "tex", "x")
    fx.Release()
    assert tex.refs == 2                                              # released with the effect
