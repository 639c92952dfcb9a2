#include "robot_agent/sharing/team_map.h"

#include <algorithm>

namespace murmur::sharing {

TeamMap::TeamMap(const mapping::GmmStore::Config& store, const TeamMapMerger::Config& merge, std::uint16_t robot,
                 int team_size, std::uint16_t incarnation)
    : robot_(robot), store_(store), merger_(merge, robot, team_size, incarnation) {}

void TeamMap::touch(mapping::ComponentId id) {
  const mapping::GmmStore::Entry* entry = store_.find(id);
  if (entry == nullptr) return;  // the store never erases: an unknown id was never inserted
  const std::uint64_t h = StoreDigest::hashOf(entry->component);
  auto [it, inserted] = hash_.try_emplace(id, h);
  if (inserted) {
    digest_.addHash(h);
    shapes_[id.robot()].addHash(StoreDigest::shapeHashOf(entry->component));
  } else if (it->second != h) {
    digest_.replaceHash(it->second, h);
    it->second = h;
  }
}

std::optional<float> TeamMap::keepTotal(mapping::ComponentId id, float total) {
  std::optional<float> from;
  const mapping::GmmStore::Entry* entry = store_.find(id);
  if (entry != nullptr && entry->component.support != total) {
    const float before = entry->component.support;
    if (store_.setSupport(id, total)) from = before;
  }
  touch(id);
  return from;
}

OwnApplied TeamMap::applyOwn(std::span<const mapping::GaussianComponent> added,
                             std::span<const mapping::SupportIncrement> increments) {
  // The frame's increments land on the team totals the store holds ...
  for (const mapping::SupportIncrement& s : increments) store_.addSupport(s.id, s.delta);
  for (const mapping::GaussianComponent& c : added) store_.insert(c);
  // ... and the ledger records what of each total is this robot's own.
  for (const SupportChange& total : merger_.recordOwnComponents({added.begin(), added.end()}))
    keepTotal(total.id, total.support);
  OwnApplied out;
  for (const mapping::SupportIncrement& s : increments) {
    const mapping::GmmStore::Entry* entry = store_.find(s.id);
    if (entry == nullptr) continue;
    // What rose, as the store rounded it, is this robot's own contribution.
    const float increment = entry->component.support - merger_.ledger().total(s.id);
    if (!(increment > 0.0F)) {
      keepTotal(s.id, merger_.ledger().total(s.id));
      continue;
    }
    const std::vector<SupportChange> totals = merger_.recordOwnRaises({{s.id, increment}});
    keepTotal(s.id, totals.front().support);
    out.own_supports.push_back({s.id, merger_.ownContribution(s.id)});
  }
  return out;
}

RemoteApplied TeamMap::applyRemote(const TeamDelta& delta) {
  RemoteApplied out;
  out.merge = merger_.merge(delta, [&](mapping::ComponentId id) { return store_.find(id) != nullptr; });
  for (const mapping::GaussianComponent& c : out.merge.new_components) {
    const mapping::GmmStore::Status s = store_.insert(c);
    if (s == mapping::GmmStore::Status::kOk) {
      out.inserted.push_back(store_.find(c.id)->component);
      if (c.id.robot() == robot_) ++out.own_inserted;
    } else if (s != mapping::GmmStore::Status::kDuplicateId) {
      ++out.invalid;
    }
  }
  for (const mapping::GaussianComponent& c : out.merge.new_components) touch(c.id);
  // Teammates' raises carry evidence this robot's grid has not seen (their frames): the caller
  // ray traces them, or the cells they observed stay unknown here and draw views.
  for (const SupportChange& s : out.merge.support_totals)
    if (const std::optional<float> from = keepTotal(s.id, s.support))
      out.raises.push_back({store_.find(s.id)->component, *from});
  return out;
}

std::vector<mapping::GaussianComponent> TeamMap::restore(const Checkpoint& cp) {
  for (const Contribution& k : cp.contributions) merger_.restoreContribution(k.id, k.robot, k.value);
  std::vector<mapping::GaussianComponent> inserted;
  for (const mapping::GaussianComponent& c : cp.components)
    if (store_.insert(c) == mapping::GmmStore::Status::kOk) inserted.push_back(store_.find(c.id)->component);
  for (const mapping::GaussianComponent& c : cp.components) keepTotal(c.id, merger_.ledger().total(c.id));
  return inserted;
}

std::vector<mapping::GaussianComponent> TeamMap::componentsOf(std::uint16_t owner) const {
  std::vector<mapping::GaussianComponent> out;
  for (const mapping::GmmStore::Entry* e : store_.all()) {
    if (e->component.id.robot() != owner) continue;
    out.push_back(e->component);
    out.back().support = merger_.ledger().contribution(e->component.id, owner);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

void TeamMap::exportTo(Checkpoint& cp) const {
  for (const mapping::GmmStore::Entry* e : store_.all()) cp.components.push_back(e->component);
  merger_.ledger().forEach(
      [&](mapping::ComponentId id, std::uint16_t robot, float value) { cp.contributions.push_back({id, robot, value}); });
}

std::pair<std::uint64_t, std::uint64_t> TeamMap::scanDigest() const {
  StoreDigest d;
  for (const mapping::GmmStore::Entry* e : store_.all()) d.add(e->component);
  return {d.count(), d.value()};
}

}  // namespace murmur::sharing
