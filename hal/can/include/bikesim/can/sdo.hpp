#pragma once
// Expedited and segmented SDO (CiA 301 7.2.4): frame layout shared by the client (master) and the server
// (the emulator).
#include <cstdint>

#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

// Command specifiers in the top 3 bits of byte 0.
namespace sdo {
inline constexpr std::uint8_t kCcsDownloadSegment = 0;
inline constexpr std::uint8_t kCcsInitiateDownload = 1;
inline constexpr std::uint8_t kCcsInitiateUpload = 2;
inline constexpr std::uint8_t kCcsUploadSegment = 3;
inline constexpr std::uint8_t kCsAbort = 4;
inline constexpr std::uint8_t kScsUploadSegment = 0;
inline constexpr std::uint8_t kScsDownloadSegment = 1;
inline constexpr std::uint8_t kScsInitiateUpload = 2;
inline constexpr std::uint8_t kScsInitiateDownload = 3;

constexpr std::uint8_t command_specifier(const CanFrame& f) {
  return static_cast<std::uint8_t>(f.data[0] >> 5);
}
constexpr std::uint16_t frame_index(const CanFrame& f) {
  return static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
}
constexpr std::uint8_t frame_sub(const CanFrame& f) { return f.data[3]; }
constexpr std::uint32_t frame_u32(const CanFrame& f) {
  return std::uint32_t{f.data[4]} | (std::uint32_t{f.data[5]} << 8) | (std::uint32_t{f.data[6]} << 16) |
         (std::uint32_t{f.data[7]} << 24);
}
CanFrame make_abort(std::uint32_t cob, std::uint16_t index, std::uint8_t sub, std::uint32_t code);
}  // namespace sdo

// The largest object this implementation transfers (device name strings, configuration blobs).
inline constexpr std::uint32_t kSdoMaxBytes = 256;

}  // namespace bikesim::can
