/* QEMU mps2-an386 (Arm AN386: Cortex-M4 on the MPS2 board), see QEMU's
 * hw/arm/mps2.c: SSRAM1 (4 MiB) at 0x0000_0000 holds the image and the
 * vector table, SSRAM2/3 (4 MiB) at 0x2000_0000 is data RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
