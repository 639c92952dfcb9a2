#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config_issues.h"

namespace httplib {
class Server;
}

namespace murmur::monitor {

/// The live dashboard's HTTP server (cpp-httplib): the page and its script (embedded in the
/// binary), Chart.js and three.js from Debian's libjs-chart.js and libjs-three, and the JSON
/// endpoints documented in docs/monitor.md (/api/state, /api/components, /api/ellipsoids,
/// /api/occupancy). Serves on its own thread; the owner publishes snapshots with setState(),
/// setOccupancy(), appendEllipses() and appendEllipsoids(), all thread-safe.
class DashboardServer {
 public:
  struct Config {
    int port = 8088;                            ///< TCP port; 0 = dashboard off
    std::string bind_address = "127.0.0.1";     ///< local only by default
    std::string scripts_dir = "/usr/share/javascript";  ///< where Debian installs libjs-* packages
    double update_period_s = 0.5;               ///< wall seconds between state snapshots
    bool screenshot = true;                     ///< at the end of a run, save dashboard.png with headless Chromium if installed
    double linger_s = 0.0;                      ///< keep serving the final state this long after the run's outputs are written

    template <class V>
    void visitFields(V& v) {
      v("port", port); v("bind_address", bind_address); v("scripts_dir", scripts_dir);
      v("update_period_s", update_period_s); v("screenshot", screenshot); v("linger_s", linger_s);
    }
    void validate(murmur::config::Issues& issues) const {
      issues.check(port >= 0 && port <= 65535, "port", "must be in 0..65535 (0 = off)");
      issues.check(!bind_address.empty(), "bind_address", "must not be empty");
      issues.check(linger_s >= 0.0 && linger_s <= 3600.0, "linger_s", "must be in 0..3600");
      issues.check(update_period_s > 0.0 && update_period_s <= 1.0, "update_period_s", "must be in (0, 1] (the page polls at >= 1 Hz)");
    }
  };

  explicit DashboardServer(Config config);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  /// Binds and starts serving. `port_override` >= 0 replaces config.port (0 = any free port,
  /// for tests). Returns the bound port, or nullopt if it cannot bind (the reason in `error`).
  std::optional<int> start(std::string& error, int port_override = -1);
  /// Stops serving and joins the thread (also done by the destructor).
  void stop();
  /// The URL of the page once started ("http://127.0.0.1:8088/"), empty before.
  std::string url() const;

  /// Replaces the document served at /api/state.
  void setState(const nlohmann::json& state);
  /// Replaces the document served at /api/occupancy (the evaluation grid's top-down view:
  /// width, height, pixel_m, min_W, cells as one '0'/'1'/'2' character per pixel).
  void setOccupancy(const nlohmann::json& occupancy);
  /// Appends ellipse rows ([robot, x_m, y_m, a_m, b_m, angle_rad] each) to /api/components.
  void appendEllipses(const nlohmann::json& rows);
  /// Appends ellipsoid rows ([robot, x_m, y_m, z_m, a_m, b_m, c_m, qx, qy, qz, qw] each) to
  /// /api/ellipsoids.
  void appendEllipsoids(const nlohmann::json& rows);
  /// True when the Chart.js file exists under scripts_dir.
  bool chartJsAvailable() const;
  /// True when three.js and its orbit controls exist under scripts_dir.
  bool threeJsAvailable() const;

 private:
  void routes();
  /// Serves `path` (a file under scripts_dir) at `route`, or 404 naming the Debian package.
  void serveScript(const std::string& route, const std::string& path, const std::string& package);
  /// Serves the append-only `rows` at `route`, paged with ?since=N, under the key `key`.
  void servePaged(const std::string& route, const std::vector<std::string>& rows, const std::string& key);

  Config config_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  mutable std::mutex mutex_;
  std::string state_ = "{}";
  std::string occupancy_ = "{}";
  std::vector<std::string> ellipses_;    ///< each row already serialized
  std::vector<std::string> ellipsoids_;  ///< each row already serialized
};

}  // namespace murmur::monitor
