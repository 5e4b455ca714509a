"""The D3DX helpers the textbooks use: math, colours, meshes, image saving, effects."""
from .buffer import D3DXCreateBuffer, ID3DXBuffer
from .image import D3DXSaveSurfaceToFile
from .math import *  # noqa: F401,F403
from .math import __all__ as _math_all
from .mesh import *  # noqa: F401,F403
from .mesh import __all__ as _mesh_all
from .font import *  # noqa: F401,F403
from .font import __all__ as _font_all
from .effect import *  # noqa: F401,F403
from .effect import __all__ as _effect_all
from .texture import *  # noqa: F401,F403
from .texture import __all__ as _texture_all
from ..types import D3DDECL_END
from .shader import (D3DXAssembleShader, D3DXAssembleShaderFromFile, D3DXDisassembleShader, D3DXGetShaderSize,
                     D3DXGetShaderVersion)
from .shader import D3DXGetShaderInputSemantics, D3DXGetShaderOutputSemantics
from ..hlsl.api import (D3DXCompileShader, D3DXCompileShaderFromFile, D3DXGetShaderConstantTable,
                        ID3DXConstantTable, D3DXCONSTANT_DESC, D3DXCONSTANTTABLE_DESC)
from ..hlsl.preprocess import D3DXMACRO
from ..vertexdecl import elements_from_fvf as _elements_from_fvf, fvf_vertex_size as _fvf_vertex_size

# one entry per line: parallel additions merge without conflicts
__all__ = ["D3DXSaveSurfaceToFile", "D3DXGetFVFVertexSize", "D3DXDeclaratorFromFVF"]
__all__ += ["ID3DXBuffer", "D3DXCreateBuffer"]
__all__ += ["D3DXAssembleShader", "D3DXAssembleShaderFromFile", "D3DXDisassembleShader", "D3DXGetShaderSize",
            "D3DXGetShaderVersion"]
__all__ += ["D3DXGetShaderInputSemantics", "D3DXGetShaderOutputSemantics"]
__all__ += ["D3DXCompileShader", "D3DXCompileShaderFromFile", "D3DXGetShaderConstantTable", "ID3DXConstantTable",
            "D3DXCONSTANT_DESC", "D3DXCONSTANTTABLE_DESC", "D3DXMACRO"]
__all__ += list(_math_all)
__all__ += list(_mesh_all)
__all__ += list(_font_all)
__all__ += list(_effect_all)
__all__ += list(_texture_all)


def D3DXGetFVFVertexSize(FVF):
    """Bytes per vertex of an FVF code."""
    return _fvf_vertex_size(FVF)


def D3DXDeclaratorFromFVF(FVF):
    """The vertex elements equivalent to an FVF code, ending with D3DDECL_END()."""
    return _elements_from_fvf(FVF) + [D3DDECL_END()]
