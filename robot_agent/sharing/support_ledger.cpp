#include "robot_agent/sharing/support_ledger.h"

#include <algorithm>

namespace murmur::sharing {
namespace {

using Contributions = std::vector<std::pair<std::uint16_t, float>>;

/// The slot of `robot`, inserted with value 0 if missing; `inserted` tells which.
std::pair<std::uint16_t, float>& slot(Contributions& list, std::uint16_t robot, bool& inserted) {
  auto it = std::lower_bound(list.begin(), list.end(), robot, [](const auto& e, std::uint16_t r) { return e.first < r; });
  inserted = it == list.end() || it->first != robot;
  if (inserted) it = list.insert(it, {robot, 0.0F});
  return *it;
}

}  // namespace

void SupportLedger::changed(mapping::ComponentId id, std::uint16_t robot, float old_value, float new_value) {
  StoreDigest& d = digests_[robot];
  const std::uint64_t fresh = StoreDigest::contributionHash(id, robot, new_value);
  if (old_value < 0.0F) d.addHash(fresh);
  else d.replaceHash(StoreDigest::contributionHash(id, robot, old_value), fresh);
}

bool SupportLedger::setContribution(mapping::ComponentId id, std::uint16_t robot, float value) {
  bool inserted = false;
  auto& entry = slot(contributions_[id], robot, inserted);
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
  auto& entry = slot(contributions_[id], robot, inserted);
  const float value = entry.second + delta;
  changed(id, robot, inserted ? -1.0F : entry.second, value);
  entry.second = value;
}

float SupportLedger::total(mapping::ComponentId id) const {
  auto it = contributions_.find(id);
  if (it == contributions_.end()) return 0.0F;
  float sum = 0.0F;
  for (const auto& [robot, value] : it->second) sum += value;  // robot order: the same bits everywhere
  return sum;
}

float SupportLedger::contribution(mapping::ComponentId id, std::uint16_t robot) const {
  auto it = contributions_.find(id);
  if (it == contributions_.end()) return 0.0F;
  for (const auto& [r, value] : it->second)
    if (r == robot) return value;
  return 0.0F;
}

StoreDigest SupportLedger::digestOf(std::uint16_t robot) const {
  auto it = digests_.find(robot);
  return it == digests_.end() ? StoreDigest{} : it->second;
}

std::size_t SupportLedger::memoryBytes() const {
  std::size_t bytes = contributions_.bucket_count() * sizeof(void*);
  for (const auto& [id, list] : contributions_) bytes += sizeof(id) + sizeof(list) + list.capacity() * sizeof(list[0]) + 16;
  return bytes;
}

}  // namespace murmur::sharing
