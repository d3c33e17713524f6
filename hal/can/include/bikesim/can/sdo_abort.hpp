#pragma once
// SDO abort codes of CiA 301 (table 22 of v4.2) with their names.
#include <cstdint>

namespace bikesim::can {

enum SdoAbortCode : std::uint32_t {
  kSdoAbortToggleBit = 0x05030000,
  kSdoAbortTimeout = 0x05040000,
  kSdoAbortCommandSpecifier = 0x05040001,
  kSdoAbortBlockSize = 0x05040002,
  kSdoAbortSequenceNumber = 0x05040003,
  kSdoAbortCrc = 0x05040004,
  kSdoAbortOutOfMemory = 0x05040005,
  kSdoAbortUnsupportedAccess = 0x06010000,
  kSdoAbortWriteOnly = 0x06010001,
  kSdoAbortReadOnly = 0x06010002,
  kSdoAbortNoObject = 0x06020000,
  kSdoAbortNotMappable = 0x06040041,
  kSdoAbortPdoLength = 0x06040042,
  kSdoAbortParamIncompatible = 0x06040043,
  kSdoAbortInternalIncompatible = 0x06040047,
  kSdoAbortHardware = 0x06060000,
  kSdoAbortLengthMismatch = 0x06070010,
  kSdoAbortLengthTooHigh = 0x06070012,
  kSdoAbortLengthTooLow = 0x06070013,
  kSdoAbortNoSubIndex = 0x06090011,
  kSdoAbortInvalidValue = 0x06090030,
  kSdoAbortValueTooHigh = 0x06090031,
  kSdoAbortValueTooLow = 0x06090032,
  kSdoAbortMaxLessThanMin = 0x06090036,
  kSdoAbortNoResource = 0x060A0023,
  kSdoAbortGeneral = 0x08000000,
  kSdoAbortDataTransfer = 0x08000020,
  kSdoAbortLocalControl = 0x08000021,
  kSdoAbortDeviceState = 0x08000022,
  kSdoAbortNoDictionary = 0x08000023,
  kSdoAbortNoData = 0x08000024,
};

// The CiA 301 name of an abort code, or "unknown SDO abort code" for one outside the table.
const char* sdo_abort_name(std::uint32_t code);
bool sdo_abort_known(std::uint32_t code);

}  // namespace bikesim::can
