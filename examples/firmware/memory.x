/* QEMU mps2-an386: 4 MB of code memory at 0x00000000 and 4 MB of data memory at 0x20000000. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
