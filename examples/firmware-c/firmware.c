/* The velocity-output firmware on a Cortex-M7 (QEMU's mps2-an500; the TurtleBot3's OpenCR is an
 * STM32F746): SysTick interrupts at the scenario's control rate, and each interrupt reads the
 * encoders, runs waylay's control step (the static library for thumbv7em-none-eabihf) and sends
 * the wheel-speed command to the servos, here the servo plant stepped on the device. At the end
 * it prints the summary as exact bits, the instructions one control step took (the worst and
 * the mean, from SysTick: 40 instructions a count under QEMU's -icount shift=0 and the 25 MHz
 * clock), and exits through semihosting. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "burger.h"
#include "scenario.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CPACR (*(volatile uint32_t *)0xE000ED88u)
#define CLOCK_HZ 25000000u
#define INSTRUCTIONS_PER_COUNT 40u

extern void initialise_monitor_handles(void);

static Burger robot;
static volatile uint32_t done;
static uint32_t worst_counts, total_counts;

void SysTick_Handler(void) {
    if (done) return;
    const uint32_t start = SYST_CVR;
    burger_control_tick(&robot);
    const uint32_t end = SYST_CVR;
    /* SysTick counts down; a step is far shorter than a period, so it never wraps here. */
    const uint32_t used = start - end;
    total_counts += used;
    if (used > worst_counts) worst_counts = used;
    burger_advance(&robot);
    if (robot.ticks >= SCENARIO_TICKS) done = 1;
}

#define PAINT 0xDEADBEEFu
#define PAINTED_BYTES (16u * 1024u)

/* Paints the free stack below this frame, so that stack_used() finds how deep the interrupts
 * went (they run on the same main stack). */
static uint32_t *paint_stack(void) {
    uint32_t *sp = (uint32_t *)__builtin_frame_address(0);
    uint32_t *bottom = sp - PAINTED_BYTES / 4;
    for (volatile uint32_t *p = bottom; p < sp - 64; p++) *p = PAINT;
    return bottom;
}

static uint32_t stack_used(const uint32_t *bottom) {
    const uint32_t *sp = (const uint32_t *)__builtin_frame_address(0);
    const volatile uint32_t *p = bottom;
    while (p < sp - 64 && *p == PAINT) p++;
    return (uint32_t)((const char *)sp - (const char *)p);
}

int main(void) {
    initialise_monitor_handles();
    if (burger_init(&robot)) {
        printf("the ABI refused the scenario\n");
        exit(1);
    }
    uint32_t *painted = paint_stack();
    const float rate = 1.0f / (SCENARIO_DT * (float)SCENARIO_CONTROL_EVERY);
    SYST_RVR = (uint32_t)((float)CLOCK_HZ / rate + 0.5f) - 1u;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* the processor clock, the interrupt, on */
    while (!done) __asm volatile("wfi");
    SYST_CSR = 0;
    /* Before any printf, which has a deep stack of its own. */
    const uint32_t stack = stack_used(painted);
    printf("summary\n");
    burger_summary(&robot, printf);
    printf("step_instructions_worst %lu\n", (unsigned long)(worst_counts * INSTRUCTIONS_PER_COUNT));
    printf("step_instructions_mean %lu\n",
           (unsigned long)((uint64_t)total_counts * INSTRUCTIONS_PER_COUNT / SCENARIO_TICKS));
    printf("interrupt_stack_bytes %lu\n", (unsigned long)stack);
    printf("tracker_bytes %lu\n", (unsigned long)sizeof(WaylayTracker));
    exit(0);
}

/* The start-up: the vector table, the reset handler (data, bss, the FPU), default handlers. */
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

void Reset_Handler(void) {
    uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    CPACR |= 0xFu << 20; /* CP10 and CP11: the FPU, full access */
    __asm volatile("dsb\n\tisb");
    main();
    for (;;) {
    }
}

static void Fault_Handler(void) {
    printf("fault\n");
    exit(2);
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, 0, 0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, SysTick_Handler,
};
