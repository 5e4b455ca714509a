/* shader_vm_internal.h - what the VM's C files share (not seen by Python). */
#ifndef D3D9EMU_SHADER_VM_INTERNAL_H
#define D3D9EMU_SHADER_VM_INTERNAL_H
#include <stdint.h>
#include "shader_vm.h"

/* Name and operand signature of every opcode (the numbers are the enum of shader_vm.h); an
 * instruction is 1 + strlen(signature) words, VM_LEN_op. */
#define VM_OPS(X) \
    X(NOP, "nop", "") \
    X(END, "end", "") \
    X(MOV, "mov", "ds") \
    X(MOVI, "movi", "df") \
    X(LDC, "ldc", "dk") \
    X(LDCL, "ldcl", "dnn") \
    X(LDCR, "ldcr", "dsnn") \
    X(LDB, "ldb", "db") \
    X(NEG, "neg", "ds") \
    X(ABS, "abs", "ds") \
    X(ADD, "add", "dss") \
    X(SUB, "sub", "dss") \
    X(MUL, "mul", "dss") \
    X(MAD, "mad", "dsss") \
    X(MSUB, "msub", "dsss") \
    X(DP2, "dp2", "dssss") \
    X(DP2ADD, "dp2add", "dsssss") \
    X(DP3, "dp3", "dssssss") \
    X(DP4, "dp4", "dssssssss") \
    X(MIN, "min", "dss") \
    X(MAX, "max", "dss") \
    X(SLT, "slt", "dss") \
    X(SGE, "sge", "dss") \
    X(SGN, "sgn", "ds") \
    X(CMP, "cmp", "dsss") \
    X(CND, "cnd", "dsss") \
    X(SAT, "sat", "ds") \
    X(LRP, "lrp", "dsss") \
    X(FRC, "frc", "ds") \
    X(FLR, "flr", "ds") \
    X(RCP, "rcp", "ds") \
    X(RSQ, "rsq", "ds") \
    X(EXP, "exp", "ds") \
    X(LOG, "log", "ds") \
    X(POW, "pow", "dss") \
    X(NRM3, "nrm3", "dddsss") \
    X(NRMF, "nrmf", "dsss") \
    X(CRS, "crs", "dddssssss") \
    X(SINCOS, "sincos", "dds") \
    X(LIT, "lit", "ddsss") \
    X(MOVA, "mova", "ds") \
    X(MOVAF, "movaf", "ds") \
    X(SETGT, "setgt", "dss") \
    X(SETGE, "setge", "dss") \
    X(SETLT, "setlt", "dss") \
    X(SETLE, "setle", "dss") \
    X(SETEQ, "seteq", "dss") \
    X(SETNE, "setne", "dss") \
    X(MNOT, "mnot", "ds") \
    X(MAND, "mand", "dss") \
    X(MOR, "mor", "dss") \
    X(SEL, "sel", "dsss") \
    X(RLD, "rld", "dnno") \
    X(RST, "rst", "nnos") \
    X(KILL, "kill", "s") \
    X(IF, "if", "st") \
    X(IFN, "ifn", "st") \
    X(ELSE, "else", "t") \
    X(ENDIF, "endif", "") \
    X(LOOP, "loop", "it") \
    X(REP, "rep", "it") \
    X(ENDLOOP, "endloop", "t") \
    X(BRK, "brk", "") \
    X(BRKC, "brkc", "s") \
    X(JMP, "jmp", "t") \
    X(JMZ, "jmz", "st") \
    X(BUDGET, "budget", "n")

#define VM_LEN_ENUM(op, name, sig) VM_LEN_##op = sizeof(sig),
enum vm_len { VM_OPS(VM_LEN_ENUM) };

/* A validated program (shader_vm.c owns the copy of the code). */
struct d3d9emu_vm {
    uint32_t *code;
    uint32_t nwords;
    uint32_t nregs;
    uint32_t body;             /* first word of the per-block part */
};

/* Denormal results flushed by the FPU (x86 FTZ/DAZ, AArch64 FZ) while the VM runs; elsewhere
 * every result is flushed in software (shader_vm_exec.h). */
#if defined(__x86_64__) || defined(__i386__) || defined(__aarch64__)
#define VM_HARD_FTZ 1
#else
#define VM_HARD_FTZ 0
#endif

/* Run the program from word pc to its END on one block: live has a bit per lane that holds a
 * vertex or pixel; *kill gets the bits of the lanes KILL discarded. The FPU mode is the
 * caller's (vm_fp_enter). One function per instantiation. */
typedef void (*vm_exec_fn)(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, float *regs,
                           uint32_t pc, uint32_t live, uint32_t *kill);
void d3d9emu_vm_exec_native(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, float *regs,
                            uint32_t pc, uint32_t live, uint32_t *kill);
void d3d9emu_vm_exec_portable(const struct d3d9emu_vm *vm, const struct d3d9emu_vm_uniforms *u, float *regs,
                              uint32_t pc, uint32_t live, uint32_t *kill);
extern const uint32_t d3d9emu_vm_width_native, d3d9emu_vm_width_portable;

/* The FPU mode the VM needs (R1), set around a batch of blocks and restored after. */
uint32_t vm_fp_enter(void);
void vm_fp_leave(uint32_t saved);

#endif
