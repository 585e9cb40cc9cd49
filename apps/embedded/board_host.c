/* The host build of the firmware (the reference its QEMU runs are compared with): stdio. */
#include <stdio.h>
#include <stdlib.h>

#include "board.h"

static FILE* files[8];

int board_open(const char* path, int for_writing) {
  for (int i = 0; i < 8; ++i)
    if (!files[i]) {
      files[i] = fopen(path, for_writing ? "wb" : "rb");
      return files[i] ? i : -1;
    }
  return -1;
}
long board_read(int handle, void* buffer, size_t bytes) { return (long)fread(buffer, 1, bytes, files[handle]); }
int board_write(int handle, const void* buffer, size_t bytes) {
  return fwrite(buffer, 1, bytes, files[handle]) == bytes ? 0 : -1;
}
void board_close(int handle) {
  fclose(files[handle]);
  files[handle] = NULL;
}
void board_print(const char* text) { fputs(text, stdout); }
unsigned long board_ticks(void) { return 0; }
unsigned long board_calibration_ticks(void) { return 0; }
size_t board_stack_used_bytes(void) { return 0; }
void board_exit(int code) { exit(code); }
