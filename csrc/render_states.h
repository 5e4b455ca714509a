/* render_states.h - every D3DRENDERSTATETYPE, once: X(name, default, kind, support).
 *
 *   name     the D3DRS_ name without its prefix;
 *   default  the value after CreateDevice and Reset (docs/behaviour.md §4; DXVK's ResetState for
 *            the states §4 does not list); ZENABLE's comes from EnableAutoDepthStencil instead;
 *   kind     DWORD, or FLOAT: the state holds the bits of a float, as in D3D9;
 *   support  what d3d9emu does with it:
 *            USED       the pipeline honours it;
 *            NO_EFFECT  it cannot change a frame on a device with d3d9emu's caps (no multisample
 *                       targets, one render target, no N-patches or adaptive tessellation,
 *                       clipping always on - which D3D9 allows with CLIPPING FALSE - the
 *                       debug monitor token, and dithering, which d3d9emu never does on its
 *                       8-bit-per-channel targets, as DXVK ignores it);
 *            IGNORED    stored and read back, but not emulated: a frame that relies on it differs
 *                       from Windows (fog, texturing, user clip planes, point sprites
 *                       and scale, vertex blending, depth bias, line antialiasing, sRGB
 *                       writes). A draw with one of them away from its default is reported
 *                       (d3d9emu/fidelity.py: a warning, or an error in strict mode).
 *
 * state.c builds from it the defaults, the list of known states, their names and kinds, which
 * Python's SetRenderState / GetRenderState read through d3d9emu_render_state_info and
 * d3d9emu_render_state_name. Rows are in enum order.
 */
#ifndef D3D9EMU_RENDER_STATES_H
#define D3D9EMU_RENDER_STATES_H

#define RENDER_STATES(X)                                                        \
    X(ZENABLE, D3DZB_FALSE, DWORD, USED)                                        \
    X(FILLMODE, D3DFILL_SOLID, DWORD, USED)                                     \
    X(SHADEMODE, D3DSHADE_GOURAUD, DWORD, USED)                                 \
    X(ZWRITEENABLE, 1, DWORD, USED)                                             \
    X(ALPHATESTENABLE, 0, DWORD, USED)                                          \
    X(LASTPIXEL, 1, DWORD, USED)                                                \
    X(SRCBLEND, D3DBLEND_ONE, DWORD, USED)                                      \
    X(DESTBLEND, D3DBLEND_ZERO, DWORD, USED)                                    \
    X(CULLMODE, D3DCULL_CCW, DWORD, USED)                                       \
    X(ZFUNC, D3DCMP_LESSEQUAL, DWORD, USED)                                     \
    X(ALPHAREF, 0, DWORD, USED)                                                 \
    X(ALPHAFUNC, D3DCMP_ALWAYS, DWORD, USED)                                    \
    X(DITHERENABLE, 0, DWORD, NO_EFFECT)                                        \
    X(ALPHABLENDENABLE, 0, DWORD, USED)                                         \
    X(FOGENABLE, 0, DWORD, IGNORED)                                             \
    X(SPECULARENABLE, 0, DWORD, USED)                                           \
    X(FOGCOLOR, 0, DWORD, IGNORED)                                              \
    X(FOGTABLEMODE, D3DFOG_NONE, DWORD, IGNORED)                                \
    X(FOGSTART, 0.0f, FLOAT, IGNORED)                                           \
    X(FOGEND, 1.0f, FLOAT, IGNORED)                                             \
    X(FOGDENSITY, 1.0f, FLOAT, IGNORED)                                         \
    X(RANGEFOGENABLE, 0, DWORD, IGNORED)                                        \
    X(STENCILENABLE, 0, DWORD, USED)                                            \
    X(STENCILFAIL, D3DSTENCILOP_KEEP, DWORD, USED)                              \
    X(STENCILZFAIL, D3DSTENCILOP_KEEP, DWORD, USED)                             \
    X(STENCILPASS, D3DSTENCILOP_KEEP, DWORD, USED)                              \
    X(STENCILFUNC, D3DCMP_ALWAYS, DWORD, USED)                                  \
    X(STENCILREF, 0, DWORD, USED)                                               \
    X(STENCILMASK, 0xffffffffu, DWORD, USED)                                    \
    X(STENCILWRITEMASK, 0xffffffffu, DWORD, USED)                               \
    X(TEXTUREFACTOR, 0xffffffffu, DWORD, IGNORED)                               \
    X(WRAP0, 0, DWORD, IGNORED)                                                 \
    X(WRAP1, 0, DWORD, IGNORED)                                                 \
    X(WRAP2, 0, DWORD, IGNORED)                                                 \
    X(WRAP3, 0, DWORD, IGNORED)                                                 \
    X(WRAP4, 0, DWORD, IGNORED)                                                 \
    X(WRAP5, 0, DWORD, IGNORED)                                                 \
    X(WRAP6, 0, DWORD, IGNORED)                                                 \
    X(WRAP7, 0, DWORD, IGNORED)                                                 \
    X(CLIPPING, 1, DWORD, NO_EFFECT)                                            \
    X(LIGHTING, 1, DWORD, USED)                                                 \
    X(AMBIENT, 0, DWORD, USED)                                                  \
    X(FOGVERTEXMODE, D3DFOG_NONE, DWORD, IGNORED)                               \
    X(COLORVERTEX, 1, DWORD, USED)                                              \
    X(LOCALVIEWER, 1, DWORD, USED)                                              \
    X(NORMALIZENORMALS, 0, DWORD, USED)                                         \
    X(DIFFUSEMATERIALSOURCE, D3DMCS_COLOR1, DWORD, USED)                        \
    X(SPECULARMATERIALSOURCE, D3DMCS_COLOR2, DWORD, USED)                       \
    X(AMBIENTMATERIALSOURCE, D3DMCS_MATERIAL, DWORD, USED)                      \
    X(EMISSIVEMATERIALSOURCE, D3DMCS_MATERIAL, DWORD, USED)                     \
    X(VERTEXBLEND, D3DVBF_DISABLE, DWORD, IGNORED)                              \
    X(CLIPPLANEENABLE, 0, DWORD, IGNORED)                                       \
    X(POINTSIZE, 1.0f, FLOAT, USED)                                             \
    X(POINTSIZE_MIN, 1.0f, FLOAT, USED)                                         \
    X(POINTSPRITEENABLE, 0, DWORD, IGNORED)                                     \
    X(POINTSCALEENABLE, 0, DWORD, IGNORED)                                      \
    X(POINTSCALE_A, 1.0f, FLOAT, IGNORED)                                       \
    X(POINTSCALE_B, 0.0f, FLOAT, IGNORED)                                       \
    X(POINTSCALE_C, 0.0f, FLOAT, IGNORED)                                       \
    X(MULTISAMPLEANTIALIAS, 1, DWORD, NO_EFFECT)                                \
    X(MULTISAMPLEMASK, 0xffffffffu, DWORD, NO_EFFECT)                           \
    X(PATCHEDGESTYLE, D3DPATCHEDGE_DISCRETE, DWORD, NO_EFFECT)                  \
    X(DEBUGMONITORTOKEN, 0xbaadcafeu, DWORD, NO_EFFECT)                         \
    X(POINTSIZE_MAX, (float)D3D9EMU_MAX_POINT_SIZE, FLOAT, USED)                \
    X(INDEXEDVERTEXBLENDENABLE, 0, DWORD, IGNORED)                              \
    X(COLORWRITEENABLE, 0xf, DWORD, USED)                                       \
    X(TWEENFACTOR, 0.0f, FLOAT, IGNORED)                                        \
    X(BLENDOP, D3DBLENDOP_ADD, DWORD, USED)                                     \
    X(POSITIONDEGREE, D3DDEGREE_CUBIC, DWORD, NO_EFFECT)                        \
    X(NORMALDEGREE, D3DDEGREE_LINEAR, DWORD, NO_EFFECT)                         \
    X(SCISSORTESTENABLE, 0, DWORD, USED)                                        \
    X(SLOPESCALEDEPTHBIAS, 0.0f, FLOAT, IGNORED)                                \
    X(ANTIALIASEDLINEENABLE, 0, DWORD, IGNORED)                                 \
    X(MINTESSELLATIONLEVEL, 1.0f, FLOAT, NO_EFFECT)                             \
    X(MAXTESSELLATIONLEVEL, 1.0f, FLOAT, NO_EFFECT)                             \
    X(ADAPTIVETESS_X, 0.0f, FLOAT, NO_EFFECT)                                   \
    X(ADAPTIVETESS_Y, 0.0f, FLOAT, NO_EFFECT)                                   \
    X(ADAPTIVETESS_Z, 1.0f, FLOAT, NO_EFFECT)                                   \
    X(ADAPTIVETESS_W, 0.0f, FLOAT, NO_EFFECT)                                   \
    X(ENABLEADAPTIVETESSELLATION, 0, DWORD, NO_EFFECT)                          \
    X(TWOSIDEDSTENCILMODE, 0, DWORD, USED)                                      \
    X(CCW_STENCILFAIL, D3DSTENCILOP_KEEP, DWORD, USED)                          \
    X(CCW_STENCILZFAIL, D3DSTENCILOP_KEEP, DWORD, USED)                         \
    X(CCW_STENCILPASS, D3DSTENCILOP_KEEP, DWORD, USED)                          \
    X(CCW_STENCILFUNC, D3DCMP_ALWAYS, DWORD, USED)                              \
    X(COLORWRITEENABLE1, 0xf, DWORD, NO_EFFECT)                                 \
    X(COLORWRITEENABLE2, 0xf, DWORD, NO_EFFECT)                                 \
    X(COLORWRITEENABLE3, 0xf, DWORD, NO_EFFECT)                                 \
    X(BLENDFACTOR, 0xffffffffu, DWORD, USED)                                    \
    X(SRGBWRITEENABLE, 0, DWORD, IGNORED)                                       \
    X(DEPTHBIAS, 0.0f, FLOAT, IGNORED)                                          \
    X(WRAP8, 0, DWORD, IGNORED)                                                 \
    X(WRAP9, 0, DWORD, IGNORED)                                                 \
    X(WRAP10, 0, DWORD, IGNORED)                                                \
    X(WRAP11, 0, DWORD, IGNORED)                                                \
    X(WRAP12, 0, DWORD, IGNORED)                                                \
    X(WRAP13, 0, DWORD, IGNORED)                                                \
    X(WRAP14, 0, DWORD, IGNORED)                                                \
    X(WRAP15, 0, DWORD, IGNORED)                                                \
    X(SEPARATEALPHABLENDENABLE, 0, DWORD, USED)                                 \
    X(SRCBLENDALPHA, D3DBLEND_ONE, DWORD, USED)                                 \
    X(DESTBLENDALPHA, D3DBLEND_ZERO, DWORD, USED)                               \
    X(BLENDOPALPHA, D3DBLENDOP_ADD, DWORD, USED)

#endif
