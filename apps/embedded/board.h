/* The little a heave firmware needs of its board, for the QEMU MPS2 images (board_qemu.c:
 * semihosting and a CMSDK timer) and for the host build that is their reference
 * (board_host.c: stdio, no counter). C99. */
#ifndef HEAVEKIT_BOARD_H
#define HEAVEKIT_BOARD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

int board_open(const char* path, int for_writing); /* -1 on failure */
long board_read(int handle, void* buffer, size_t bytes); /* bytes read, 0 at the end */
int board_write(int handle, const void* buffer, size_t bytes); /* 0 when all written */
void board_close(int handle);
void board_print(const char* text);
/* Ticks of a free-running 32-bit counter; differences taken modulo 2^32. Under QEMU's
 * -icount the counter is tied to the instruction count. */
unsigned long board_ticks(void);
unsigned long board_calibration_ticks(void); /* the ticks of 2 000 000 instructions; 0 on the host */
size_t board_stack_used_bytes(void);      /* the painted stack's high-water mark; 0 on the host */
void board_exit(int code);

#ifdef __cplusplus
}
#endif

#endif
