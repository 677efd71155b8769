/* SPDX-License-Identifier: Apache-2.0 */
/* Start-up for the bare-metal bench image on QEMU mps2-an386 (Cortex-M4 with FPU):
 * the vector table, the FPU enable the reset handler must do before any float
 * instruction, then newlib's crt0 (_start: semihosting heap/stack, .bss, main, exit).
 * A fault reports itself over semihosting and ends QEMU with a failing status. */
#include <stdint.h>

extern uint32_t __StackTop;
extern void _start(void);

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SEMIHOST_SYS_WRITE0 0x04u
#define SEMIHOST_SYS_EXIT 0x18u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

static void semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}

void Reset_Handler(void);
void Fault_Handler(void);

__attribute__((noreturn)) void Reset_Handler(void)
{
    SCB_CPACR |= 0xFu << 20; /* CP10 and CP11 (the FPU): full access */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    _start();
    for (;;) {
    }
}

__attribute__((noreturn)) void Fault_Handler(void)
{
    semihost(SEMIHOST_SYS_WRITE0, "lcp_m4_bench: fault exception (hard fault, memory, bus or usage)\n");
    semihost(SEMIHOST_SYS_EXIT, (const void *)(uintptr_t)ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}

/* Initial stack pointer, reset, then NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".isr_vector"), used)) const uintptr_t g_vectors[8] = {
    (uintptr_t)&__StackTop, (uintptr_t)Reset_Handler, (uintptr_t)Fault_Handler, (uintptr_t)Fault_Handler,
    (uintptr_t)Fault_Handler, (uintptr_t)Fault_Handler, (uintptr_t)Fault_Handler, 0u,
};
