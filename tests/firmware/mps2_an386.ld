/* QEMU's mps2-an386: 4 MiB of SSRAM at 0 (code, the vector table first)
 * and 4 MiB at 0x20000000 (data, bss, then the stack to the top). */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(fw_reset)
SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(8);
  } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .data : { *(.data*) . = ALIGN(8); } > DATA
  .bss (NOLOAD) : {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > DATA
  end = .;
  /* 64 KiB of stack under the top of DATA */
  fw_stack_top = ORIGIN(DATA) + LENGTH(DATA);
  fw_stack_bottom = fw_stack_top - 0x10000;
}
