"""ID3DXConstantTable against D3DX's behaviour on Windows.

The tables below rebuild the constant tables of Wine's dlls/d3dx9_36/tests/shader.c (ctab_basic,
ctab_matrices, ctab_matrices2, ctab_arrays, ctab_with_default_values, ctab_samplers and the
struct/array table of test_get_shader_constant_variables) field by field with d3d9emu's CTAB
writer, wrap each in a vs_3_0 program, read it back with D3DXGetShaderConstantTable, and check
the descriptions and the registers each setter writes against the values those tests expect on
Windows (test_constant_tables, test_setting_basic_table, test_setting_matrices_table,
test_setting_arrays_table, test_SetDefaults, test_SetValue, test_get_sampler_index,
test_get_shader_constant_variables)."""
import struct

import numpy as np
import pytest

from d3d9emu import D3DError, D3DXGetShaderConstantTable, D3DXMATRIX, D3DXVECTOR4
from d3d9emu._ffi import lib as L
from d3d9emu.hlsl import ctab as CT
from d3d9emu.hlsl.codegen import build_program, tokens_of
from d3d9emu.shader.model import Version

F4, I4, B, S = L.D3DXRS_FLOAT4, L.D3DXRS_INT4, L.D3DXRS_BOOL, L.D3DXRS_SAMPLER
SC, VEC, MR, MC, ST, OBJ = (L.D3DXPC_SCALAR, L.D3DXPC_VECTOR, L.D3DXPC_MATRIX_ROWS, L.D3DXPC_MATRIX_COLUMNS,
                            L.D3DXPC_STRUCT, L.D3DXPC_OBJECT)
FL, IN, BO, VOID = L.D3DXPT_FLOAT, L.D3DXPT_INT, L.D3DXPT_BOOL, L.D3DXPT_VOID


def td(cls, typ, rows, cols, elements=1, members=()):
    return CT.TypeDesc(cls, typ, rows, cols, elements, members)


def const(name, regset, index, count, t, default=None):
    return CT.ConstantInfo(name, regset, index, count, t, default)


def table_of(constants, version=Version("vs", 3, 0)):
    blob = CT.write(constants, version.token, "vs_3_0")
    tokens = tokens_of(build_program(version, (), (), (), blob))
    return D3DXGetShaderConstantTable(struct.pack("<%dI" % len(tokens), *tokens))


class Dev:
    """A device's constant register files (float, int, bool), as SetVertexShaderConstant* write them."""

    def __init__(self, fill=0.0):
        self.f = np.full((256, 4), fill, np.float32)
        self.i = np.zeros((16, 4), np.int32)
        self.b = np.zeros(16, np.int32)
        self.calls = 0

    def SetVertexShaderConstantF(self, start, data, count):
        self.f[start:start + count] = np.asarray(data, np.float32).reshape(count, 4)
        self.calls += 1

    def SetVertexShaderConstantI(self, start, data, count):
        self.i[start:start + count] = np.asarray(data, np.int32).reshape(count, 4)

    def SetVertexShaderConstantB(self, start, data, count):
        self.b[start:start + count] = np.asarray(data, np.int32)[:count]


BASIC = [const("f", F4, 6, 1, td(SC, FL, 1, 1)), const("f4", F4, 7, 1, td(VEC, FL, 1, 4)),
         const("i", F4, 4, 1, td(SC, IN, 1, 1)), const("i4", F4, 5, 1, td(VEC, IN, 1, 4)),
         const("mvp", F4, 0, 4, td(MC, FL, 4, 4))]
MATRICES = [const("fmatrix3x1", F4, 7, 1, td(MC, FL, 3, 1)), const("fmatrix4x4", F4, 0, 4, td(MC, FL, 4, 4)),
            const("imatrix2x3", F4, 4, 3, td(MR, IN, 2, 3))]
MATRICES2 = [const("c2x3", F4, 7, 3, td(MC, FL, 2, 3)), const("c3x2", F4, 13, 2, td(MC, FL, 3, 2)),
             const("c3x3", F4, 10, 3, td(MC, FL, 3, 3)), const("r2x3", F4, 15, 2, td(MR, FL, 2, 3)),
             const("r3x2", F4, 4, 3, td(MR, FL, 3, 2)), const("r4x4", F4, 0, 4, td(MR, FL, 4, 4))]
ARRAYS = [const("barray", F4, 14, 2, td(SC, BO, 1, 1, 2)), const("bvecarray", F4, 16, 2, td(VEC, BO, 1, 3, 3)),
          const("farray", F4, 8, 4, td(SC, FL, 1, 1, 4)), const("fmtxarray", F4, 0, 8, td(MR, FL, 4, 4, 2)),
          const("fvecarray", F4, 12, 2, td(VEC, FL, 1, 4, 2)), const("ivecarray", F4, 18, 1, td(VEC, IN, 1, 4))]
MAT4_DEFAULT = [1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15, 4, 8, 12, 16]
MAT3_DEFAULT = [11, 55, 99, 1313, 22, 66, 1010, 1414, 33, 77, 1111, 1515, 44, 88, 1212, 1616]
ARR_DEFAULT = [100, 0, 0, 0, 200, 0, 0, 0, 300, 0, 0, 0]
DEFAULTS = [const("arr", F4, 8, 3, td(SC, FL, 1, 1, 3), np.float32(ARR_DEFAULT).tobytes()),
            const("flt", F4, 12, 1, td(SC, FL, 1, 1), np.float32([9.99, 0, 0, 0]).tobytes()),
            const("mat3", F4, 4, 4, td(MC, FL, 4, 4), np.float32(MAT3_DEFAULT).tobytes()),
            const("mat4", F4, 0, 4, td(MC, FL, 4, 4), np.float32(MAT4_DEFAULT).tobytes()),
            const("vec4", F4, 11, 1, td(VEC, FL, 1, 4), np.float32([10, 20, 30, 40]).tobytes())]
SAMPLERS = [const("notsampler", F4, 2, 1, td(VEC, FL, 1, 4)),
            const("sampler1", S, 0, 1, td(OBJ, L.D3DXPT_SAMPLER2D, 1, 1)),
            const("sampler2", S, 3, 1, td(OBJ, L.D3DXPT_SAMPLER3D, 1, 1))]


def desc_tuple(d):
    return (d.Name, d.RegisterSet, d.RegisterIndex, d.RegisterCount, d.Class, d.Type, d.Rows, d.Columns,
            d.Elements, d.StructMembers, d.Bytes)


# test_constant_tables: the expected descriptions on Windows
EXPECTED_DESCS = [
    (BASIC, [("mvp", F4, 0, 4, MC, FL, 4, 4, 1, 0, 64), ("i", F4, 4, 1, SC, IN, 1, 1, 1, 0, 4),
             ("i4", F4, 5, 1, VEC, IN, 1, 4, 1, 0, 16), ("f", F4, 6, 1, SC, FL, 1, 1, 1, 0, 4),
             ("f4", F4, 7, 1, VEC, FL, 1, 4, 1, 0, 16)]),
    (MATRICES, [("fmatrix4x4", F4, 0, 4, MC, FL, 4, 4, 1, 0, 64), ("imatrix2x3", F4, 4, 3, MR, IN, 2, 3, 1, 0, 24),
                ("fmatrix3x1", F4, 7, 1, MC, FL, 3, 1, 1, 0, 12)]),
    (MATRICES2, [("c2x3", F4, 7, 3, MC, FL, 2, 3, 1, 0, 24), ("c3x2", F4, 13, 2, MC, FL, 3, 2, 1, 0, 24),
                 ("c3x3", F4, 10, 3, MC, FL, 3, 3, 1, 0, 36), ("r2x3", F4, 15, 2, MR, FL, 2, 3, 1, 0, 24),
                 ("r3x2", F4, 4, 3, MR, FL, 3, 2, 1, 0, 24), ("r4x4", F4, 0, 4, MR, FL, 4, 4, 1, 0, 64)]),
    (ARRAYS, [("fmtxarray", F4, 0, 8, MR, FL, 4, 4, 2, 0, 128), ("farray", F4, 8, 4, SC, FL, 1, 1, 4, 0, 16),
              ("fvecarray", F4, 12, 2, VEC, FL, 1, 4, 2, 0, 32), ("barray", F4, 14, 2, SC, BO, 1, 1, 2, 0, 8),
              ("bvecarray", F4, 16, 2, VEC, BO, 1, 3, 3, 0, 36), ("ivecarray", F4, 18, 1, VEC, IN, 1, 4, 1, 0, 16)]),
    (SAMPLERS, [("sampler1", S, 0, 1, OBJ, L.D3DXPT_SAMPLER2D, 1, 1, 1, 0, 4),
                ("sampler2", S, 3, 1, OBJ, L.D3DXPT_SAMPLER3D, 1, 1, 1, 0, 4),
                ("notsampler", F4, 2, 1, VEC, FL, 1, 4, 1, 0, 16)]),
]


@pytest.mark.parametrize("constants, expected", EXPECTED_DESCS, ids=["basic", "matrices", "matrices2", "arrays",
                                                                      "samplers"])
def test_constant_descriptions(constants, expected):
    t = table_of(constants)
    for e in expected:
        (d,) = t.GetConstantDesc(t.GetConstantByName(None, e[0]))
        assert desc_tuple(d) == e
        assert d.DefaultValue is None


def test_default_values_are_described():
    t = table_of(DEFAULTS)
    for name, values in (("mat4", MAT4_DEFAULT), ("mat3", MAT3_DEFAULT), ("arr", ARR_DEFAULT),
                         ("vec4", [10, 20, 30, 40]), ("flt", [9.99, 0, 0, 0])):
        d = t.GetConstantDesc(name)[0]
        assert np.frombuffer(d.DefaultValue, np.float32)[:len(values)].tolist() == \
            np.float32(values).tolist()


M = D3DXMATRIX(0.514, 0.626, 0.804, 0.786, 0.238, 0.956, 0.374, 0.483,
               0.109, 0.586, 0.900, 0.255, 0.898, 0.411, 0.932, 0.275)
MF = np.frombuffer(bytes(M), np.float32).reshape(4, 4)         # MF[i, j] = _(i+1)(j+1)
F4V = D3DXVECTOR4(0.350, 0.526, 0.925, 0.021)
F4F = np.float32([0.350, 0.526, 0.925, 0.021])


def test_setting_basic_table():
    t, dev = table_of(BASIC), Dev()
    t.SetMatrix(dev, "mvp", M)
    t.SetInt(dev, "i", 322)
    t.SetInt(dev, "i", 321)                    # overwrites
    t.SetFloat(dev, "f", 0.12543)
    t.SetVector(dev, "f4", F4V)
    assert (dev.f[0:4] == MF.T).all()          # column-major: register j is column j
    assert dev.f[4].tolist() == [321, 0, 0, 0]
    assert dev.f[6].tolist() == np.float32([0.12543, 0, 0, 0]).tolist()
    assert (dev.f[7] == F4F).all()
    # a setter of one shape into a constant of another
    t.SetVector(dev, "f", F4V)
    assert dev.f[6].tolist() == [F4F[0], 0, 0, 0]
    dev.f[6] = 0
    t.SetMatrix(dev, "f", M)
    assert dev.f[6].tolist() == [MF[0, 0], 0, 0, 0]
    dev.f[0:8] = 0
    t.SetVector(dev, "mvp", F4V)               # SetVector leaves a matrix alone
    t.SetFloat(dev, "mvp", 0.5)                # SetFloat leaves a matrix alone
    t.SetFloat(dev, "f4", 0.5)                 # ... and a vector
    assert not dev.f[0:4].any() and not dev.f[7].any()
    t.SetMatrixTranspose(dev, "f", M)
    assert dev.f[6].tolist() == [MF[0, 0], 0, 0, 0]
    t.SetMatrixTranspose(dev, "f4", M)
    assert (dev.f[7] == MF[:, 0]).all()        # _11 _21 _31 _41
    dev.f[6] = 0
    t.SetMatrixPointerArray(dev, "f", [M], 1)
    assert dev.f[6].tolist() == [MF[0, 0], 0, 0, 0]
    t.SetMatrixPointerArray(dev, "f4", [M], 1)
    assert (dev.f[7] == MF[0]).all()           # _11 _12 _13 _14
    dev.f[6] = 0
    t.SetMatrixTransposePointerArray(dev, "f", [M], 1)
    assert dev.f[6].tolist() == [MF[0, 0], 0, 0, 0]
    t.SetMatrixTransposePointerArray(dev, "f4", [M], 1)
    assert (dev.f[7] == MF[:, 0]).all()


FM = D3DXMATRIX(2.001, 1.502, 9.003, 1.004, 5.005, 3.006, 3.007, 6.008,
                9.009, 5.010, 7.011, 1.012, 5.013, 5.014, 5.015, 9.016)
FMF = np.frombuffer(bytes(FM), np.float32).reshape(4, 4)


def test_setting_matrices_table():
    t, dev = table_of(MATRICES), Dev()
    t.SetMatrix(dev, "imatrix2x3", FM)
    t.SetMatrix(dev, "fmatrix3x1", FM)
    trunc = np.trunc(FMF)                       # an int constant holds the values truncated
    assert dev.f[4].tolist() == [trunc[0, 0], trunc[0, 1], trunc[0, 2], 0]
    assert dev.f[5].tolist() == [trunc[1, 0], trunc[1, 1], trunc[1, 2], 0]
    assert dev.f[7].tolist() == [FMF[0, 0], FMF[1, 0], FMF[2, 0], 0]

    t, dev = table_of(MATRICES2), Dev()
    for name in ("c2x3", "r2x3", "c3x2", "r3x2", "c3x3", "r4x4"):
        t.SetMatrix(dev, name, FM)
    z = 0.0
    assert dev.f[7:10].tolist() == [[FMF[0, 0], FMF[1, 0], z, z], [FMF[0, 1], FMF[1, 1], z, z],
                                    [FMF[0, 2], FMF[1, 2], z, z]]
    assert (dev.f[0:4] == FMF).all()
    assert dev.f[15:17].tolist() == [[FMF[0, 0], FMF[0, 1], FMF[0, 2], z], [FMF[1, 0], FMF[1, 1], FMF[1, 2], z]]
    assert dev.f[13:15].tolist() == [[FMF[0, 0], FMF[1, 0], FMF[2, 0], z], [FMF[0, 1], FMF[1, 1], FMF[2, 1], z]]
    assert dev.f[4:7].tolist() == [[FMF[0, 0], FMF[0, 1], z, z], [FMF[1, 0], FMF[1, 1], z, z],
                                   [FMF[2, 0], FMF[2, 1], z, z]]
    assert dev.f[10:13].tolist() == [[FMF[0, 0], FMF[1, 0], FMF[2, 0], z], [FMF[0, 1], FMF[1, 1], FMF[2, 1], z],
                                     [FMF[0, 2], FMF[1, 2], FMF[2, 2], z]]
    for setter in ("SetMatrixTranspose", "SetMatrixTransposePointerArray"):
        dev = Dev()
        args = (FM,) if setter == "SetMatrixTranspose" else ([FM], 1)
        getattr(t, setter)(dev, "c2x3", *args)
        getattr(t, setter)(dev, "r2x3", *args)
        assert dev.f[7:10].tolist() == [[FMF[0, 0], FMF[0, 1], z, z], [FMF[1, 0], FMF[1, 1], z, z],
                                        [FMF[2, 0], FMF[2, 1], z, z]]
        assert dev.f[15:17].tolist() == [[FMF[0, 0], FMF[1, 0], FMF[2, 0], z], [FMF[0, 1], FMF[1, 1], FMF[2, 1], z]]
    dev = Dev()
    t.SetMatrixPointerArray(dev, "c2x3", [FM], 1)
    t.SetMatrixPointerArray(dev, "r2x3", [FM], 1)
    assert dev.f[7:10].tolist() == [[FMF[0, 0], FMF[1, 0], z, z], [FMF[0, 1], FMF[1, 1], z, z],
                                    [FMF[0, 2], FMF[1, 2], z, z]]
    assert dev.f[15:17].tolist() == [[FMF[0, 0], FMF[0, 1], FMF[0, 2], z], [FMF[1, 0], FMF[1, 1], FMF[1, 2], z]]


def test_setting_arrays_table():
    farray = np.float32([0.005, 0.745, 0.973, 0.264, 0.010, 0.020, 0.030, 0.040])
    mtx = [D3DXMATRIX(*[0.001 * (k + 1) for k in range(16)]), D3DXMATRIX(*[0.01 * (k + 1) for k in range(16)])]
    fvec = [D3DXVECTOR4(0.745, 0.997, 0.353, 0.237), D3DXVECTOR4(0.060, 0.455, 0.333, 0.983)]
    t, dev = table_of(ARRAYS), Dev()
    t.SetFloatArray(dev, "farray", farray, 8)          # never past the constant's 4 elements
    assert dev.f[8:12, 0].tolist() == farray[:4].tolist() and not dev.f[12:16].any()
    t.SetMatrix(dev, "ivecarray", mtx[0])             # all below 1: truncated to 0 in an int vector
    assert not dev.f[18].any()
    t.SetIntArray(dev, "farray", [1, 2, 3, 4], 4)
    assert dev.f[8:12, 0].tolist() == [1, 2, 3, 4]
    t.SetFloatArray(dev, "farray", farray, 4)
    t.SetVectorArray(dev, "fvecarray", fvec, 2)
    t.SetMatrixArray(dev, "fmtxarray", mtx, 2)
    t.SetBoolArray(dev, "barray", [0, 100, 1, 1], 2)
    assert dev.f[8:12, 0].tolist() == farray[:4].tolist()
    assert dev.f[12].tolist() == np.float32([0.745, 0.997, 0.353, 0.237]).tolist()
    assert dev.f[13].tolist() == np.float32([0.060, 0.455, 0.333, 0.983]).tolist()
    assert dev.f[14].tolist() == [0, 0, 0, 0] and dev.f[15].tolist() == [1, 0, 0, 0]
    assert dev.f[0].tolist() == np.float32([0.001, 0.002, 0.003, 0.004]).tolist()     # row-major
    assert dev.f[4].tolist() == np.float32([0.01, 0.02, 0.03, 0.04]).tolist()


def test_set_defaults():
    t, dev = table_of(BASIC), Dev()
    t.SetVector(dev, "f4", D3DXVECTOR4(0.2, 0.4, 0.8, 1.2))
    t.SetMatrix(dev, "mvp", M)
    t.SetDefaults(dev)                         # constants without defaults keep their values
    assert (dev.f[0:4] == MF.T).all() and dev.f[7].tolist() == np.float32([0.2, 0.4, 0.8, 1.2]).tolist()
    t, dev = table_of(DEFAULTS), Dev()
    t.SetDefaults(dev)
    assert dev.f[0:4].ravel().tolist() == MAT4_DEFAULT
    assert dev.f[4:8].ravel().tolist() == MAT3_DEFAULT
    assert dev.f[8:11].ravel().tolist() == ARR_DEFAULT
    assert dev.f[11].tolist() == [10, 20, 30, 40]
    assert dev.f[12].tolist() == np.float32([9.99, 0, 0, 0]).tolist()


def test_set_value():
    f4 = np.float32([0.2, 0.4, 0.8, 1.2])
    t, dev = table_of(BASIC), Dev(5.5)
    t.SetValue(dev, "f4", f4, 0)               # 0 bytes: nothing
    assert dev.f[7].tolist() == [5.5] * 4
    t.SetValue(dev, "f4", f4, 16)
    assert (dev.f[7] == f4).all()
    t.SetValue(dev, "mvp", M, 32)              # fewer bytes than the matrix: nothing
    assert (dev.f[0:4] == 5.5).all()
    t.SetValue(dev, "mvp", M, 64)
    assert (dev.f[0:4] == MF.T).all()
    t, dev = table_of(DEFAULTS), Dev()
    arr = np.float32([0.33, 0.55, 0.96, 1.00] + [1.0] * 8)
    t.SetValue(dev, "arr", arr, arr.nbytes)
    assert dev.f[8:11].tolist() == [[arr[0], 0, 0, 0], [arr[1], 0, 0, 0], [arr[2], 0, 0, 0]]
    t, dev = table_of(MATRICES), Dev()
    t.SetValue(dev, "fmatrix3x1", np.float32([1.1, 2.2, 3.3, 4.4]), 16)
    t.SetValue(dev, "imatrix2x3", np.int32([1, 2, 3, 4, 5, 6]), 24)
    assert dev.f[4:6].tolist() == [[1, 2, 3, 0], [4, 5, 6, 0]]
    assert dev.f[7].tolist() == np.float32([1.1, 2.2, 3.3, 0]).tolist()
    t, dev = table_of(ARRAYS), Dev(5.5)
    t.SetValue(dev, "barray", np.int32([1, 0]), 8)
    fv = np.float32([9.1, 9.2, 9.3, 9.4, 9.5, 9.6, 9.7, 9.8])
    t.SetValue(dev, "fvecarray", fv, 32)
    t.SetValue(dev, "farray", np.float32([2.2, 3.3]), 8)      # 2 of the 4 elements
    assert dev.f[8:10].tolist() == np.float32([[2.2, 0, 0, 0], [3.3, 0, 0, 0]]).tolist()
    assert (dev.f[10:12] == 5.5).all()
    assert (dev.f[12:14].ravel() == fv).all()
    assert dev.f[14:16].tolist() == [[1, 0, 0, 0], [0, 0, 0, 0]]


def test_sampler_index():
    t = table_of(SAMPLERS)
    assert t.GetSamplerIndex("sampler1") == 0
    assert t.GetSamplerIndex("sampler2") == 3
    assert t.GetSamplerIndex("nonexistent") == 0xFFFFFFFF
    assert t.GetSamplerIndex("notsampler") == 0xFFFFFFFF


def nested_table():
    """test_get_shader_constant_variables' constants (struct arrays, matrix arrays cut short)."""
    p_t = td(ST, VOID, 1, 10, 2, [("i1", td(SC, IN, 1, 1)), ("i2", td(SC, IN, 1, 1)),
                                  ("f_2", td(VEC, FL, 1, 2)), ("r", td(MR, FL, 3, 1, 2))])
    s_members = [("f", td(SC, FL, 1, 1)), ("i", td(SC, IN, 1, 1))]
    p_default = np.arange(18 * 4, dtype=np.float32).tobytes()
    return table_of([
        const("f", F4, 45, 1, td(SC, FL, 1, 1)), const("f23", F4, 29, 4, td(MC, FL, 2, 3, 2)),
        const("f32", F4, 33, 4, td(MC, FL, 3, 2, 2)), const("f_2", F4, 37, 2, td(SC, FL, 1, 1, 2)),
        const("i", F4, 47, 1, td(SC, IN, 1, 1)), const("p", F4, 0, 18, p_t, p_default),
        const("r13", F4, 43, 2, td(MR, FL, 1, 3, 2)), const("r31", F4, 18, 6, td(MR, FL, 3, 1, 2)),
        const("s", F4, 46, 1, td(ST, VOID, 1, 2, 1, s_members)),
        const("s_2", F4, 39, 2, td(ST, VOID, 1, 2, 2, s_members)),
        const("s_3", F4, 24, 5, td(ST, VOID, 1, 2, 3, s_members)), const("v", F4, 41, 2, td(VEC, FL, 1, 3, 2))])


# (full name, Name, RegisterIndex, RegisterCount, Class, Type, Rows, Columns, Elements, StructMembers, Bytes)
NESTED = [
    ("f", "f", 45, 1, SC, FL, 1, 1, 1, 0, 4), ("f23", "f23", 29, 4, MC, FL, 2, 3, 2, 0, 48),
    ("f23[0]", "f23", 29, 3, MC, FL, 2, 3, 1, 0, 24), ("f23[1]", "f23", 32, 1, MC, FL, 2, 3, 1, 0, 24),
    ("f32[0]", "f32", 33, 2, MC, FL, 3, 2, 1, 0, 24), ("f32[1]", "f32", 35, 2, MC, FL, 3, 2, 1, 0, 24),
    ("f_2[1]", "f_2", 38, 1, SC, FL, 1, 1, 1, 0, 4), ("i[0]", "i", 47, 1, SC, IN, 1, 1, 1, 0, 4),
    ("p", "p", 0, 18, ST, VOID, 1, 10, 2, 4, 80), ("p[0]", "p", 0, 9, ST, VOID, 1, 10, 1, 4, 40),
    ("p[0].i2", "i2", 1, 1, SC, IN, 1, 1, 1, 0, 4), ("p[0].f_2", "f_2", 2, 1, VEC, FL, 1, 2, 1, 0, 8),
    ("p[0].r", "r", 3, 6, MR, FL, 3, 1, 2, 0, 24), ("p[0].r[1]", "r", 6, 3, MR, FL, 3, 1, 1, 0, 12),
    ("p[1]", "p", 9, 9, ST, VOID, 1, 10, 1, 4, 40), ("p[1].r[1]", "r", 15, 3, MR, FL, 3, 1, 1, 0, 12),
    ("r13[1]", "r13", 44, 1, MR, FL, 1, 3, 1, 0, 12), ("r31[1]", "r31", 21, 3, MR, FL, 3, 1, 1, 0, 12),
    ("s", "s", 46, 1, ST, VOID, 1, 2, 1, 2, 8), ("s.i", "i", 47, 0, SC, IN, 1, 1, 1, 0, 4),
    ("s_2[0].i", "i", 40, 1, SC, IN, 1, 1, 1, 0, 4), ("s_2[1]", "s_2", 41, 0, ST, VOID, 1, 2, 1, 2, 8),
    ("s_2[1].i", "i", 41, 0, SC, IN, 1, 1, 1, 0, 4), ("s_3", "s_3", 24, 5, ST, VOID, 1, 2, 3, 2, 24),
    ("s_3[2]", "s_3", 28, 1, ST, VOID, 1, 2, 1, 2, 8), ("s_3[2].i", "i", 29, 0, SC, IN, 1, 1, 1, 0, 4),
    ("v[1]", "v", 42, 1, VEC, FL, 1, 3, 1, 0, 12),
]


def test_nested_constants_and_their_names():
    t = nested_table()
    for full, *expected in NESTED:
        h = t.GetConstantByName(None, full)
        assert h is not None, full
        d = t.GetConstantDesc(h)[0]
        assert desc_tuple(d) == (expected[0], F4) + tuple(expected[1:]), full
    # a default value follows its register: p[1].i1 starts at p's register 9
    assert t.GetConstantDesc("p[1].i1")[0].DefaultValue[:16] == np.arange(36, 40, dtype=np.float32).tobytes()
    # handle identity and D3DX's name rules
    assert t.GetConstantElement(None, 0) is None
    i = t.GetConstantByName(None, "i")
    assert t.GetConstantByName(None, "i[0]") is i and t.GetConstantElement("i", 0) is i
    f = t.GetConstantByName(None, "f")
    assert t.GetConstant(None, 0) is f
    assert t.GetConstant("invalid", 0) is None and t.GetConstant("f", 0) is None
    assert t.GetConstantByName(None, "f[0]") is f and t.GetConstantByName(None, "f[0][0]") is f
    assert t.GetConstantByName(None, "f[1]") is None and t.GetConstantByName(None, "f.") is None
    assert t.GetConstantElement("f", 0) is f and t.GetConstantElement("f", 1) is None
    f20 = t.GetConstantByName(None, "f_2[0]")
    assert f20 is not None and t.GetConstantByName(None, "f_2") is not f20
    assert t.GetConstantElement("f_2", 0) is f20
    assert t.GetConstantElement("f_2", 1) is t.GetConstantByName(None, "f_2[1]")
    s20f = t.GetConstantByName(None, "s_2[0].f")
    assert t.GetConstant("s_2[0]", 0) is s20f
    assert t.GetConstantByName("s_2[0]", "f") is s20f
    assert t.GetConstantByName("s_2[0]", "invalid") is None
    s20 = t.GetConstantByName(None, "s_2[0]")
    assert t.GetConstantElement("s_2[0]", 0) is s20


def test_bad_calls_raise():
    t, dev = table_of(BASIC), Dev()
    with pytest.raises(D3DError) as e:
        t.SetFloat(dev, "nothing", 1.0)
    assert e.value.hr == L.D3DERR_INVALIDCALL
    with pytest.raises(D3DError):
        t.GetConstantDesc("nothing")
    with pytest.raises(D3DError):
        t.SetFloat(None, "f", 1.0)
    with pytest.raises(D3DError) as e:
        D3DXGetShaderConstantTable(struct.pack("<2I", 0xFFFE0300, 0x0000FFFF))
    assert e.value.hr == L.D3DXERR_INVALIDDATA


def test_int_and_bool_registers():
    """Int registers default to (0, 0, 1, 0) and bools are one register per component (D3DX set();
    the loop counter of `rep i#` reads .x)."""
    t, dev = table_of([const("n", I4, 2, 1, td(SC, IN, 1, 1)), const("bb", B, 3, 2, td(VEC, BO, 1, 2)),
                       const("iv", I4, 5, 1, td(VEC, IN, 1, 3))]), Dev()
    t.SetInt(dev, "n", 7)
    assert dev.i[2].tolist() == [7, 0, 1, 0]
    t.SetFloat(dev, "n", 2.9)                  # truncated
    assert dev.i[2].tolist() == [2, 0, 1, 0]
    t.SetBoolArray(dev, "bb", [5, 0], 2)
    assert dev.b[3:5].tolist() == [1, 0]
    t.SetVector(dev, "iv", D3DXVECTOR4(1.5, -2.5, 3.0, 9.0))
    assert dev.i[5].tolist() == [1, -2, 3, 0]
