#include "bikesim/ipc/ring_mapping.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <utility>

#include "bikesim/ipc/ring_layout.hpp"
#include "mapping_guard.hpp"

namespace bikesim::ipc::detail {

RingMapping::RingMapping(std::string path, void* address, std::size_t size, RingFileId file,
                         RingOwner owner) noexcept
    : path_(std::move(path)),
      address_(address),
      size_(size),
      file_(file),
      owner_(owner),
      guard_(MappingGuard::guard(address, size, owner != RingOwner::kReader)) {}

RingMapping::RingMapping(RingMapping&& other) noexcept { *this = std::move(other); }

RingMapping& RingMapping::operator=(RingMapping&& other) noexcept {
  if (this != &other) {
    reset();
    path_ = std::move(other.path_);
    address_ = std::exchange(other.address_, nullptr);
    size_ = std::exchange(other.size_, 0);
    file_ = other.file_;
    owner_ = other.owner_;
    guard_ = std::exchange(other.guard_, -1);
  }
  return *this;
}

bool RingMapping::path_names_file() const noexcept {
  struct stat st {};
  return lstat(path_.c_str(), &st) == 0 && st.st_ino == file_.inode && st.st_dev == file_.device;
}

void RingMapping::reset() noexcept {
  if (address_ == nullptr) return;
  if (owner_ != RingOwner::kReader) {
    static_cast<RingHeader*>(address_)->writer_closed.store(1, std::memory_order_release);
    // Only remove the file if it is still ours (never someone else's new ring).
    if (owner_ == RingOwner::kWriterUnlinking && path_names_file()) unlink(path_.c_str());
  }
  MappingGuard::unguard(guard_);
  guard_ = -1;
  munmap(address_, size_);
  address_ = nullptr;
  size_ = 0;
}

void RingMapping::replaced_file(RingFileId file) noexcept {
  file_ = file;
  MappingGuard::clear_lost(guard_);
}

bool RingMapping::lost() const noexcept { return MappingGuard::lost(guard_); }

}  // namespace bikesim::ipc::detail
