#include "monitor/app/run_summary.h"

#include <cstdio>

#include "common/util/build_info.h"

namespace murmur::monitor {

namespace {

/// map_delta is components + supports (docs/monitor.md): the totals count it once.
constexpr const char* kKinds[] = {"map_delta", kComponentsKind, kSupportsKind, "view_delta", "telemetry", "point_delta"};

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string levelKey(double level) {
  char key[16];
  std::snprintf(key, sizeof key, "%g", level);
  return key;
}

}  // namespace

nlohmann::json buildRunSummary(const RunSummaryInputs& in) {
  const double sim_s = in.simulated_s;
  auto perSimS = [&](double bytes) { return sim_s > 0.0 ? bytes / sim_s : 0.0; };

  nlohmann::json entropy = nullptr;
  if (in.exploration) {
    const ExplorationSummary& e = *in.exploration;
    nlohmann::json levels = nlohmann::json::object();
    for (const LevelTime& t : e.time_to_level) levels[levelKey(t.level)] = orNull(t.time_s);
    entropy = {{"box_bits", in.box_bits},
               {"final_reduction_bits", e.final_reduction_bits},
               {"reference_reduction_bits", e.reference_reduction_bits},
               {"final_fraction", e.final_fraction},
               {"fraction_of_box", in.box_bits > 0.0 ? e.final_reduction_bits / in.box_bits : 0.0},
               {"time_to_fraction_s", levels}};
  }

  nlohmann::json coverage = nullptr;
  if (in.coverage) {
    nlohmann::json levels = nlohmann::json::object();
    for (const LevelTime& t : in.coverage->time_to_level) levels[levelKey(t.level)] = orNull(t.time_s);
    coverage = {{"reachable_m3", in.coverage->reachable_m3},
                {"observed_m3", in.coverage->observed_m3},
                {"reachable_fraction", in.coverage->reachable_fraction},
                {"time_to_reachable_fraction_s", levels}};
  }

  nlohmann::json per_robot = nlohmann::json::object();
  nlohmann::json counterfactual = nlohmann::json::object();
  nlohmann::json team_rates = nlohmann::json::object();
  for (const char* kind : kKinds) team_rates[kind] = 0.0;
  double team_total = 0.0, team_wire = 0.0, team_novel = 0.0, team_raw = 0.0;
  nlohmann::json team_wire_kinds = nlohmann::json::object();
  std::uint64_t rejected_total = 0;
  nlohmann::json rejected = nlohmann::json::object(), components = nlohmann::json::object();
  for (int robot = 1; robot <= in.robots; ++robot) {
    const std::string id = std::to_string(robot);
    nlohmann::json rates = nlohmann::json::object(), bytes = nlohmann::json::object(), samples = nlohmann::json::object();
    double total = 0.0;
    auto it = in.payload.find(robot);
    for (const char* kind : kKinds) {
      StreamTotals t;
      if (it != in.payload.end())
        if (auto k = it->second.find(kind); k != it->second.end()) t = k->second;
      rates[kind] = perSimS(static_cast<double>(t.bytes));
      bytes[kind] = t.bytes;
      samples[kind] = t.samples;
      if (!isMapDeltaPart(kind)) total += static_cast<double>(t.bytes);
      team_rates[kind] = team_rates[kind].get<double>() + perSimS(static_cast<double>(t.bytes));
    }
    rates["total"] = perSimS(total);
    team_total += perSimS(total);
    nlohmann::json r = {{"payload_bytes_per_s", rates}, {"payload_bytes", bytes}, {"samples", samples},
                        {"wire_bytes_per_s", nullptr}, {"wire_bytes", nullptr}, {"wire_packets", nullptr},
                        {"wire_bytes_per_s_by_kind", nullptr}};
    if (in.wire_measured) {
      auto w = in.wire.find(robot);
      const WireTotals wt = w == in.wire.end() ? WireTotals{} : w->second;
      r["wire_bytes_per_s"] = perSimS(static_cast<double>(wt.bytes));
      r["wire_bytes"] = wt.bytes;
      r["wire_packets"] = wt.packets;
      team_wire += perSimS(static_cast<double>(wt.bytes));
      auto k = in.wire_by_kind.find(robot);
      if (k != in.wire_by_kind.end() && k->second.is_object()) {
        nlohmann::json by_kind = nlohmann::json::object();
        for (const auto& [kind, kind_bytes] : k->second.items()) {
          by_kind[kind] = perSimS(kind_bytes.get<double>());
          team_wire_kinds[kind] = team_wire_kinds.value(kind, 0.0) + perSimS(kind_bytes.get<double>());
        }
        r["wire_bytes_per_s_by_kind"] = by_kind;
      }
    }
    per_robot[id] = r;

    auto s = in.last_status.find(robot);
    const double novel = s == in.last_status.end() || s->second.stamp_s <= 0.0 ? 0.0 : static_cast<double>(s->second.novel_points_bytes) / s->second.stamp_s;
    const double raw = s == in.last_status.end() || s->second.stamp_s <= 0.0 ? 0.0 : static_cast<double>(s->second.raw_depth_bytes) / s->second.stamp_s;
    counterfactual[id] = {{"novel_points_bytes_per_s", novel}, {"raw_depth_bytes_per_s", raw}};
    team_novel += novel;
    team_raw += raw;
    const std::uint32_t rej = s == in.last_status.end() ? 0 : s->second.rejected_messages;
    rejected[id] = rej;
    rejected_total += rej;
    components[id] = s == in.last_status.end()
                         ? nlohmann::json{{"global", nullptr}, {"own", nullptr}, {"views", nullptr}}
                         : nlohmann::json{{"global", s->second.components}, {"own", s->second.own_components}, {"views", s->second.views}};
  }
  team_rates["total"] = team_total;

  return {{"schema_version", 1},
          {"build", {{"version", util::buildVersion()}, {"commit", util::buildCommit()}}},
          {"scenario", in.scenario},
          {"config_name", in.config_name},
          {"robots", in.robots},
          {"simulated_s", sim_s},
          {"wall_s", in.wall_s},
          {"real_time_factor", in.wall_s > 0.0 ? sim_s / in.wall_s : 0.0},
          {"entropy", entropy},
          {"coverage", coverage},
          {"traffic",
           {{"basis", "bytes per simulated second over the run"},
            {"wire_measured", in.wire_measured},
            {"wire_by_kind_method", in.wire_measured ? nlohmann::json(in.wire_method) : nlohmann::json(nullptr)},
            {"per_robot", per_robot},
            {"team", {{"payload_bytes_per_s", team_rates},
                      {"wire_bytes_per_s", in.wire_measured ? nlohmann::json(team_wire) : nlohmann::json(nullptr)},
                      {"wire_bytes_per_s_by_kind", in.wire_measured ? team_wire_kinds : nlohmann::json(nullptr)}}}}},
          {"counterfactual",
           {{"per_robot", counterfactual}, {"team", {{"novel_points_bytes_per_s", team_novel}, {"raw_depth_bytes_per_s", team_raw}}}}},
          {"components", {{"overheard", in.components_overheard}, {"per_robot", components}}},
          {"views", {{"known", in.views_known}}},
          {"rejected_messages", {{"total", rejected_total}, {"per_robot", rejected}}},
          {"frames", {{"evaluated", in.frames_evaluated}, {"dropped", in.frames_dropped}, {"skipped", in.frames_skipped}}},
          {"monitor_cpu",
           in.cpu_s < 0.0 ? nlohmann::json(nullptr)
                          : nlohmann::json{{"cpu_s", in.cpu_s}, {"share_of_one_core", in.wall_s > 0.0 ? in.cpu_s / in.wall_s : 0.0}}}};
}

}  // namespace murmur::monitor
