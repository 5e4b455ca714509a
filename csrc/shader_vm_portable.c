/* shader_vm_portable.c - the VM's interpreter at 4 floats per vector, the portable twin of
 * shader_vm_native.c: the same source, the same bits (tests compare the two). */
#define VM_VW 4
#define VM_EXEC d3d9emu_vm_exec_portable
#include "shader_vm_exec.h"

const uint32_t d3d9emu_vm_width_portable = VM_VW;
