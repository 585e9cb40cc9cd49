/* The MPS2 boards under QEMU (mps2-an386: Cortex-M4, mps2-an500: Cortex-M7): reset, the
 * vector table, semihosting for files and text, the CMSDK APB timer 0 as the counter, and
 * a painted stack for its high-water mark. No newlib stdio: its printf alone would be most
 * of the flash this image is to measure. */
#include <stdint.h>
#include <string.h>

#include "board.h"

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_bottom, __stack_top;
extern void __libc_init_array(void);
int main(void);

#define STACK_PAINT 0x57a0c4e1u

/* ARM semihosting: operation in r0, argument block in r1, result in r0 (bkpt 0xab on M-profile). */
static int semihost(int operation, void* argument) {
  register int r0 __asm__("r0") = operation;
  register void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

enum { SYS_OPEN = 0x01, SYS_CLOSE = 0x02, SYS_WRITE0 = 0x04, SYS_WRITE = 0x05, SYS_READ = 0x06, SYS_EXIT = 0x18 };

int board_open(const char* path, int for_writing) {
  uint32_t block[3] = {(uint32_t)(uintptr_t)path, for_writing ? 6u : 1u, (uint32_t)strlen(path)}; /* "wb" / "rb" */
  return semihost(SYS_OPEN, block);
}

long board_read(int handle, void* buffer, size_t bytes) {
  uint32_t block[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)buffer, (uint32_t)bytes};
  return (long)bytes - semihost(SYS_READ, block); /* it returns the bytes not read */
}

int board_write(int handle, const void* buffer, size_t bytes) {
  uint32_t block[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)buffer, (uint32_t)bytes};
  return semihost(SYS_WRITE, block);
}

void board_close(int handle) {
  uint32_t block[1] = {(uint32_t)handle};
  semihost(SYS_CLOSE, block);
}

void board_print(const char* text) { semihost(SYS_WRITE0, (void*)text); }

void board_exit(int code) {
  /* On AArch32 r1 is the reason itself: ApplicationExit makes QEMU exit 0, any other 1. */
  semihost(SYS_EXIT, (void*)(uintptr_t)(code == 0 ? 0x20026u : 0x20023u));
  for (;;) {
  }
}

/* CMSDK APB timer 0: a 32-bit down-counter at the peripheral clock (25 MHz on both boards). */
#define TIMER0_CTRL (*(volatile uint32_t*)0x40000000u)
#define TIMER0_VALUE (*(volatile uint32_t*)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t*)0x40000008u)

unsigned long board_ticks(void) { return 0xffffffffu - TIMER0_VALUE; }

/* Under QEMU's -icount each instruction is a fixed step of virtual time, which the timer
 * counts: the ratio is measured here, on a loop of exactly 2 000 000 instructions (one
 * subs and one bne a turn), rather than trusted from the board's nominal clocks. */
unsigned long board_calibration_ticks(void) {
  register uint32_t turns __asm__("r0") = 1000000u;
  const unsigned long t0 = board_ticks();
  __asm__ volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(turns) : : "cc");
  return board_ticks() - t0;
}

size_t board_stack_used_bytes(void) {
  const uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == STACK_PAINT) ++p;
  return (size_t)((const char*)&__stack_top - (const char*)p);
}

void Reset_Handler(void) {
  uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  {
    /* Paint the stack below the current frame (a few words of margin). */
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t* p = &__stack_bottom; (uintptr_t)p < sp - 64u; ++p) *p = STACK_PAINT;
  }
#if defined(__ARM_FP)
  (*(volatile uint32_t*)0xE000ED88u) |= 0xFu << 20; /* CPACR: CP10 and CP11 full access */
  __asm__ volatile("dsb\n isb");
#endif
  TIMER0_RELOAD = 0xffffffffu;
  TIMER0_VALUE = 0xffffffffu;
  TIMER0_CTRL = 1u;
  __libc_init_array();
  board_exit(main());
}

static void Default_Handler(void) {
  board_print("heavekit firmware: fault\n");
  board_exit(3);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, Reset_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, 0, 0, 0, 0, Default_Handler, Default_Handler, 0, Default_Handler, Default_Handler};

/* newlib's libm may set errno through the reentrancy structure; nothing else of its
 * system layer is used, so these stubs are never reached. */
void _exit(int code) { board_exit(code); }
/* -nostartfiles leaves out crti.o's _init and _fini, which __libc_init_array calls. */
void _init(void) {}
void _fini(void) {}
