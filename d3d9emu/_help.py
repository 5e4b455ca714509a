"""The D3D9 prototype of every public method and function, for help() and the type stubs.

Each entry is the C prototype as the SDK declares it, with ``[out]`` before the parameters
Python returns instead of taking (the porting rule: out-parameters become return values).
``attach()`` puts "D3D9: <prototype>" and "Python: <call> -> <result>" at the top of each
docstring (keeping the one the code has); tools/gen_stubs.py writes d3d9emu/__init__.pyi from
the same table, with the C types mapped to Python ones (``python_type``).
"""
import re

_UNKNOWN = """
ULONG AddRef()
ULONG Release()
HRESULT QueryInterface(REFIID riid, [out] void** ppvObj)
"""
_RESOURCE = """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
DWORD GetPriority()
DWORD SetPriority(DWORD priority)
void PreLoad()
D3DRESOURCETYPE GetType()
"""

PROTOTYPES = {
    "IDirect3D9": _UNKNOWN + """
UINT GetAdapterCount()
UINT GetAdapterModeCount(UINT Adapter, D3DFORMAT Format)
HRESULT GetAdapterDisplayMode(UINT Adapter, [out] D3DDISPLAYMODE* pMode)
HRESULT EnumAdapterModes(UINT Adapter, D3DFORMAT Format, UINT Mode, [out] D3DDISPLAYMODE* pMode)
HRESULT CheckDeviceType(UINT Adapter, D3DDEVTYPE DevType, D3DFORMAT AdapterFormat, D3DFORMAT BackBufferFormat, BOOL bWindowed)
HRESULT CheckDeviceFormat(UINT Adapter, D3DDEVTYPE DeviceType, D3DFORMAT AdapterFormat, DWORD Usage, D3DRESOURCETYPE RType, D3DFORMAT CheckFormat)
HRESULT CheckDepthStencilMatch(UINT Adapter, D3DDEVTYPE DeviceType, D3DFORMAT AdapterFormat, D3DFORMAT RenderTargetFormat, D3DFORMAT DepthStencilFormat)
HRESULT CheckDeviceMultiSampleType(UINT Adapter, D3DDEVTYPE DeviceType, D3DFORMAT SurfaceFormat, BOOL Windowed, D3DMULTISAMPLE_TYPE MultiSampleType, [out] DWORD* pQualityLevels)
HRESULT GetDeviceCaps(UINT Adapter, D3DDEVTYPE DeviceType, [out] D3DCAPS9* pCaps)
HMONITOR GetAdapterMonitor(UINT Adapter)
HRESULT CreateDevice(UINT Adapter, D3DDEVTYPE DeviceType, HWND hFocusWindow, DWORD BehaviorFlags, D3DPRESENT_PARAMETERS* pPresentationParameters, [out] IDirect3DDevice9** ppReturnedDeviceInterface)
""",
    "IDirect3DDevice9": _UNKNOWN + """
HRESULT TestCooperativeLevel()
UINT GetAvailableTextureMem()
HRESULT EvictManagedResources()
HRESULT GetDirect3D([out] IDirect3D9** ppD3D9)
HRESULT GetDeviceCaps([out] D3DCAPS9* pCaps)
HRESULT GetDisplayMode(UINT iSwapChain, [out] D3DDISPLAYMODE* pMode)
BOOL ShowCursor(BOOL bShow)
UINT GetNumberOfSwapChains()
HRESULT Reset(D3DPRESENT_PARAMETERS* pPresentationParameters)
HRESULT Present(CONST RECT* pSourceRect, CONST RECT* pDestRect, HWND hDestWindowOverride, CONST RGNDATA* pDirtyRegion)
HRESULT GetBackBuffer(UINT iSwapChain, UINT iBackBuffer, D3DBACKBUFFER_TYPE Type, [out] IDirect3DSurface9** ppBackBuffer)
void SetGammaRamp(UINT iSwapChain, DWORD Flags, CONST D3DGAMMARAMP* pRamp)
HRESULT CreateVertexBuffer(UINT Length, DWORD Usage, DWORD FVF, D3DPOOL Pool, [out] IDirect3DVertexBuffer9** ppVertexBuffer, HANDLE* pSharedHandle)
HRESULT CreateIndexBuffer(UINT Length, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool, [out] IDirect3DIndexBuffer9** ppIndexBuffer, HANDLE* pSharedHandle)
HRESULT CreateRenderTarget(UINT Width, UINT Height, D3DFORMAT Format, D3DMULTISAMPLE_TYPE MultiSample, DWORD MultisampleQuality, BOOL Lockable, [out] IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle)
HRESULT CreateDepthStencilSurface(UINT Width, UINT Height, D3DFORMAT Format, D3DMULTISAMPLE_TYPE MultiSample, DWORD MultisampleQuality, BOOL Discard, [out] IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle)
HRESULT CreateOffscreenPlainSurface(UINT Width, UINT Height, D3DFORMAT Format, D3DPOOL Pool, [out] IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle)
HRESULT GetRenderTargetData(IDirect3DSurface9* pRenderTarget, IDirect3DSurface9* pDestSurface)
HRESULT GetFrontBufferData(UINT iSwapChain, IDirect3DSurface9* pDestSurface)
HRESULT SetRenderTarget(DWORD RenderTargetIndex, IDirect3DSurface9* pRenderTarget)
HRESULT GetRenderTarget(DWORD RenderTargetIndex, [out] IDirect3DSurface9** ppRenderTarget)
HRESULT SetDepthStencilSurface(IDirect3DSurface9* pNewZStencil)
HRESULT GetDepthStencilSurface([out] IDirect3DSurface9** ppZStencilSurface)
HRESULT BeginScene()
HRESULT EndScene()
HRESULT Clear(DWORD Count, CONST D3DRECT* pRects, DWORD Flags, D3DCOLOR Color, float Z, DWORD Stencil)
HRESULT SetTransform(D3DTRANSFORMSTATETYPE State, CONST D3DMATRIX* pMatrix)
HRESULT GetTransform(D3DTRANSFORMSTATETYPE State, [out] D3DMATRIX* pMatrix)
HRESULT MultiplyTransform(D3DTRANSFORMSTATETYPE State, CONST D3DMATRIX* pMatrix)
HRESULT SetViewport(CONST D3DVIEWPORT9* pViewport)
HRESULT GetViewport([out] D3DVIEWPORT9* pViewport)
HRESULT SetMaterial(CONST D3DMATERIAL9* pMaterial)
HRESULT GetMaterial([out] D3DMATERIAL9* pMaterial)
HRESULT SetLight(DWORD Index, CONST D3DLIGHT9* pLight)
HRESULT GetLight(DWORD Index, [out] D3DLIGHT9* pLight)
HRESULT LightEnable(DWORD Index, BOOL Enable)
HRESULT GetLightEnable(DWORD Index, [out] BOOL* pEnable)
HRESULT SetClipPlane(DWORD Index, CONST float* pPlane)
HRESULT GetClipPlane(DWORD Index, [out] float* pPlane)
HRESULT SetRenderState(D3DRENDERSTATETYPE State, DWORD Value)
HRESULT GetRenderState(D3DRENDERSTATETYPE State, [out] DWORD* pValue)
HRESULT CreateStateBlock(D3DSTATEBLOCKTYPE Type, [out] IDirect3DStateBlock9** ppSB)
HRESULT BeginStateBlock()
HRESULT EndStateBlock([out] IDirect3DStateBlock9** ppSB)
HRESULT SetScissorRect(CONST RECT* pRect)
HRESULT GetScissorRect([out] RECT* pRect)
HRESULT SetSoftwareVertexProcessing(BOOL bSoftware)
BOOL GetSoftwareVertexProcessing()
HRESULT DrawPrimitive(D3DPRIMITIVETYPE PrimitiveType, UINT StartVertex, UINT PrimitiveCount)
HRESULT DrawIndexedPrimitive(D3DPRIMITIVETYPE PrimitiveType, INT BaseVertexIndex, UINT MinVertexIndex, UINT NumVertices, UINT startIndex, UINT primCount)
HRESULT DrawPrimitiveUP(D3DPRIMITIVETYPE PrimitiveType, UINT PrimitiveCount, CONST void* pVertexStreamZeroData, UINT VertexStreamZeroStride)
HRESULT DrawIndexedPrimitiveUP(D3DPRIMITIVETYPE PrimitiveType, UINT MinVertexIndex, UINT NumVertices, UINT PrimitiveCount, CONST void* pIndexData, D3DFORMAT IndexDataFormat, CONST void* pVertexStreamZeroData, UINT VertexStreamZeroStride)
HRESULT ProcessVertices(UINT SrcStartIndex, UINT DestIndex, UINT VertexCount, IDirect3DVertexBuffer9* pDestBuffer, IDirect3DVertexDeclaration9* pVertexDecl, DWORD Flags)
HRESULT CreateVertexDeclaration(CONST D3DVERTEXELEMENT9* pVertexElements, [out] IDirect3DVertexDeclaration9** ppDecl)
HRESULT SetVertexDeclaration(IDirect3DVertexDeclaration9* pDecl)
HRESULT GetVertexDeclaration([out] IDirect3DVertexDeclaration9** ppDecl)
HRESULT SetFVF(DWORD FVF)
HRESULT GetFVF([out] DWORD* pFVF)
HRESULT CreateVertexShader(CONST DWORD* pFunction, [out] IDirect3DVertexShader9** ppShader)
HRESULT SetVertexShader(IDirect3DVertexShader9* pShader)
HRESULT GetVertexShader([out] IDirect3DVertexShader9** ppShader)
HRESULT SetVertexShaderConstantF(UINT StartRegister, CONST float* pConstantData, UINT Vector4fCount)
HRESULT GetVertexShaderConstantF(UINT StartRegister, [out] float* pConstantData, UINT Vector4fCount)
HRESULT SetVertexShaderConstantI(UINT StartRegister, CONST int* pConstantData, UINT Vector4iCount)
HRESULT GetVertexShaderConstantI(UINT StartRegister, [out] int* pConstantData, UINT Vector4iCount)
HRESULT SetVertexShaderConstantB(UINT StartRegister, CONST BOOL* pConstantData, UINT BoolCount)
HRESULT GetVertexShaderConstantB(UINT StartRegister, [out] BOOL* pConstantData, UINT BoolCount)
HRESULT SetStreamSource(UINT StreamNumber, IDirect3DVertexBuffer9* pStreamData, UINT OffsetInBytes, UINT Stride)
HRESULT GetStreamSource(UINT StreamNumber, [out] IDirect3DVertexBuffer9** ppStreamData, [out] UINT* pOffsetInBytes, [out] UINT* pStride)
HRESULT SetIndices(IDirect3DIndexBuffer9* pIndexData)
HRESULT GetIndices([out] IDirect3DIndexBuffer9** ppIndexData)
HRESULT CreatePixelShader(CONST DWORD* pFunction, [out] IDirect3DPixelShader9** ppShader)
HRESULT SetPixelShader(IDirect3DPixelShader9* pShader)
HRESULT GetPixelShader([out] IDirect3DPixelShader9** ppShader)
HRESULT SetPixelShaderConstantF(UINT StartRegister, CONST float* pConstantData, UINT Vector4fCount)
HRESULT GetPixelShaderConstantF(UINT StartRegister, [out] float* pConstantData, UINT Vector4fCount)
HRESULT SetPixelShaderConstantI(UINT StartRegister, CONST int* pConstantData, UINT Vector4iCount)
HRESULT GetPixelShaderConstantI(UINT StartRegister, [out] int* pConstantData, UINT Vector4iCount)
HRESULT SetPixelShaderConstantB(UINT StartRegister, CONST BOOL* pConstantData, UINT BoolCount)
HRESULT GetPixelShaderConstantB(UINT StartRegister, [out] BOOL* pConstantData, UINT BoolCount)
""",
    "IDirect3DVertexBuffer9": _UNKNOWN + _RESOURCE + """
HRESULT Lock(UINT OffsetToLock, UINT SizeToLock, [out] void** ppbData, DWORD Flags)
HRESULT Unlock()
HRESULT GetDesc([out] D3DVERTEXBUFFER_DESC* pDesc)
""",
    "IDirect3DIndexBuffer9": _UNKNOWN + _RESOURCE + """
HRESULT Lock(UINT OffsetToLock, UINT SizeToLock, [out] void** ppbData, DWORD Flags)
HRESULT Unlock()
HRESULT GetDesc([out] D3DINDEXBUFFER_DESC* pDesc)
""",
    "IDirect3DSurface9": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetContainer(REFIID riid, [out] void** ppContainer)
HRESULT GetDesc([out] D3DSURFACE_DESC* pDesc)
HRESULT LockRect([out] D3DLOCKED_RECT* pLockedRect, CONST RECT* pRect, DWORD Flags)
HRESULT UnlockRect()
""",
    "IDirect3DVertexDeclaration9": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetDeclaration([out] D3DVERTEXELEMENT9* pElement, [out] UINT* pNumElements)
""",
    "IDirect3DStateBlock9": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT Capture()
HRESULT Apply()
""",
    "IDirect3DVertexShader9": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetFunction([out] void* pData, [out] UINT* pSizeOfData)
""",
    "IDirect3DPixelShader9": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetFunction([out] void* pData, [out] UINT* pSizeOfData)
""",
    "ID3DXBuffer": _UNKNOWN + """
LPVOID GetBufferPointer()
DWORD GetBufferSize()
""",
    "ID3DXMesh": _UNKNOWN + """
HRESULT DrawSubset(DWORD AttribId)
DWORD GetNumFaces()
DWORD GetNumVertices()
DWORD GetFVF()
HRESULT GetDeclaration([out] D3DVERTEXELEMENT9* Declaration)
DWORD GetNumBytesPerVertex()
DWORD GetOptions()
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetVertexBuffer([out] IDirect3DVertexBuffer9** ppVB)
HRESULT GetIndexBuffer([out] IDirect3DIndexBuffer9** ppIB)
HRESULT LockVertexBuffer(DWORD Flags, [out] LPVOID* ppData)
HRESULT UnlockVertexBuffer()
HRESULT LockIndexBuffer(DWORD Flags, [out] LPVOID* ppData)
HRESULT UnlockIndexBuffer()
HRESULT LockAttributeBuffer(DWORD Flags, [out] DWORD** ppData)
HRESULT UnlockAttributeBuffer()
""",
    "ID3DXFont": _UNKNOWN + """
HRESULT GetDevice([out] IDirect3DDevice9** ppDevice)
HRESULT GetDesc([out] D3DXFONT_DESC* pDesc)
BOOL GetTextMetrics([out] TEXTMETRIC* pTextMetrics)
HDC GetDC()
HRESULT PreloadCharacters(UINT First, UINT Last)
HRESULT PreloadGlyphs(UINT First, UINT Last)
HRESULT PreloadText(LPCSTR pString, INT Count)
INT DrawText(LPD3DXSPRITE pSprite, LPCSTR pString, INT Count, LPRECT pRect, DWORD Format, D3DCOLOR Color)
HRESULT OnLostDevice()
HRESULT OnResetDevice()
""",
    "ID3DXConstantTable": _UNKNOWN + """
LPVOID GetBufferPointer()
DWORD GetBufferSize()
HRESULT GetDesc([out] D3DXCONSTANTTABLE_DESC* pDesc)
HRESULT GetConstantDesc(D3DXHANDLE hConstant, [out] D3DXCONSTANT_DESC* pConstantDesc, UINT* pCount)
UINT GetSamplerIndex(D3DXHANDLE hConstant)
D3DXHANDLE GetConstant(D3DXHANDLE hConstant, UINT Index)
D3DXHANDLE GetConstantByName(D3DXHANDLE hConstant, LPCSTR pName)
D3DXHANDLE GetConstantElement(D3DXHANDLE hConstant, UINT Index)
HRESULT SetDefaults(LPDIRECT3DDEVICE9 pDevice)
HRESULT SetValue(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, LPCVOID pData, UINT Bytes)
HRESULT SetBool(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, BOOL b)
HRESULT SetBoolArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST BOOL* pb, UINT Count)
HRESULT SetInt(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, INT n)
HRESULT SetIntArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST INT* pn, UINT Count)
HRESULT SetFloat(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, FLOAT f)
HRESULT SetFloatArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST FLOAT* pf, UINT Count)
HRESULT SetVector(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXVECTOR4* pVector)
HRESULT SetVectorArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXVECTOR4* pVector, UINT Count)
HRESULT SetMatrix(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX* pMatrix)
HRESULT SetMatrixArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX* pMatrix, UINT Count)
HRESULT SetMatrixTranspose(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX* pMatrix)
HRESULT SetMatrixTransposeArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX* pMatrix, UINT Count)
HRESULT SetMatrixPointerArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX** ppMatrix, UINT Count)
HRESULT SetMatrixTransposePointerArray(LPDIRECT3DDEVICE9 pDevice, D3DXHANDLE hConstant, CONST D3DXMATRIX** ppMatrix, UINT Count)
LPCVOID GetShaderConstantsBufferPointer()
""",
    "ID3DXEffect": _UNKNOWN + """
HRESULT GetDesc([out] D3DXEFFECT_DESC* pDesc)
HRESULT GetParameterDesc(D3DXHANDLE hParameter, [out] D3DXPARAMETER_DESC* pDesc)
HRESULT GetTechniqueDesc(D3DXHANDLE hTechnique, [out] D3DXTECHNIQUE_DESC* pDesc)
HRESULT GetPassDesc(D3DXHANDLE hPass, [out] D3DXPASS_DESC* pDesc)
HRESULT GetFunctionDesc(D3DXHANDLE hFunction, [out] D3DXFUNCTION_DESC* pDesc)
D3DXHANDLE GetParameter(D3DXHANDLE hParameter, UINT Index)
D3DXHANDLE GetParameterByName(D3DXHANDLE hParameter, LPCSTR pName)
D3DXHANDLE GetParameterBySemantic(D3DXHANDLE hParameter, LPCSTR pSemantic)
D3DXHANDLE GetParameterElement(D3DXHANDLE hParameter, UINT Index)
D3DXHANDLE GetTechnique(UINT Index)
D3DXHANDLE GetTechniqueByName(LPCSTR pName)
D3DXHANDLE GetPass(D3DXHANDLE hTechnique, UINT Index)
D3DXHANDLE GetPassByName(D3DXHANDLE hTechnique, LPCSTR pName)
D3DXHANDLE GetFunction(UINT Index)
D3DXHANDLE GetFunctionByName(LPCSTR pName)
D3DXHANDLE GetAnnotation(D3DXHANDLE hObject, UINT Index)
D3DXHANDLE GetAnnotationByName(D3DXHANDLE hObject, LPCSTR pName)
HRESULT SetValue(D3DXHANDLE hParameter, LPCVOID pData, UINT Bytes)
HRESULT GetValue(D3DXHANDLE hParameter, [out] LPVOID pData, UINT Bytes)
HRESULT SetBool(D3DXHANDLE hParameter, BOOL b)
HRESULT GetBool(D3DXHANDLE hParameter, [out] BOOL* pb)
HRESULT SetBoolArray(D3DXHANDLE hParameter, CONST BOOL* pb, UINT Count)
HRESULT GetBoolArray(D3DXHANDLE hParameter, [out] BOOL* pb, UINT Count)
HRESULT SetInt(D3DXHANDLE hParameter, INT n)
HRESULT GetInt(D3DXHANDLE hParameter, [out] INT* pn)
HRESULT SetIntArray(D3DXHANDLE hParameter, CONST INT* pn, UINT Count)
HRESULT GetIntArray(D3DXHANDLE hParameter, [out] INT* pn, UINT Count)
HRESULT SetFloat(D3DXHANDLE hParameter, FLOAT f)
HRESULT GetFloat(D3DXHANDLE hParameter, [out] FLOAT* pf)
HRESULT SetFloatArray(D3DXHANDLE hParameter, CONST FLOAT* pf, UINT Count)
HRESULT GetFloatArray(D3DXHANDLE hParameter, [out] FLOAT* pf, UINT Count)
HRESULT SetVector(D3DXHANDLE hParameter, CONST D3DXVECTOR4* pVector)
HRESULT GetVector(D3DXHANDLE hParameter, [out] D3DXVECTOR4* pVector)
HRESULT SetVectorArray(D3DXHANDLE hParameter, CONST D3DXVECTOR4* pVector, UINT Count)
HRESULT GetVectorArray(D3DXHANDLE hParameter, [out] D3DXVECTOR4* pVector, UINT Count)
HRESULT SetMatrix(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix)
HRESULT GetMatrix(D3DXHANDLE hParameter, [out] D3DXMATRIX* pMatrix)
HRESULT SetMatrixArray(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix, UINT Count)
HRESULT GetMatrixArray(D3DXHANDLE hParameter, [out] D3DXMATRIX* pMatrix, UINT Count)
HRESULT SetMatrixPointerArray(D3DXHANDLE hParameter, CONST D3DXMATRIX** ppMatrix, UINT Count)
HRESULT GetMatrixPointerArray(D3DXHANDLE hParameter, [out] D3DXMATRIX** ppMatrix, UINT Count)
HRESULT SetMatrixTranspose(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix)
HRESULT GetMatrixTranspose(D3DXHANDLE hParameter, [out] D3DXMATRIX* pMatrix)
HRESULT SetMatrixTransposeArray(D3DXHANDLE hParameter, CONST D3DXMATRIX* pMatrix, UINT Count)
HRESULT GetMatrixTransposeArray(D3DXHANDLE hParameter, [out] D3DXMATRIX* pMatrix, UINT Count)
HRESULT SetMatrixTransposePointerArray(D3DXHANDLE hParameter, CONST D3DXMATRIX** ppMatrix, UINT Count)
HRESULT GetMatrixTransposePointerArray(D3DXHANDLE hParameter, [out] D3DXMATRIX** ppMatrix, UINT Count)
HRESULT SetString(D3DXHANDLE hParameter, LPCSTR pString)
HRESULT GetString(D3DXHANDLE hParameter, [out] LPCSTR* ppString)
HRESULT SetTexture(D3DXHANDLE hParameter, LPDIRECT3DBASETEXTURE9 pTexture)
HRESULT GetTexture(D3DXHANDLE hParameter, [out] LPDIRECT3DBASETEXTURE9* ppTexture)
HRESULT GetPixelShader(D3DXHANDLE hParameter, [out] LPDIRECT3DPIXELSHADER9* ppPShader)
HRESULT GetVertexShader(D3DXHANDLE hParameter, [out] LPDIRECT3DVERTEXSHADER9* ppVShader)
HRESULT GetPool([out] LPD3DXEFFECTPOOL* ppPool)
HRESULT SetTechnique(D3DXHANDLE hTechnique)
D3DXHANDLE GetCurrentTechnique()
HRESULT ValidateTechnique(D3DXHANDLE hTechnique)
HRESULT FindNextValidTechnique(D3DXHANDLE hTechnique, [out] D3DXHANDLE* pTechnique)
BOOL IsParameterUsed(D3DXHANDLE hParameter, D3DXHANDLE hTechnique)
HRESULT Begin([out] UINT* pPasses, DWORD Flags)
HRESULT BeginPass(UINT Pass)
HRESULT CommitChanges()
HRESULT EndPass()
HRESULT End()
HRESULT GetDevice([out] LPDIRECT3DDEVICE9* ppDevice)
HRESULT OnLostDevice()
HRESULT OnResetDevice()
HRESULT GetStateManager([out] LPD3DXEFFECTSTATEMANAGER* ppManager)
HRESULT CloneEffect(LPDIRECT3DDEVICE9 pDevice, [out] LPD3DXEFFECT* ppEffect)
""",
    "IDirectInput8": _UNKNOWN + """
HRESULT CreateDevice(REFGUID rguid, [out] LPDIRECTINPUTDEVICE8* lplpDirectInputDevice, LPUNKNOWN pUnkOuter)
""",
    "IDirectInputDevice8": _UNKNOWN + """
HRESULT SetDataFormat(LPCDIDATAFORMAT lpdf)
HRESULT SetCooperativeLevel(HWND hwnd, DWORD dwFlags)
HRESULT Acquire()
HRESULT Unacquire()
HRESULT Poll()
HRESULT GetDeviceState(DWORD cbData, [out] LPVOID lpvData)
""",
    "": """
IDirect3D9* Direct3DCreate9(UINT SDKVersion)
HRESULT DirectInput8Create(HINSTANCE hinst, DWORD dwVersion, REFIID riidltf, [out] LPVOID* ppvOut, LPUNKNOWN punkOuter)
D3DCOLOR D3DCOLOR_ARGB(BYTE a, BYTE r, BYTE g, BYTE b)
D3DCOLOR D3DCOLOR_RGBA(BYTE r, BYTE g, BYTE b, BYTE a)
D3DCOLOR D3DCOLOR_XRGB(BYTE r, BYTE g, BYTE b)
D3DCOLOR D3DCOLOR_XYUV(BYTE y, BYTE u, BYTE v)
D3DCOLOR D3DCOLOR_AYUV(BYTE a, BYTE y, BYTE u, BYTE v)
D3DCOLOR D3DCOLOR_COLORVALUE(FLOAT r, FLOAT g, FLOAT b, FLOAT a)
D3DCOLOR D3DXCOLOR_XRGB(BYTE r, BYTE g, BYTE b)
D3DTRANSFORMSTATETYPE D3DTS_WORLDMATRIX(UINT index)
DWORD D3DFVF_TEXCOORDSIZE1(UINT CoordIndex)
DWORD D3DFVF_TEXCOORDSIZE2(UINT CoordIndex)
DWORD D3DFVF_TEXCOORDSIZE3(UINT CoordIndex)
DWORD D3DFVF_TEXCOORDSIZE4(UINT CoordIndex)
DWORD D3DVS_VERSION(UINT major, UINT minor)
DWORD D3DPS_VERSION(UINT major, UINT minor)
UINT D3DSHADER_VERSION_MAJOR(DWORD version)
UINT D3DSHADER_VERSION_MINOR(DWORD version)
DWORD D3DSHADER_COMMENT(UINT size)
DWORD D3DPS_END()
DWORD D3DVS_END()
HRESULT MAKE_D3DHRESULT(UINT code)
BOOL SUCCEEDED(HRESULT hr)
BOOL FAILED(HRESULT hr)
D3DVERTEXELEMENT9 D3DDECL_END()
void ZeroMemory(PVOID Destination, SIZE_T Length)
FLOAT D3DXToRadian(FLOAT degree)
FLOAT D3DXToDegree(FLOAT radian)
HRESULT D3DXSaveSurfaceToFile(LPCSTR pDestFile, D3DXIMAGE_FILEFORMAT DestFormat, LPDIRECT3DSURFACE9 pSrcSurface, CONST PALETTEENTRY* pSrcPalette, CONST RECT* pSrcRect)
UINT D3DXGetFVFVertexSize(DWORD FVF)
HRESULT D3DXDeclaratorFromFVF(DWORD FVF, [out] D3DVERTEXELEMENT9* pDeclarator)
HRESULT D3DXCreateBuffer(DWORD NumBytes, [out] LPD3DXBUFFER* ppBuffer)
HRESULT D3DXAssembleShader(LPCSTR pSrcData, UINT SrcDataLen, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, DWORD Flags, [out] LPD3DXBUFFER* ppShader, [out] LPD3DXBUFFER* ppErrorMsgs)
HRESULT D3DXAssembleShaderFromFile(LPCSTR pSrcFile, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, DWORD Flags, [out] LPD3DXBUFFER* ppShader, [out] LPD3DXBUFFER* ppErrorMsgs)
HRESULT D3DXDisassembleShader(CONST DWORD* pShader, BOOL EnableColorCode, LPCSTR pComments, [out] LPD3DXBUFFER* ppDisassembly)
UINT D3DXGetShaderSize(CONST DWORD* pFunction)
DWORD D3DXGetShaderVersion(CONST DWORD* pFunction)
HRESULT D3DXGetShaderInputSemantics(CONST DWORD* pFunction, [out] D3DXSEMANTIC* pSemantics, [out] UINT* pCount)
HRESULT D3DXGetShaderOutputSemantics(CONST DWORD* pFunction, [out] D3DXSEMANTIC* pSemantics, [out] UINT* pCount)
HRESULT D3DXCompileShader(LPCSTR pSrcData, UINT SrcDataLen, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, LPCSTR pFunctionName, LPCSTR pProfile, DWORD Flags, [out] LPD3DXBUFFER* ppShader, [out] LPD3DXBUFFER* ppErrorMsgs, [out] LPD3DXCONSTANTTABLE* ppConstantTable)
HRESULT D3DXCompileShaderFromFile(LPCSTR pSrcFile, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, LPCSTR pFunctionName, LPCSTR pProfile, DWORD Flags, [out] LPD3DXBUFFER* ppShader, [out] LPD3DXBUFFER* ppErrorMsgs, [out] LPD3DXCONSTANTTABLE* ppConstantTable)
HRESULT D3DXGetShaderConstantTable(CONST DWORD* pFunction, [out] LPD3DXCONSTANTTABLE* ppConstantTable)
HRESULT D3DXCreateMesh(DWORD NumFaces, DWORD NumVertices, DWORD Options, CONST D3DVERTEXELEMENT9* pDeclaration, LPDIRECT3DDEVICE9 pD3DDevice, [out] LPD3DXMESH* ppMesh)
HRESULT D3DXCreateMeshFVF(DWORD NumFaces, DWORD NumVertices, DWORD Options, DWORD FVF, LPDIRECT3DDEVICE9 pD3DDevice, [out] LPD3DXMESH* ppMesh)
HRESULT D3DXCreateBox(LPDIRECT3DDEVICE9 pDevice, FLOAT Width, FLOAT Height, FLOAT Depth, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXCreatePolygon(LPDIRECT3DDEVICE9 pDevice, FLOAT Length, UINT Sides, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXCreateSphere(LPDIRECT3DDEVICE9 pDevice, FLOAT Radius, UINT Slices, UINT Stacks, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXCreateCylinder(LPDIRECT3DDEVICE9 pDevice, FLOAT Radius1, FLOAT Radius2, FLOAT Length, UINT Slices, UINT Stacks, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXCreateTorus(LPDIRECT3DDEVICE9 pDevice, FLOAT InnerRadius, FLOAT OuterRadius, UINT Sides, UINT Rings, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXCreateTeapot(LPDIRECT3DDEVICE9 pDevice, [out] LPD3DXMESH* ppMesh, LPD3DXBUFFER* ppAdjacency)
HRESULT D3DXComputeNormals(LPD3DXBASEMESH pMesh, CONST DWORD* pAdjacency)
HRESULT D3DXCreateFont(LPDIRECT3DDEVICE9 pDevice, INT Height, UINT Width, UINT Weight, UINT MipLevels, BOOL Italic, DWORD CharSet, DWORD OutputPrecision, DWORD Quality, DWORD PitchAndFamily, LPCSTR pFaceName, [out] LPD3DXFONT* ppFont)
HRESULT D3DXCreateFontIndirect(LPDIRECT3DDEVICE9 pDevice, CONST D3DXFONT_DESC* pDesc, [out] LPD3DXFONT* ppFont)
HRESULT D3DXCreateEffect(LPDIRECT3DDEVICE9 pDevice, LPCVOID pSrcData, UINT SrcDataLen, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, DWORD Flags, LPD3DXEFFECTPOOL pPool, [out] LPD3DXEFFECT* ppEffect, [out] LPD3DXBUFFER* ppCompilationErrors)
HRESULT D3DXCreateEffectEx(LPDIRECT3DDEVICE9 pDevice, LPCVOID pSrcData, UINT SrcDataLen, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, LPCSTR pSkipConstants, DWORD Flags, LPD3DXEFFECTPOOL pPool, [out] LPD3DXEFFECT* ppEffect, [out] LPD3DXBUFFER* ppCompilationErrors)
HRESULT D3DXCreateEffectFromFile(LPDIRECT3DDEVICE9 pDevice, LPCSTR pSrcFile, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, DWORD Flags, LPD3DXEFFECTPOOL pPool, [out] LPD3DXEFFECT* ppEffect, [out] LPD3DXBUFFER* ppCompilationErrors)
HRESULT D3DXCreateEffectFromFileEx(LPDIRECT3DDEVICE9 pDevice, LPCSTR pSrcFile, CONST D3DXMACRO* pDefines, LPD3DXINCLUDE pInclude, LPCSTR pSkipConstants, DWORD Flags, LPD3DXEFFECTPOOL pPool, [out] LPD3DXEFFECT* ppEffect, [out] LPD3DXBUFFER* ppCompilationErrors)
HRESULT D3DXCreateEffectPool([out] LPD3DXEFFECTPOOL* ppPool)
""",
}

# d3d9emu's own methods (no D3D9 prototype): what help() says instead
EXTENSIONS = {"capture_frames", "process_vertices", "set_options", "set_threads", "pixels", "to_rgba", "to_depth",
              "state_keys", "discard_groups", "from_ctab", "sizeof", "FtoDW", "FtoDw", "HR", "numpy"}

_PROTO = re.compile(r"^\s*(?P<ret>[\w* ]+?)\s*\b(?P<name>\w+)\((?P<params>.*)\)\s*$")

# D3DX math: the C prototype follows from the Python parameter names (pOut and pV1 are the
# function's type, pM a matrix, other lower-case names FLOATs)
_MATH_TYPES = (("Vec2", "D3DXVECTOR2"), ("Vec3", "D3DXVECTOR3"), ("Vec4", "D3DXVECTOR4"), ("Matrix", "D3DXMATRIX"),
               ("Quaternion", "D3DXQUATERNION"), ("Plane", "D3DXPLANE"), ("Color", "D3DXCOLOR"))


def parse(proto):
    """-> (return type, name, [(C type, name, is_out)])."""
    m = _PROTO.match(proto)
    params = []
    for p in filter(None, (s.strip() for s in m.group("params").split(","))):
        out = p.startswith("[out]")
        p = p[5:].strip() if out else p
        ctype, _, pname = p.rpartition(" ")
        while pname.startswith("*"):
            ctype, pname = ctype + "*", pname[1:]
        params.append((ctype.strip(), pname, out))
    return m.group("ret").strip(), m.group("name"), params


def _math_prototype(name, params):
    own = next((t for key, t in _MATH_TYPES if name.startswith("D3DX" + key)), None)
    if own is None:
        return None
    out = []
    for p in params:
        if p == "pOut":
            out.append("%s* pOut" % own)
        elif p in ("pM", "pM1", "pM2", "pmat", "pMatrix", "pProjection", "pView", "pWorld"):
            out.append("CONST D3DXMATRIX* %s" % p)
        elif p == "pViewport":
            out.append("CONST D3DVIEWPORT9* pViewport")
        elif p == "pQ" or p.startswith("pQ"):
            out.append("CONST D3DXQUATERNION* %s" % p)
        elif p == "pP" or p.startswith("pP") and own == "D3DXPLANE":
            out.append("CONST D3DXPLANE* %s" % p)
        elif p.startswith("pC"):
            out.append("CONST D3DXCOLOR* %s" % p)
        elif p.startswith("pDet"):
            out.append("FLOAT* %s" % p)
        elif p.startswith("pV") or p.startswith("pEye") or p.startswith("pAt") or p.startswith("pUp") or \
                p.startswith("pAxis") or p.startswith("pLight") or p.startswith("pPoint") or p.startswith("pNormal") \
                or p.startswith("pT") or p.startswith("pP"):
            vec = own if own in ("D3DXVECTOR2", "D3DXVECTOR4") and p.startswith("pV") else "D3DXVECTOR3"
            if p == "pLight":
                vec = "D3DXVECTOR4"
            out.append("CONST %s* %s" % (vec, p))
        else:
            out.append("FLOAT %s" % p)
    ret = "FLOAT" if "pOut" not in params else own + "*"
    if name.endswith(("IsIdentity",)):
        ret = "BOOL"
    return "%s %s(%s)" % (ret, name, ", ".join(out))


def prototypes():
    """{(interface or "", name): prototype} of every entry."""
    table = {}
    for iface, text in PROTOTYPES.items():
        for line in filter(None, (ln.strip() for ln in text.splitlines())):
            table[(iface, parse(line)[1])] = line
    return table


def python_form(proto, py_name=None, py_params=None):
    """"Name(a, b) -> result": the call with the [out] parameters returned."""
    ret, name, params = parse(proto)
    ins = py_params if py_params is not None else [p for _, p, out in params if not out]
    outs = [_out_name(t) for t, _, out in params if out]
    if ret not in ("HRESULT", "void") and not outs:
        outs = [_out_name(ret + "**" if ret.startswith(("IDirect3D", "LPD3DX")) else ret)]
    result = ("(" + ", ".join(outs) + ")") if len(outs) > 1 else (outs[0] if outs else
                                                                    ("D3D_OK" if ret == "HRESULT" else "None"))
    return "%s(%s) -> %s" % (py_name or name, ", ".join(ins), result)


def _out_name(ctype):
    """The Python value an out-parameter of this C type comes back as (a type name)."""
    t = re.sub(r"\b(CONST|const)\b", "", ctype).strip()
    base = t.rstrip("*").strip()
    if base.startswith("LP") and base[2:].startswith(("D3DX", "DIRECT")):
        base = {"LPD3DXBUFFER": "ID3DXBuffer", "LPD3DXMESH": "ID3DXMesh", "LPD3DXFONT": "ID3DXFont",
                "LPD3DXCONSTANTTABLE": "ID3DXConstantTable", "LPDIRECTINPUTDEVICE8": "IDirectInputDevice8",
                "LPD3DXEFFECT": "ID3DXEffect", "LPD3DXEFFECTPOOL": "ID3DXEffectPool",
                "LPDIRECT3DDEVICE9": "IDirect3DDevice9", "LPDIRECT3DPIXELSHADER9": "IDirect3DPixelShader9",
                "LPDIRECT3DVERTEXSHADER9": "IDirect3DVertexShader9"}.get(base, base)
    return python_type(base, out=True)


_INTS = {"DWORD", "UINT", "INT", "int", "ULONG", "LONG", "BOOL", "HRESULT", "BYTE", "WORD", "SIZE_T", "D3DXHANDLE"}


def python_type(ctype, out=False):
    """The Python annotation of a C type (as a string)."""
    t = re.sub(r"\b(CONST|const)\b", "", ctype).strip()
    ptr = t.count("*")
    base = t.rstrip("*").strip()
    known = base in TYPE_NAMES
    if base in _INTS or (not known and base.startswith("D3D") and base.isupper() and ptr == 0 and
                         base != "D3DCOLOR"):
        return "int"
    if base in ("FLOAT", "float"):
        return "float" if ptr == 0 or out else "Any"
    if base == "D3DCOLOR":
        return "int | D3DXCOLOR"
    if base in ("LPCSTR", "LPSTR"):
        return "str"
    if base in ("void", "LPVOID", "LPCVOID", "PVOID", "HWND", "HANDLE", "HMONITOR", "HDC", "HINSTANCE", "REFIID",
                "REFGUID", "LPUNKNOWN", "LPD3DXINCLUDE", "LPD3DXSPRITE", "RGNDATA", "D3DGAMMARAMP", "PALETTEENTRY",
                "LPCDIDATAFORMAT", "LPRECT", "LPDIRECT3DBASETEXTURE9", "LPD3DXEFFECTSTATEMANAGER"):
        return "Any" if base != "LPRECT" else "RECT | None"
    names = {"LPDIRECT3DDEVICE9": "IDirect3DDevice9", "LPDIRECT3DSURFACE9": "IDirect3DSurface9",
             "LPD3DXBASEMESH": "ID3DXMesh", "LPD3DXMESH": "ID3DXMesh", "LPD3DXBUFFER": "ID3DXBuffer",
             "LPD3DXFONT": "ID3DXFont", "LPD3DXCONSTANTTABLE": "ID3DXConstantTable",
             "LPDIRECTINPUTDEVICE8": "IDirectInputDevice8", "D3DCAPS9": "D3DCAPS9",
             "LPD3DXEFFECT": "ID3DXEffect", "LPD3DXEFFECTPOOL": "ID3DXEffectPool"}
    base = names.get(base, base)
    if base == "DWORD" and ptr:
        return "Any"
    if out:
        return base
    return "%s | None" % base if ptr else base


# the names of the package's classes (attach() fills it): a C type of that name is that class
TYPE_NAMES = set()


def attach(objects, type_names=()):
    """Give every (owner name, function) in objects a docstring that starts with its D3D9
    prototype and its Python form; the function's own text follows. ``type_names``: the
    package's class names."""
    import inspect
    TYPE_NAMES.update(type_names)
    table = prototypes()
    for owner, name, fn in objects:
        proto = table.get((owner, name)) or table.get(("", name))
        try:
            params = [p.name for p in inspect.signature(fn).parameters.values()
                      if p.name != "self" and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
        except (TypeError, ValueError):
            params = None
        if proto is None and owner == "" and name.startswith("D3DX") and params is not None:
            proto = _math_prototype(name, params)
        own = inspect.cleandoc(fn.__doc__) if fn.__doc__ else ""
        if own.startswith("D3D9: ") or own.startswith("d3d9emu extension"):
            continue
        if proto is not None:
            head = "D3D9: %s\nPython: %s" % (proto, python_form(proto, name, params))
            if owner == "" and name.startswith("D3DX") and "pOut" in (params or []):
                head += " (pOut filled in place and returned; None allocates a new one)"
        elif name in EXTENSIONS:
            head = "d3d9emu extension (no D3D9 counterpart)."
        else:
            continue
        text = head + ("\n\n" + own if own else "")
        try:
            fn.__doc__ = text
        except (AttributeError, TypeError):
            pass
