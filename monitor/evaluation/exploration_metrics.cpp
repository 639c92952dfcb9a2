#include "monitor/evaluation/exploration_metrics.h"

#include <cmath>
#include <cstdio>

namespace murmur::monitor {

void ExplorationMetrics::Config::validate(murmur::config::Issues& issues) const {
  issues.check(std::isfinite(reference_reduction_bits), "reference_reduction_bits", "must be finite");
  for (const double level : levels) {
    issues.check(level > 0.0 && level <= 1.0, "levels", "each level must be in (0, 1]");
  }
}

ExplorationMetrics::ExplorationMetrics() : ExplorationMetrics(Config{}) {}

ExplorationMetrics::ExplorationMetrics(const Config& config) : config_(config) {}

bool ExplorationMetrics::add(double sim_s, double entropy_bits, double entropy_reduction_bits) {
  if (!samples_.empty() && sim_s < samples_.back().sim_s) return false;
  samples_.push_back({sim_s, entropy_bits, entropy_reduction_bits});
  return true;
}

double ExplorationMetrics::referenceReductionBits() const {
  if (config_.reference_reduction_bits > 0.0) return config_.reference_reduction_bits;
  return samples_.empty() ? 0.0 : samples_.back().entropy_reduction_bits;
}

double ExplorationMetrics::fraction(double entropy_reduction_bits) const {
  const double reference = referenceReductionBits();
  return reference > 0.0 ? entropy_reduction_bits / reference : 0.0;
}

std::optional<double> ExplorationMetrics::timeToFraction(double level) const {
  const double reference = referenceReductionBits();
  if (reference <= 0.0) return std::nullopt;
  const double target_bits = level * reference;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const EntropySample& s = samples_[i];
    if (s.entropy_reduction_bits < target_bits) continue;
    if (i == 0) return s.sim_s;
    const EntropySample& p = samples_[i - 1];
    // p is below the target and s at or above it, so the denominator is positive.
    const double w = (target_bits - p.entropy_reduction_bits) / (s.entropy_reduction_bits - p.entropy_reduction_bits);
    return p.sim_s + w * (s.sim_s - p.sim_s);
  }
  return std::nullopt;
}

std::string ExplorationMetrics::csv() const {
  std::string out = "sim_s,entropy_bits,entropy_reduction_bits,fraction\n";
  char line[160];
  for (const EntropySample& s : samples_) {
    std::snprintf(line, sizeof(line), "%.3f,%.3f,%.3f,%.6f\n", s.sim_s, s.entropy_bits, s.entropy_reduction_bits,
                  fraction(s.entropy_reduction_bits));
    out += line;
  }
  return out;
}

ExplorationSummary ExplorationMetrics::summary() const {
  ExplorationSummary s;
  s.samples = samples_.size();
  s.reference_reduction_bits = referenceReductionBits();
  if (!samples_.empty()) {
    s.duration_s = samples_.back().sim_s - samples_.front().sim_s;
    s.initial_entropy_bits = samples_.front().entropy_bits;
    s.final_entropy_bits = samples_.back().entropy_bits;
    s.final_reduction_bits = samples_.back().entropy_reduction_bits;
    s.final_fraction = fraction(s.final_reduction_bits);
  }
  for (const double level : config_.levels) s.time_to_level.push_back({level, timeToFraction(level)});
  return s;
}

void to_json(nlohmann::json& j, const LevelTime& t) {
  j = nlohmann::json{{"level", t.level}, {"time_s", nullptr}};
  if (t.time_s) j["time_s"] = *t.time_s;
}

void to_json(nlohmann::json& j, const ExplorationSummary& s) {
  j = nlohmann::json{{"samples", s.samples},
                     {"duration_s", s.duration_s},
                     {"initial_entropy_bits", s.initial_entropy_bits},
                     {"final_entropy_bits", s.final_entropy_bits},
                     {"final_reduction_bits", s.final_reduction_bits},
                     {"reference_reduction_bits", s.reference_reduction_bits},
                     {"final_fraction", s.final_fraction},
                     {"time_to_level", s.time_to_level}};
}

}  // namespace murmur::monitor
