// The SAMD21's watchdog and flash row at register level (Samd21.h). Register offsets and bit
// positions from the SAM D21 data sheet (Microchip DS40001882): GCLK §15.8, WDT §18.8,
// NVMCTRL §22.8. Compiled only for the board (ARDUINO_ARCH_SAMD); the host's shim has its own.
#if defined(ARDUINO_ARCH_SAMD)

#include "Samd21.h"

namespace motobalance {
namespace firmware {
namespace samd21 {

namespace {

template <class T>
volatile T& reg(uint32_t address) {
  return *reinterpret_cast<volatile T*>(address);
}

// GCLK at 0x40000C00: STATUS (8 bit, SYNCBUSY bit 7), CLKCTRL (16 bit), GENCTRL, GENDIV (32 bit).
const uint32_t kGclk = 0x40000C00UL;
volatile uint8_t& gclk_status() { return reg<uint8_t>(kGclk + 0x01); }
volatile uint16_t& gclk_clkctrl() { return reg<uint16_t>(kGclk + 0x02); }
volatile uint32_t& gclk_genctrl() { return reg<uint32_t>(kGclk + 0x04); }
volatile uint32_t& gclk_gendiv() { return reg<uint32_t>(kGclk + 0x08); }
void gclk_sync() {
  while (gclk_status() & 0x80u) {
  }
}

// WDT at 0x40001000: CTRL (ENABLE bit 1, WEN bit 2, ALWAYSON bit 7), CONFIG (PER bits 3:0),
// EWCTRL, INTENCLR, STATUS (SYNCBUSY bit 7), CLEAR (write 0xA5).
const uint32_t kWdt = 0x40001000UL;
volatile uint8_t& wdt_ctrl() { return reg<uint8_t>(kWdt + 0x00); }
volatile uint8_t& wdt_config() { return reg<uint8_t>(kWdt + 0x01); }
volatile uint8_t& wdt_intenclr() { return reg<uint8_t>(kWdt + 0x04); }
volatile uint8_t& wdt_status() { return reg<uint8_t>(kWdt + 0x07); }
volatile uint8_t& wdt_clear() { return reg<uint8_t>(kWdt + 0x08); }
void wdt_sync() {
  while (wdt_status() & 0x80u) {
  }
}

// NVMCTRL at 0x41004000: CTRLA (16 bit, CMDEX key 0xA5 in bits 15:8, CMD bits 6:0), CTRLB
// (MANW bit 7), INTFLAG (READY bit 0, ERROR bit 1), STATUS (16 bit), ADDR (16-bit word address).
const uint32_t kNvm = 0x41004000UL;
volatile uint16_t& nvm_ctrla() { return reg<uint16_t>(kNvm + 0x00); }
volatile uint32_t& nvm_ctrlb() { return reg<uint32_t>(kNvm + 0x04); }
volatile uint8_t& nvm_intflag() { return reg<uint8_t>(kNvm + 0x14); }
volatile uint16_t& nvm_status() { return reg<uint16_t>(kNvm + 0x18); }
volatile uint32_t& nvm_addr() { return reg<uint32_t>(kNvm + 0x1C); }
const uint16_t kCmdErase = 0xA502;        // ER: erase row
const uint16_t kCmdWritePage = 0xA504;    // WP: write page
const uint16_t kCmdClearBuffer = 0xA544;  // PBC: page buffer clear
const uint32_t kPageBytes = 64;
bool nvm_command(uint16_t cmd) {
  while (!(nvm_intflag() & 0x01u)) {
  }
  nvm_status() = 0x001Eu;  // clear the previous errors (PROGE, LOCKE, NVME)
  nvm_ctrla() = cmd;
  while (!(nvm_intflag() & 0x01u)) {
  }
  return (nvm_status() & 0x001Cu) == 0;
}

// The reserved row: a row-aligned const array, which the linker puts in flash (.rodata; a
// `const volatile` one would go to RAM's .data). It is read through a volatile pointer so that
// the compiler cannot fold its initial zeros into the reads.
__attribute__((aligned(256), used)) const uint8_t storage_row[kFlashRowBytes] = {};
const volatile uint8_t* row() { return reinterpret_cast<const volatile uint8_t*>(storage_row); }

}  // namespace

void watchdog_enable(uint8_t period_code) {
  if (period_code > 11) period_code = 11;
  // Generator 2 from OSCULP32K (source 0x03) divided by 2^(DIV+1) = 32 (DIVSEL): 1.024 kHz.
  gclk_gendiv() = (uint32_t(4) << 8) | 2u;
  gclk_sync();
  gclk_genctrl() = (uint32_t(1) << 20) | (uint32_t(1) << 16) | (uint32_t(0x03) << 8) | 2u;
  gclk_sync();
  // The WDT's clock (generic clock id 0x03) from generator 2, enabled (CLKEN bit 14).
  gclk_clkctrl() = uint16_t((1u << 14) | (2u << 8) | 0x03u);
  gclk_sync();
  wdt_ctrl() = 0;  // disable before configuring (CONFIG is enable-protected)
  wdt_sync();
  wdt_intenclr() = 0x01u;  // no early warning
  wdt_config() = uint8_t(period_code & 0x0Fu);
  wdt_ctrl() = 0x02u;  // ENABLE, normal mode (no window)
  wdt_sync();
}

void watchdog_feed() {
  // A CLEAR write while the previous one is still synchronising would stall the bus: skip it,
  // the previous feed is only a few clock cycles old.
  if (wdt_status() & 0x80u) return;
  wdt_clear() = 0xA5u;
}

void watchdog_disable() {
  wdt_ctrl() = 0;
  wdt_sync();
}

void flash_read(uint8_t* out, uint32_t n) {
  if (n > kFlashRowBytes) n = kFlashRowBytes;
  for (uint32_t i = 0; i < n; ++i) out[i] = row()[i];
}

bool flash_write(const uint8_t* data, uint32_t n) {
  if (n > kFlashRowBytes) return false;
  const uint32_t base = uint32_t(reinterpret_cast<uintptr_t>(row()));
  const uint32_t ctrlb = nvm_ctrlb();
  nvm_ctrlb() = ctrlb | 0x80u;  // MANW: pages are written by the WP command only
  nvm_addr() = base / 2;        // ADDR counts 16-bit words
  bool ok = nvm_command(kCmdErase);
  for (uint32_t page = 0; ok && page * kPageBytes < n; ++page) {
    ok = nvm_command(kCmdClearBuffer);
    // The page buffer takes 32-bit writes at the page's flash addresses.
    volatile uint32_t* dst = reinterpret_cast<volatile uint32_t*>(base + page * kPageBytes);
    for (uint32_t w = 0; w < kPageBytes / 4; ++w) {
      uint32_t word = 0xFFFFFFFFUL;
      for (uint32_t b = 0; b < 4; ++b) {
        const uint32_t i = page * kPageBytes + w * 4 + b;
        const uint32_t byte = i < n ? data[i] : 0xFFu;
        word = (word & ~(uint32_t(0xFF) << (8 * b))) | (byte << (8 * b));
      }
      dst[w] = word;
    }
    nvm_addr() = (base + page * kPageBytes) / 2;
    if (ok) ok = nvm_command(kCmdWritePage);
  }
  nvm_ctrlb() = ctrlb;
  return ok;
}

}  // namespace samd21
}  // namespace firmware
}  // namespace motobalance

#endif  // ARDUINO_ARCH_SAMD
