#pragma once
// The mapping of one state ring file, owned by one StateRingReader or StateRingWriter (their member; not an
// API of its own): the address range, its entry in the process-wide SIGBUS guard (ipc/src/mapping_guard.hpp)
// and the file it maps (path, inode, device). Move-only. reset() and the destructor unguard and unmap it; a
// writer's mapping first marks the ring closed (writer_closed) and, when asked to, removes the file if the
// path still names it.
#include <cstddef>
#include <cstdint>
#include <string>

namespace bikesim::ipc::detail {

enum class RingOwner : std::uint8_t {
  kReader,           // read-only mapping
  kWriter,           // marks writer_closed on reset
  kWriterUnlinking,  // and then unlinks the file if it is still ours
};

struct RingFileId {
  std::uint64_t inode = 0;
  std::uint64_t device = 0;
};

class RingMapping {
 public:
  RingMapping() = default;
  // Takes ownership of [address, address + size) (mmap'ed from the file at `path`) and guards it.
  RingMapping(std::string path, void* address, std::size_t size, RingFileId file, RingOwner owner) noexcept;
  RingMapping(RingMapping&& other) noexcept;
  RingMapping& operator=(RingMapping&& other) noexcept;
  RingMapping(const RingMapping&) = delete;
  RingMapping& operator=(const RingMapping&) = delete;
  ~RingMapping() { reset(); }

  void reset() noexcept;

  [[nodiscard]] void* address() const noexcept { return address_; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] RingFileId file() const noexcept { return file_; }
  // The path still names the mapped file (lstat: not RT).
  [[nodiscard]] bool path_names_file() const noexcept;
  // After the writer mapped a new file over the same range (MAP_FIXED): its identity, and the guard re-armed.
  void replaced_file(RingFileId file) noexcept;
  // The SIGBUS guard saw the file truncated under the mapping (RT-safe).
  [[nodiscard]] bool lost() const noexcept;

 private:
  std::string path_;
  void* address_ = nullptr;
  std::size_t size_ = 0;
  RingFileId file_;
  RingOwner owner_ = RingOwner::kReader;
  int guard_ = -1;
};

}  // namespace bikesim::ipc::detail
