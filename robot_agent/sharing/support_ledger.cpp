#include "robot_agent/sharing/support_ledger.h"

#include <algorithm>

namespace murmur::sharing {
namespace {

using Contributions = std::vector<std::pair<std::uint16_t, float>>;

std::pair<std::uint16_t, float>& slot(Contributions& list, std::uint16_t robot) {
  auto it = std::lower_bound(list.begin(), list.end(), robot, [](const auto& e, std::uint16_t r) { return e.first < r; });
  if (it == list.end() || it->first != robot) it = list.insert(it, {robot, 0.0F});
  return *it;
}

}  // namespace

bool SupportLedger::setContribution(mapping::ComponentId id, std::uint16_t robot, float value) {
  auto& entry = slot(contributions_[id], robot);
  if (!(value > entry.second)) return false;
  entry.second = value;
  return true;
}

void SupportLedger::addContribution(mapping::ComponentId id, std::uint16_t robot, float delta) {
  if (delta > 0.0F) slot(contributions_[id], robot).second += delta;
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

std::size_t SupportLedger::memoryBytes() const {
  std::size_t bytes = contributions_.bucket_count() * sizeof(void*);
  for (const auto& [id, list] : contributions_) bytes += sizeof(id) + sizeof(list) + list.capacity() * sizeof(list[0]) + 16;
  return bytes;
}

}  // namespace murmur::sharing
