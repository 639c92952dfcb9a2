#pragma once

#include <optional>
#include <string>
#include <vector>

namespace murmur::monitor {

/// Outcome of one headless browser run.
struct BrowserRun {
  bool started = false;    ///< the program could be executed
  bool timed_out = false;  ///< killed at the deadline
  int exit_code = -1;
  std::string output;      ///< stdout (the DOM with --dump-dom)
};

/// Headless Chromium (Debian's `chromium`), used for the end-of-run dashboard screenshot and the
/// browser test. Never throws.
class HeadlessBrowser {
 public:
  /// The first of chromium / chromium-browser found on PATH, if any.
  static std::optional<std::string> find();

  /// `browser`: the executable; `profile_dir`: a scratch user-data folder (created if missing).
  HeadlessBrowser(std::string browser, std::string profile_dir);

  /// The window both calls use unless told otherwise: the whole dashboard, 3D view included.
  static constexpr int kWidth = 1400, kHeight = 2300;

  /// Loads `url` in a `width` x `height` window, lets its scripts run for `script_time_ms` of
  /// virtual time, prints the DOM.
  BrowserRun dumpDom(const std::string& url, int script_time_ms, double timeout_s, int width = kWidth,
                     int height = kHeight) const;
  /// Loads `url` and saves a PNG of `width` x `height` pixels at `png_path` (the same layout as
  /// dumpDom's with the same window).
  BrowserRun screenshot(const std::string& url, const std::string& png_path, int script_time_ms, double timeout_s,
                        int width = kWidth, int height = kHeight) const;

 private:
  BrowserRun run(std::vector<std::string> extra, double timeout_s) const;

  std::string browser_;
  std::string profile_dir_;
};

}  // namespace murmur::monitor
