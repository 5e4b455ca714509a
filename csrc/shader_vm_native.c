/* shader_vm_native.c - the VM's interpreter at the machine's vector width (shader_vm_exec.h). */
#if defined(__AVX512F__)
#define VM_VW 16
#elif defined(__AVX__)
#define VM_VW 8
#else
#define VM_VW 4
#endif
#define VM_EXEC d3d9emu_vm_exec_native
#include "shader_vm_exec.h"

const uint32_t d3d9emu_vm_width_native = VM_VW;
