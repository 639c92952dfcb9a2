#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config_issues.h"

namespace murmur::monitor {

/// One point of the entropy time series.
struct EntropySample {
  double sim_s = 0.0;                   ///< simulated time, seconds
  double entropy_bits = 0.0;            ///< entropy of the evaluation grid's box
  double entropy_reduction_bits = 0.0;  ///< initial (all unknown) minus current entropy
};

/// Time at which the series first reached a fraction of the reference reduction.
struct LevelTime {
  double level = 0.0;                ///< fraction of the reference reduction, e.g. 0.9
  std::optional<double> time_s;      ///< simulated seconds; empty when never reached
};

/// Summary numbers of a run's exploration (summary.json's "exploration" object).
struct ExplorationSummary {
  std::size_t samples = 0;
  double duration_s = 0.0;                  ///< last minus first sample time
  double initial_entropy_bits = 0.0;        ///< entropy at the first sample
  double final_entropy_bits = 0.0;
  double final_reduction_bits = 0.0;
  double reference_reduction_bits = 0.0;    ///< the "reachable" reduction the fractions refer to
  double final_fraction = 0.0;              ///< final_reduction_bits / reference_reduction_bits
  std::vector<LevelTime> time_to_level;     ///< one per configured level, in order
};

/// JSON form: time_to_level as [{"level": 0.1, "time_s": 12.5 or null}, ...].
void to_json(nlohmann::json& j, const LevelTime& t);
/// JSON form of the summary; keys as the field names.
void to_json(nlohmann::json& j, const ExplorationSummary& s);

/// Entropy time series of a run and its summary (paper Sec. VI, Tab. I: times to levels of the
/// reference entropy reduction). Pure; samples are passed in with their simulated time.
class ExplorationMetrics {
 public:
  struct Config {
    double reference_reduction_bits = 0.0;  ///< the "reachable" reduction; <= 0: the run's final reduction
    std::vector<double> levels{0.1, 0.3, 0.6, 0.9};  ///< fractions reported as times to reach them

    template <class V>
    void visitFields(V& v) {
      v("reference_reduction_bits", reference_reduction_bits); v("levels", levels);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// Empty series with the default config.
  ExplorationMetrics();
  /// Empty series.
  explicit ExplorationMetrics(const Config& config);

  /// Appends a sample; sim_s must not decrease (a sample at an earlier time is ignored, returns false).
  bool add(double sim_s, double entropy_bits, double entropy_reduction_bits);
  /// The series so far, in time order.
  const std::vector<EntropySample>& samples() const { return samples_; }
  /// The configured reference, or the last sample's reduction; 0 when there is none.
  double referenceReductionBits() const;
  /// reduction / reference, 0 while the reference is 0.
  double fraction(double entropy_reduction_bits) const;
  /// First time the fraction reaches `level`, linearly interpolated between the two samples around
  /// the crossing; empty if never reached.
  std::optional<double> timeToFraction(double level) const;
  /// CSV with header "sim_s,entropy_bits,entropy_reduction_bits,fraction", one row per sample.
  std::string csv() const;
  /// Summary numbers (fractions against the current reference).
  ExplorationSummary summary() const;

 private:
  Config config_;
  std::vector<EntropySample> samples_;
};

}  // namespace murmur::monitor
