/* QEMU's mps2-an386 (Cortex-M4F): code at 0, RAM at 0x2000_0000. The vector table holds the
   initial stack pointer (the top of RAM) and the reset vector; nothing else is needed, since
   the program has no interrupts and no initialised or zeroed statics (asserted below). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(_start);
SECTIONS
{
  .vector_table ORIGIN(FLASH) :
  {
    LONG(ORIGIN(RAM) + LENGTH(RAM));
    KEEP(*(.vector_table.reset_vector));
  } > FLASH
  .text : { *(.text .text.*); } > FLASH
  .rodata : { *(.rodata .rodata.*); } > FLASH
  .data : { *(.data .data.*); } > RAM
  .bss (NOLOAD) : { *(.bss .bss.*); } > RAM
  /DISCARD/ : { *(.ARM.exidx .ARM.exidx.*); }
}
ASSERT(SIZEOF(.data) == 0 && SIZEOF(.bss) == 0, "statics would need start-up code");
