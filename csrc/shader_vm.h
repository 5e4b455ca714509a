/* shader_vm.h - the shader VM's instruction set and its C interface (also read by cffi).
 *
 * A VM program is a stream of 32-bit words: an opcode word, then the operands the opcode's
 * signature lists (d3d9emu_vm_opinfo; the table is VM_OPS in shader_vm_internal.h). Every operand is a plain number - a register index, a
 * constant index, a literal's bits, a jump target - so executing an instruction decodes
 * nothing: D3D9's swizzles, write masks and source modifiers are resolved when a shader is
 * lowered to this form (d3d9emu/vm), one VM register per scalar component.
 *
 * A register holds one float (or one mask lane) for each of the D3D9EMU_VM_LANES vertices or
 * pixels of a block. Program layout: [0, body) is the prologue, run once per draw (constant
 * loads, literals, every computation that depends only on constants); [body, end) runs once per
 * block and must not write the prologue's registers. Each part ends with END.
 *
 * Operand kinds in a signature:
 *   d  destination register          s  source register (float, or a mask: -1 true, 0 false)
 *   f  float literal (its bits)      k  float constant scalar: 4 * register + component
 *   i  integer constant register     b  boolean constant register
 *   n  unsigned immediate            o  signed immediate (two's complement)
 *   t  jump target (word offset of an instruction)
 * Arithmetic follows docs/shader-arithmetic.md (rules R1-R26); csrc/shader_rules.h has the code.
 * Like d3d9types.h this file is a cffi cdef: plain #defines, an enum and declarations only.
 */
#ifndef D3D9EMU_SHADER_VM_H
#define D3D9EMU_SHADER_VM_H
#include <stdint.h>

#define D3D9EMU_VM_LANES 16
#define D3D9EMU_VM_MAX_REGS 8192
#define D3D9EMU_VM_MAX_WORDS 1048576
#define D3D9EMU_VM_MAX_IF_DEPTH 32
#define D3D9EMU_VM_MAX_LOOP_DEPTH 8
/* R27: instructions one vertex or pixel executes at most (D3DCAPS9.MaxVShaderInstructions-
 * Executed / MaxPShaderInstructionsExecuted, the D3D9 minimum for 3_0) */
#define D3D9EMU_VM_MAX_EXECUTED 65535
/* Opcode flag: write only the lanes of the execution mask (inside dynamic flow control). */
#define D3D9EMU_VM_MASKED 256
/* d3d9emu_vm_run options */
#define D3D9EMU_VM_RUN_PORTABLE 1   /* the portable 4-wide instantiation instead of the native one */

enum d3d9emu_vm_op {
    D3D9EMU_VM_NOP,
    D3D9EMU_VM_END,      /* end of the prologue or of the program */
    D3D9EMU_VM_MOV,
    D3D9EMU_VM_MOVI,     /* d = literal (R1) */
    D3D9EMU_VM_LDC,      /* d = c[k / 4].(k % 4); 0 outside the constants (R20) */
    D3D9EMU_VM_LDCL,     /* d = c[aL + n0].(n1) (R20) */
    D3D9EMU_VM_LDCR,     /* d = c[a + n0].(n1), a per lane (from MOVA) (R20) */
    D3D9EMU_VM_LDB,      /* d = boolean constant b as a mask (R22) */
    D3D9EMU_VM_NEG,      /* sign bit flipped (R17) */
    D3D9EMU_VM_ABS,      /* sign bit cleared */
    D3D9EMU_VM_ADD,
    D3D9EMU_VM_SUB,
    D3D9EMU_VM_MUL,      /* legacy multiply (R2) */
    D3D9EMU_VM_MAD,      /* a (x) b + c */
    D3D9EMU_VM_MSUB,     /* a (x) b - c (mad with a negated addend) */
    D3D9EMU_VM_DP2,      /* a0 a1 . b0 b1 (R3) */
    D3D9EMU_VM_DP2ADD,   /* dp2 + c */
    D3D9EMU_VM_DP3,
    D3D9EMU_VM_DP4,
    D3D9EMU_VM_MIN,      /* (R9) */
    D3D9EMU_VM_MAX,
    D3D9EMU_VM_SLT,      /* (R10) */
    D3D9EMU_VM_SGE,
    D3D9EMU_VM_SGN,
    D3D9EMU_VM_CMP,      /* a >= 0 ? b : c */
    D3D9EMU_VM_CND,      /* a > 0.5 ? b : c */
    D3D9EMU_VM_SAT,      /* (R11) */
    D3D9EMU_VM_LRP,      /* a (x) (b - c) + c */
    D3D9EMU_VM_FRC,      /* (R12) */
    D3D9EMU_VM_FLR,      /* floor */
    D3D9EMU_VM_RCP,      /* (R4) */
    D3D9EMU_VM_RSQ,      /* (R5) */
    D3D9EMU_VM_EXP,      /* (R6) */
    D3D9EMU_VM_LOG,      /* (R7) */
    D3D9EMU_VM_POW,      /* (R8) */
    D3D9EMU_VM_NRM3,     /* d0 d1 d2 = a0 a1 a2 normalised (R14) */
    D3D9EMU_VM_NRMF,     /* d = nrm's scale factor of a0 a1 a2 */
    D3D9EMU_VM_CRS,      /* d0 d1 d2 = a0 a1 a2 x b0 b1 b2 (R3) */
    D3D9EMU_VM_SINCOS,   /* d0 = cos, d1 = sin (R13) */
    D3D9EMU_VM_LIT,      /* d0 = lit.y, d1 = lit.z of x, y, w (R15) */
    D3D9EMU_VM_MOVA,     /* d = a0 lanes: round half away from zero (R19) */
    D3D9EMU_VM_MOVAF,    /* d = a0 lanes: floor (vs_1_1) */
    D3D9EMU_VM_SETGT,    /* d = mask a > b (R10) */
    D3D9EMU_VM_SETGE,
    D3D9EMU_VM_SETLT,
    D3D9EMU_VM_SETLE,
    D3D9EMU_VM_SETEQ,
    D3D9EMU_VM_SETNE,
    D3D9EMU_VM_MNOT,     /* mask not */
    D3D9EMU_VM_MAND,     /* mask and */
    D3D9EMU_VM_MOR,      /* mask or */
    D3D9EMU_VM_SEL,      /* d = mask m ? a : b (R23) */
    D3D9EMU_VM_RLD,      /* d = r[n0 + 4 (aL + o)] if aL + o in [0, n1), else 0 */
    D3D9EMU_VM_RST,      /* r[n0 + 4 (aL + o)] = s if aL + o in [0, n1) */
    D3D9EMU_VM_KILL,     /* discard the lanes where s < 0 (R24) */
    D3D9EMU_VM_IF,       /* lanes where mask s; t: the matching ELSE or ENDIF */
    D3D9EMU_VM_IFN,      /* lanes where not mask s */
    D3D9EMU_VM_ELSE,     /* t: the matching ENDIF */
    D3D9EMU_VM_ENDIF,
    D3D9EMU_VM_LOOP,     /* loop aL, i# (R21); t: after the matching ENDLOOP */
    D3D9EMU_VM_REP,      /* rep i# */
    D3D9EMU_VM_ENDLOOP,  /* t: the first instruction of the loop's body */
    D3D9EMU_VM_BRK,      /* the executing lanes leave the innermost loop */
    D3D9EMU_VM_BRKC,     /* the executing lanes where mask s leave it */
    D3D9EMU_VM_JMP,      /* forward jump (uniform flow control) */
    D3D9EMU_VM_JMZ,      /* forward jump when mask s is false (s uniform) */
    D3D9EMU_VM_BUDGET,   /* the executing lanes run n more D3D9 instructions; those that would
                            pass D3D9EMU_VM_MAX_EXECUTED stop here for good (R27) */
    D3D9EMU_VM_OP_COUNT
};

struct d3d9emu_vm_opinfo {
    const char *name;          /* lower case, as the Python assembler spells it */
    const char *operands;      /* signature: one kind letter per operand word */
};

/* The constants a program reads, per draw. */
struct d3d9emu_vm_uniforms {
    const float *f;            /* 4 * nf floats */
    uint32_t nf;
    const int32_t *i;          /* 4 * ni ints */
    uint32_t ni;
    const uint32_t *b;         /* nb booleans */
    uint32_t nb;
};

struct d3d9emu_vm_error {
    uint32_t offset;           /* word offset of the offending instruction */
    char message[160];
};

struct d3d9emu_vm;

/* Signature of opcode op (NULL outside the instruction set). */
const struct d3d9emu_vm_opinfo *d3d9emu_vm_opinfo(uint32_t op);
/* Validate a program and make the VM's own copy of it; NULL (and *err filled) if the program
 * breaks a rule of the instruction set, or without memory (err->offset = -1). */
struct d3d9emu_vm *d3d9emu_vm_new(const uint32_t *code, uint32_t nwords, uint32_t nregs, uint32_t body,
                                  struct d3d9emu_vm_error *err);
void d3d9emu_vm_free(struct d3d9emu_vm *vm);
/* Run a program over n lanes: the prologue once, then the body per block of 16 lanes.
 * inputs[j * n + l] goes to register in_regs[j] for lane l; register out_regs[j] of lane l to
 * outputs[j * n + l]; kill[l] (when kill is not NULL) is 1 for discarded lanes. Returns 0, or
 * -1 for a register index out of range or no memory. */
int d3d9emu_vm_run(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, const float *inputs,
                   uint32_t nin, const uint32_t *in_regs, float *outputs, uint32_t nout,
                   const uint32_t *out_regs, uint32_t n, uint8_t *kill, uint32_t options);
/* Benchmarks: the prologue, then the body nblocks times on one register file (no input or
 * output traffic; the registers start at 0.25 + lane / 64, and each block sees the last one's). */
void d3d9emu_vm_bench(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, uint32_t nblocks,
                      uint32_t options);
/* The vector width in floats of the native and the portable instantiations. */
uint32_t d3d9emu_vm_width(uint32_t options);

#endif
