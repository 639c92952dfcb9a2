#include "robot_agent/sharing/support_ledger.h"

#include <algorithm>

namespace murmur::sharing {
SupportLedger::Entry& SupportLedger::Contributions::slot(std::uint16_t robot, bool& inserted) {
  auto less = [](const Entry& e, std::uint16_t r) { return e.first < r; };
  if (heap_.empty()) {
    Entry* first = inline_.data();
    Entry* last = first + n_;
    Entry* it = std::lower_bound(first, last, robot, less);
    inserted = it == last || it->first != robot;
    if (!inserted) return *it;
    if (n_ < inline_.size()) {
      std::move_backward(it, last, last + 1);
      *it = {robot, 0.0F};
      ++n_;
      return *it;
    }
    heap_.assign(first, last);  // spill: from now on the heap holds them all
  }
  auto it = std::lower_bound(heap_.begin(), heap_.end(), robot, less);
  inserted = it == heap_.end() || it->first != robot;
  if (inserted) it = heap_.insert(it, {robot, 0.0F});
  return *it;
}

StoreDigest& SupportLedger::digestSlot(std::uint16_t robot) {
  for (auto& [r, d] : digests_)
    if (r == robot) return d;
  digests_.emplace_back(robot, StoreDigest{});
  return digests_.back().second;
}


void SupportLedger::changed(mapping::ComponentId id, std::uint16_t robot, float old_value, float new_value) {
  StoreDigest& d = digestSlot(robot);
  const std::uint64_t fresh = StoreDigest::contributionHash(id, robot, new_value);
  if (old_value < 0.0F) d.addHash(fresh);
  else d.replaceHash(StoreDigest::contributionHash(id, robot, old_value), fresh);
}

bool SupportLedger::setContribution(mapping::ComponentId id, std::uint16_t robot, float value) {
  bool inserted = false;
  auto& entry = contributions_[id].slot(robot, inserted);
  if (!(value > entry.second)) {
    if (inserted) changed(id, robot, -1.0F, entry.second);  // a zero contribution is still a record
    return false;
  }
  changed(id, robot, inserted ? -1.0F : entry.second, value);
  entry.second = value;
  return true;
}

void SupportLedger::addContribution(mapping::ComponentId id, std::uint16_t robot, float delta) {
  if (!(delta > 0.0F)) return;
  bool inserted = false;
  auto& entry = contributions_[id].slot(robot, inserted);
  const float value = entry.second + delta;
  changed(id, robot, inserted ? -1.0F : entry.second, value);
  entry.second = value;
}

float SupportLedger::total(mapping::ComponentId id) const {
  auto it = contributions_.find(id);
  if (it == contributions_.end()) return 0.0F;
  float sum = 0.0F;
  for (const Entry& e : it->second) sum += e.second;  // robot order: the same bits everywhere
  return sum;
}

float SupportLedger::contribution(mapping::ComponentId id, std::uint16_t robot) const {
  auto it = contributions_.find(id);
  if (it == contributions_.end()) return 0.0F;
  for (const Entry& e : it->second)
    if (e.first == robot) return e.second;
  return 0.0F;
}

StoreDigest SupportLedger::digestOf(std::uint16_t robot) const {
  for (const auto& [r, d] : digests_)
    if (r == robot) return d;
  return StoreDigest{};
}

std::size_t SupportLedger::memoryBytes() const {
  std::size_t bytes = contributions_.bucket_count() * sizeof(void*);
  for (const auto& [id, list] : contributions_) bytes += sizeof(id) + sizeof(list) + list.heapBytes() + 16;
  return bytes;
}

}  // namespace murmur::sharing
