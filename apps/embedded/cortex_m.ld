/* Cortex-M image for the MPS2 boards under QEMU. FLASH_BYTES and RAM_BYTES are set on the
 * link line (-Wl,--defsym): the part's sizes, so an image that does not fit fails to link.
 * Code and constants from 0x0 (SSRAM1 on MPS2, the part's flash), data from 0x20000000. */
ENTRY(Reset_Handler)
/* 24 kB: heavekit_init's power-on model (power_on_estimate.h) takes 18 kB of it once; the
 * sample path 3.5 kB. embedded.sh fails an image whose high-water mark reaches the end. */
STACK_BYTES = DEFINED(STACK_BYTES) ? STACK_BYTES : 24576;
MEMORY {
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = FLASH_BYTES
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = RAM_BYTES
}
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    __fini_array_start = .; KEEP(*(.fini_array)) __fini_array_end = .;
  } > FLASH
  .rodata : { *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  __data_load = LOADADDR(.data);
  .data : { __data_start = .; *(.data*) . = ALIGN(4); __data_end = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { __bss_start = .; *(.bss*) *(COMMON) . = ALIGN(8); __bss_end = .; } > RAM
  .stack (NOLOAD) : { __stack_bottom = .; . += STACK_BYTES; __stack_top = .; } > RAM
  /DISCARD/ : { *(.ARM.attributes.*) }
}
