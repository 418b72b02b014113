/* QEMU mps2-an386 (Arm AN386: Cortex-M4 on the MPS2 board), the memory map
 * of the Rust firmware's memory.x (examples/firmware-cortex-m4): SSRAM1
 * (4 MiB) at 0x0000_0000 holds the image and the vector table, SSRAM2/3
 * (4 MiB) at 0x2000_0000 is data RAM. The stack grows down from the top of
 * RAM; the RAM between the end of .bss and the stack is painted by main.c
 * for the high-water mark. No heap. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(reset_handler)

__stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .vectors ORIGIN(FLASH) :
  {
    KEEP(*(.vectors))
  } > FLASH

  .text :
  {
    *(.text .text.*)
  } > FLASH

  .rodata : ALIGN(4)
  {
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables: referenced by nothing here (no C++ exceptions, Rust
   * panics abort), kept apart so that .text + .rodata is the code. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  /DISCARD/ : { *(.comment) *(.note*) }
}
