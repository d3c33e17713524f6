#include "connection_policy.hpp"

#include <algorithm>

namespace bikesim::ipc::detail {

Admission ConnectionPolicy::admit(std::int64_t uid, Clock::time_point now) {
  Admission a;
  a.slot.uid = uid;
  a.slot.id = next_id_++;
  a.slot.deadline = now + limits_.idle_timeout;
  const auto it = per_uid_.find(uid);
  const std::size_t of_uid = it == per_uid_.end() ? 0 : it->second;
  if (regular_ < limits_.max_clients && of_uid < limits_.max_per_uid) {
    a.slot.kind = SlotKind::kRegular;
    ++regular_;
    ++per_uid_[uid];
    return a;
  }
  a.slot.kind = SlotKind::kProbation;
  if (limits_.probation_slots == 0) {
    a.evict_id = a.slot.id;  // no probation at all: the newcomer itself is refused
    return a;
  }
  if (probation_.size() >= limits_.probation_slots) {
    a.evict_id = probation_victim();
    std::erase_if(probation_, [&](const Probationer& p) { return p.id == *a.evict_id; });
  }
  probation_.push_back({a.slot.id, uid});
  return a;
}

// The oldest probation connection of the uid that holds the most of them: a user flooding the socket evicts
// its own connections before anyone else's.
std::uint64_t ConnectionPolicy::probation_victim() const {
  std::map<std::int64_t, std::size_t> count;
  for (const auto& p : probation_) ++count[p.uid];
  std::size_t most = 0;
  for (const auto& [uid, n] : count) most = std::max(most, n);
  for (const auto& p : probation_)  // oldest first
    if (count[p.uid] == most) return p.id;
  return probation_.front().id;
}

void ConnectionPolicy::release(const Slot& slot) {
  if (slot.kind == SlotKind::kProbation) {
    std::erase_if(probation_, [&](const Probationer& p) { return p.id == slot.id; });
    return;
  }
  const auto it = per_uid_.find(slot.uid);
  if (it == per_uid_.end() || regular_ == 0) return;  // not ours (released twice): nothing to undo
  --regular_;
  if (--it->second == 0) per_uid_.erase(it);
}

void ConnectionPolicy::on_request(Slot& slot, Clock::time_point now) const {
  if (slot.kind == SlotKind::kRegular) slot.deadline = now + limits_.idle_timeout;
}

bool ConnectionPolicy::allowed_on_probation(bool is_status, CommandKind kind) {
  return is_status || kind == CommandKind::kShutdown || kind == CommandKind::kPause;
}

}  // namespace bikesim::ipc::detail
