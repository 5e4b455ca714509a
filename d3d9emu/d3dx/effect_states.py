"""The states an effect pass can set: fx names, what each sets on the device, and its values.

The names are the fx_2_0 state names (vkd3d-shader fx.c `fx_2_states`, which lists what fxc
accepts; Wine dlls/d3dx9_36/effect.c `state_table` maps the same list to D3DRS_*, D3DTSS_*,
D3DSAMP_*, transforms, material and light fields), matched case-insensitively; values are the
enum names of each state's table (`FillMode = WireFrame;`), numbers, TRUE/FALSE, parameters
(`ZEnable = gZ;`, `Texture = <gTex>;`) or expressions of parameters.

A state is a `StateDef`: `kind` (what it sets, below), `op` (the D3DRS_* / D3DTSS_* / D3DSAMP_* /
D3DTS_* number or the field name), `values` ({NAME: number} of its named values), `vtype`
("dword", "float": a float whose bits the DWORD state holds, "vector", "matrix", "object").
Kinds: rs (render state), tss (texture stage state, index = stage), samp (sampler state, index
= sampler), texture (index = stage), sampler (`Sampler[i] = (s)`: a sampler_state block),
transform, material, light, lightenable, vs, ps, vsconst/psconst (F, I, B: index = register),
npatch, fvf.
"""
from .._ffi import lib as L


class StateDef:
    __slots__ = ("name", "kind", "op", "values", "vtype", "count")

    def __init__(self, name, kind, op, values=None, vtype="dword", count=1):
        self.name = name
        self.kind = kind
        self.op = op
        self.values = values or {}
        self.vtype = vtype
        self.count = count         # shader constant states: registers set (VertexShaderConstant2 ...)


def _named(prefix, names, **renames):
    """{fx NAME: value of L.<prefix><NAME>} (the numbers come from the C header)."""
    out = {n: getattr(L, prefix + n) for n in names}
    for fx, c in renames.items():
        out[fx] = getattr(L, prefix + c)
    return out


BOOL = {"TRUE": 1, "FALSE": 0}
ZENABLE = dict(BOOL, **_named("D3DZB_", ["USEW"]))
FILLMODE = _named("D3DFILL_", ["POINT", "WIREFRAME", "SOLID"])
SHADEMODE = _named("D3DSHADE_", ["FLAT", "GOURAUD", "PHONG"])
BLEND = _named("D3DBLEND_", ["ZERO", "ONE", "SRCCOLOR", "INVSRCCOLOR", "SRCALPHA", "INVSRCALPHA", "DESTALPHA",
                             "INVDESTALPHA", "DESTCOLOR", "INVDESTCOLOR", "SRCALPHASAT", "BOTHSRCALPHA",
                             "BOTHINVSRCALPHA", "BLENDFACTOR", "INVBLENDFACTOR", "SRCCOLOR2", "INVSRCCOLOR2"])
CULL = _named("D3DCULL_", ["NONE", "CW", "CCW"])
CMP = _named("D3DCMP_", ["NEVER", "LESS", "EQUAL", "LESSEQUAL", "GREATER", "NOTEQUAL", "GREATEREQUAL", "ALWAYS"])
FOG = _named("D3DFOG_", ["NONE", "EXP", "EXP2", "LINEAR"])
# vkd3d's fx_2_states gives the stencil operations the D3DSTENCILCAPS bit values; d3d9emu sets
# the D3DSTENCILOP_* values these names mean for the render states (REPLACE replaces).
STENCILOP = _named("D3DSTENCILOP_", ["KEEP", "ZERO", "REPLACE", "INCRSAT", "DECRSAT", "INVERT", "INCR", "DECR"])
WRAP = dict({"COORD_%d" % i: getattr(L, "D3DWRAPCOORD_%d" % i) for i in range(4)}, **_named("D3DWRAP_", ["U", "V", "W"]))
MCS = dict(_named("D3DMCS_", ["MATERIAL", "COLOR1", "COLOR2"]), COORD1=L.D3DMCS_COLOR1, COORD2=L.D3DMCS_COLOR2)
VBF = _named("D3DVBF_", ["DISABLE", "1WEIGHTS", "2WEIGHTS", "3WEIGHTS", "TWEENING", "0WEIGHTS"])
CLIPPLANE = {"CLIPPLANE%d" % i: getattr(L, "D3DCLIPPLANE%d" % i) for i in range(6)}
PATCHEDGE = _named("D3DPATCHEDGE_", ["DISCRETE", "CONTINUOUS"])
COLORWRITE = _named("D3DCOLORWRITEENABLE_", ["RED", "GREEN", "BLUE", "ALPHA"])
BLENDOP = _named("D3DBLENDOP_", ["ADD", "SUBTRACT", "REVSUBTRACT", "MIN", "MAX"])
DEGREE = _named("D3DDEGREE_", ["LINEAR", "QUADRATIC", "CUBIC", "QUINTIC"])
TOP = _named("D3DTOP_", ["DISABLE", "SELECTARG1", "SELECTARG2", "MODULATE", "MODULATE2X", "MODULATE4X", "ADD",
                         "ADDSIGNED", "ADDSIGNED2X", "SUBTRACT", "ADDSMOOTH", "BLENDDIFFUSEALPHA",
                         "BLENDTEXTUREALPHA", "BLENDFACTORALPHA", "BLENDTEXTUREALPHAPM", "BLENDCURRENTALPHA",
                         "PREMODULATE", "MODULATEALPHA_ADDCOLOR", "MODULATECOLOR_ADDALPHA",
                         "MODULATEINVALPHA_ADDCOLOR", "MODULATEINVCOLOR_ADDALPHA", "BUMPENVMAP",
                         "BUMPENVMAPLUMINANCE", "DOTPRODUCT3", "MULTIPLYADD", "LERP"])
TA = _named("D3DTA_", ["DIFFUSE", "CURRENT", "TEXTURE", "TFACTOR", "SPECULAR", "TEMP", "CONSTANT", "COMPLEMENT",
                       "ALPHAREPLICATE"])
TTFF = _named("D3DTTFF_", ["DISABLE", "COUNT1", "COUNT2", "COUNT3", "COUNT4", "PROJECTED"])
LIGHTTYPE = _named("D3DLIGHT_", ["POINT", "SPOT", "DIRECTIONAL"])
ADDRESS = dict(_named("D3DTADDRESS_", ["WRAP", "MIRROR", "CLAMP", "BORDER", "MIRRORONCE"]),
               MIRROR_ONCE=L.D3DTADDRESS_MIRRORONCE)
FILTER = _named("D3DTEXF_", ["NONE", "POINT", "LINEAR", "ANISOTROPIC", "PYRAMIDALQUAD", "GAUSSIANQUAD",
                             "CONVOLUTIONMONO"])

# render states: fx name -> (D3DRS_ name, value table, value type)
_RS = [
    ("ZEnable", "ZENABLE", ZENABLE), ("FillMode", "FILLMODE", FILLMODE), ("ShadeMode", "SHADEMODE", SHADEMODE),
    ("ZWriteEnable", "ZWRITEENABLE", BOOL), ("AlphaTestEnable", "ALPHATESTENABLE", BOOL),
    ("LastPixel", "LASTPIXEL", BOOL), ("SrcBlend", "SRCBLEND", BLEND), ("DestBlend", "DESTBLEND", BLEND),
    ("CullMode", "CULLMODE", CULL), ("ZFunc", "ZFUNC", CMP), ("AlphaRef", "ALPHAREF", {}),
    ("AlphaFunc", "ALPHAFUNC", CMP), ("DitherEnable", "DITHERENABLE", BOOL),
    ("AlphaBlendEnable", "ALPHABLENDENABLE", BOOL), ("FogEnable", "FOGENABLE", BOOL),
    ("SpecularEnable", "SPECULARENABLE", BOOL), ("FogColor", "FOGCOLOR", {}), ("FogTableMode", "FOGTABLEMODE", FOG),
    ("FogStart", "FOGSTART", "float"), ("FogEnd", "FOGEND", "float"), ("FogDensity", "FOGDENSITY", "float"),
    ("RangeFogEnable", "RANGEFOGENABLE", BOOL), ("StencilEnable", "STENCILENABLE", BOOL),
    ("StencilFail", "STENCILFAIL", STENCILOP), ("StencilZFail", "STENCILZFAIL", STENCILOP),
    ("StencilPass", "STENCILPASS", STENCILOP), ("StencilFunc", "STENCILFUNC", CMP), ("StencilRef", "STENCILREF", {}),
    ("StencilMask", "STENCILMASK", {}), ("StencilWriteMask", "STENCILWRITEMASK", {}),
    ("TextureFactor", "TEXTUREFACTOR", {}),
] + [("Wrap%d" % i, "WRAP%d" % i, WRAP) for i in range(16)] + [
    ("Clipping", "CLIPPING", BOOL), ("Lighting", "LIGHTING", BOOL), ("Ambient", "AMBIENT", "color"),
    ("FogVertexMode", "FOGVERTEXMODE", FOG), ("ColorVertex", "COLORVERTEX", BOOL),
    ("LocalViewer", "LOCALVIEWER", BOOL), ("NormalizeNormals", "NORMALIZENORMALS", BOOL),
    ("DiffuseMaterialSource", "DIFFUSEMATERIALSOURCE", MCS), ("SpecularMaterialSource", "SPECULARMATERIALSOURCE", MCS),
    ("AmbientMaterialSource", "AMBIENTMATERIALSOURCE", MCS), ("EmissiveMaterialSource", "EMISSIVEMATERIALSOURCE", MCS),
    ("VertexBlend", "VERTEXBLEND", VBF), ("ClipPlaneEnable", "CLIPPLANEENABLE", CLIPPLANE),
    ("PointSize", "POINTSIZE", "float"), ("PointSize_Min", "POINTSIZE_MIN", "float"),
    ("PointSize_Max", "POINTSIZE_MAX", "float"), ("PointSpriteEnable", "POINTSPRITEENABLE", BOOL),
    ("PointScaleEnable", "POINTSCALEENABLE", BOOL), ("PointScale_A", "POINTSCALE_A", "float"),
    ("PointScale_B", "POINTSCALE_B", "float"), ("PointScale_C", "POINTSCALE_C", "float"),
    ("MultiSampleAntialias", "MULTISAMPLEANTIALIAS", BOOL), ("MultiSampleMask", "MULTISAMPLEMASK", {}),
    ("PatchEdgeStyle", "PATCHEDGESTYLE", PATCHEDGE), ("DebugMonitorToken", "DEBUGMONITORTOKEN", {}),
    ("IndexedVertexBlendEnable", "INDEXEDVERTEXBLENDENABLE", BOOL),
    ("ColorWriteEnable", "COLORWRITEENABLE", COLORWRITE), ("TweenFactor", "TWEENFACTOR", "float"),
    ("BlendOp", "BLENDOP", BLENDOP), ("PositionDegree", "POSITIONDEGREE", DEGREE),
    ("NormalDegree", "NORMALDEGREE", DEGREE), ("ScissorTestEnable", "SCISSORTESTENABLE", BOOL),
    ("SlopeScaleDepthBias", "SLOPESCALEDEPTHBIAS", "float"), ("AntialiasedLineEnable", "ANTIALIASEDLINEENABLE", BOOL),
    ("MinTessellationLevel", "MINTESSELLATIONLEVEL", "float"), ("MaxTessellationLevel", "MAXTESSELLATIONLEVEL", "float"),
    ("AdaptiveTess_X", "ADAPTIVETESS_X", "float"), ("AdaptiveTess_Y", "ADAPTIVETESS_Y", "float"),
    ("AdaptiveTess_Z", "ADAPTIVETESS_Z", "float"), ("AdaptiveTess_W", "ADAPTIVETESS_W", "float"),
    # fxc spells this one with a single l (vkd3d fx_2_states); both spellings are accepted
    ("EnableAdaptiveTesselation", "ENABLEADAPTIVETESSELLATION", BOOL),
    ("EnableAdaptiveTessellation", "ENABLEADAPTIVETESSELLATION", BOOL),
    ("TwoSidedStencilMode", "TWOSIDEDSTENCILMODE", BOOL), ("CCW_StencilFail", "CCW_STENCILFAIL", STENCILOP),
    ("CCW_StencilZFail", "CCW_STENCILZFAIL", STENCILOP), ("CCW_StencilPass", "CCW_STENCILPASS", STENCILOP),
    ("CCW_StencilFunc", "CCW_STENCILFUNC", CMP), ("ColorWriteEnable1", "COLORWRITEENABLE1", COLORWRITE),
    ("ColorWriteEnable2", "COLORWRITEENABLE2", COLORWRITE), ("ColorWriteEnable3", "COLORWRITEENABLE3", COLORWRITE),
    ("BlendFactor", "BLENDFACTOR", {}), ("SRGBWriteEnable", "SRGBWRITEENABLE", BOOL),
    ("DepthBias", "DEPTHBIAS", "float"), ("SeparateAlphaBlendEnable", "SEPARATEALPHABLENDENABLE", BOOL),
    ("SrcBlendAlpha", "SRCBLENDALPHA", BLEND), ("DestBlendAlpha", "DESTBLENDALPHA", BLEND),
    ("BlendOpAlpha", "BLENDOPALPHA", BLENDOP),
]
_TSS = [("ColorOp", "COLOROP", TOP), ("ColorArg0", "COLORARG0", TA), ("ColorArg1", "COLORARG1", TA),
        ("ColorArg2", "COLORARG2", TA), ("AlphaOp", "ALPHAOP", TOP), ("AlphaArg0", "ALPHAARG0", TA),
        ("AlphaArg1", "ALPHAARG1", TA), ("AlphaArg2", "ALPHAARG2", TA), ("ResultArg", "RESULTARG", TA),
        ("BumpEnvMat00", "BUMPENVMAT00", "float"), ("BumpEnvMat01", "BUMPENVMAT01", "float"),
        ("BumpEnvMat10", "BUMPENVMAT10", "float"), ("BumpEnvMat11", "BUMPENVMAT11", "float"),
        # fxc's name is TextCoordIndex (vkd3d fx_2_states); the D3D9 spelling is accepted too
        ("TextCoordIndex", "TEXCOORDINDEX", {}), ("TexCoordIndex", "TEXCOORDINDEX", {}),
        ("BumpEnvLScale", "BUMPENVLSCALE", "float"), ("BumpEnvLOffset", "BUMPENVLOFFSET", "float"),
        ("TextureTransformFlags", "TEXTURETRANSFORMFLAGS", TTFF), ("Constant", "CONSTANT", {})]
_SAMP = [("AddressU", "ADDRESSU", ADDRESS), ("AddressV", "ADDRESSV", ADDRESS), ("AddressW", "ADDRESSW", ADDRESS),
         ("BorderColor", "BORDERCOLOR", {}), ("MagFilter", "MAGFILTER", FILTER), ("MinFilter", "MINFILTER", FILTER),
         ("MipFilter", "MIPFILTER", FILTER), ("MipMapLodBias", "MIPMAPLODBIAS", {}),
         ("MaxMipLevel", "MAXMIPLEVEL", {}), ("MaxAnisotropy", "MAXANISOTROPY", {}),
         ("SRGBTexture", "SRGBTEXTURE", BOOL), ("SRBTexture", "SRGBTEXTURE", BOOL),
         ("ElementIndex", "ELEMENTINDEX", {}), ("DMAPOffset", "DMAPOFFSET", {})]
# light and material fields: fx name -> (D3DLIGHT9 / D3DMATERIAL9 field, value type, values)
_LIGHT = [("LightType", "Type", "dword", LIGHTTYPE), ("LightDiffuse", "Diffuse", "vector", {}),
          ("LightSpecular", "Specular", "vector", {}), ("LightAmbient", "Ambient", "vector", {}),
          ("LightPosition", "Position", "vector", {}), ("LightDirection", "Direction", "vector", {}),
          ("LightRange", "Range", "float", {}), ("LightFalloff", "Falloff", "float", {}),
          ("LightAttenuation0", "Attenuation0", "float", {}), ("LightAttenuation1", "Attenuation1", "float", {}),
          ("LightAttenuation2", "Attenuation2", "float", {}), ("LightTheta", "Theta", "float", {}),
          ("LightPhi", "Phi", "float", {})]
_MATERIAL = [("MaterialAmbient", "Ambient", "vector"), ("MaterialDiffuse", "Diffuse", "vector"),
             ("MaterialSpecular", "Specular", "vector"), ("MaterialEmissive", "Emissive", "vector"),
             ("MaterialPower", "Power", "float")]


def _build():
    table = {}

    def add(d):
        table[d.name.lower()] = d
    for fx, rs, vals in _RS:
        if isinstance(vals, str):
            add(StateDef(fx, "rs", getattr(L, "D3DRS_" + rs), None, vals))
        else:
            add(StateDef(fx, "rs", getattr(L, "D3DRS_" + rs), vals))
    for fx, tss, vals in _TSS:
        add(StateDef(fx, "tss", getattr(L, "D3DTSS_" + tss), None if isinstance(vals, str) else vals,
                     vals if isinstance(vals, str) else "dword"))
    for fx, samp, vals in _SAMP:
        add(StateDef(fx, "samp", getattr(L, "D3DSAMP_" + samp), vals))
    for fx, field, vt, vals in _LIGHT:
        add(StateDef(fx, "light", field, vals, vt))
    for fx, field, vt in _MATERIAL:
        add(StateDef(fx, "material", field, None, vt))
    add(StateDef("LightEnable", "lightenable", None, BOOL))
    add(StateDef("ProjectionTransform", "transform", L.D3DTS_PROJECTION, None, "matrix"))
    add(StateDef("ViewTransform", "transform", L.D3DTS_VIEW, None, "matrix"))
    add(StateDef("WorldTransform", "transform", L.D3DTS_WORLD, None, "matrix"))
    add(StateDef("TextureTransform", "transform", L.D3DTS_TEXTURE0, None, "matrix"))
    add(StateDef("VertexShader", "vs", None, None, "object"))
    add(StateDef("PixelShader", "ps", None, None, "object"))
    for stage, prefix in (("vsconst", "VertexShaderConstant"), ("psconst", "PixelShaderConstant")):
        add(StateDef(prefix + "F", stage, "F", None, "vector"))
        add(StateDef(prefix + "I", stage, "I", None, "vector"))
        add(StateDef(prefix + "B", stage, "B", None, "vector"))
        add(StateDef(prefix, stage, "F", None, "vector"))
        for n in range(1, 5):
            add(StateDef(prefix + str(n), stage, "F", None, "vector", n))
    add(StateDef("Texture", "texture", None, None, "object"))
    add(StateDef("Sampler", "sampler", None, None, "object"))
    add(StateDef("NPatchMode", "npatch", None, None, "float"))
    add(StateDef("FVF", "fvf", None, None))
    return table


STATES = _build()


def lookup(name):
    """The StateDef of an fx state name (any case), or None."""
    return STATES.get(name.lower())
