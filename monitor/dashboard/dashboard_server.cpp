#include "monitor/dashboard/dashboard_server.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/socket.h>

#include <httplib.h>

#include "monitor/dashboard/web_assets.h"

namespace murmur::monitor {

namespace {

constexpr std::size_t kMaxRowsPerRequest = 20000;  ///< keeps one response under ~1.5 MB

std::string chartJsPath(const std::string& scripts_dir) { return scripts_dir + "/chart.js/chart.min.js"; }
std::string threeJsPath(const std::string& scripts_dir) { return scripts_dir + "/three/build/three.min.js"; }
std::string orbitControlsPath(const std::string& scripts_dir) {
  return scripts_dir + "/three/examples/js/controls/OrbitControls.js";
}

}  // namespace

DashboardServer::DashboardServer(Config config) : config_(std::move(config)) {}

DashboardServer::~DashboardServer() { stop(); }

bool DashboardServer::chartJsAvailable() const { return std::filesystem::exists(chartJsPath(config_.scripts_dir)); }

bool DashboardServer::threeJsAvailable() const {
  return std::filesystem::exists(threeJsPath(config_.scripts_dir)) && std::filesystem::exists(orbitControlsPath(config_.scripts_dir));
}

void DashboardServer::routes() {
  server_->Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(kDashboardHtml, "text/html; charset=utf-8"); });
  server_->Get("/dashboard.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kDashboardJs, "application/javascript");
  });
  server_->Get("/map3d.js", [](const httplib::Request&, httplib::Response& res) { res.set_content(kMap3dJs, "application/javascript"); });
  serveScript("/scripts/chart.js", chartJsPath(config_.scripts_dir), "libjs-chart.js");
  serveScript("/scripts/three.js", threeJsPath(config_.scripts_dir), "libjs-three");
  serveScript("/scripts/orbit-controls.js", orbitControlsPath(config_.scripts_dir), "libjs-three");
  server_->Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    std::string body;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      body = state_;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(body, "application/json");
  });
  server_->Get("/api/occupancy", [this](const httplib::Request&, httplib::Response& res) {
    std::string body;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      body = occupancy_;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(body, "application/json");
  });
  servePaged("/api/components", ellipses_, "ellipses");
  servePaged("/api/ellipsoids", ellipsoids_, "ellipsoids");
}

void DashboardServer::serveScript(const std::string& route, const std::string& path, const std::string& package) {
  server_->Get(route, [path, package](const httplib::Request&, httplib::Response& res) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      res.status = 404;
      res.set_content(path + " not installed (apt-get install " + package + ")", "text/plain");
      return;
    }
    std::ostringstream text;
    text << in.rdbuf();
    res.set_content(text.str(), "application/javascript");
  });
}

void DashboardServer::servePaged(const std::string& route, const std::vector<std::string>& rows, const std::string& key) {
  server_->Get(route, [this, &rows, key](const httplib::Request& req, httplib::Response& res) {
    std::size_t since = 0;
    if (req.has_param("since")) {
      try {
        since = static_cast<std::size_t>(std::stoull(req.get_param_value("since")));
      } catch (const std::exception&) {
        res.status = 400;
        res.set_content("{\"error\": \"since must be a non-negative integer\"}", "application/json");
        return;
      }
    }
    std::string body;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::size_t begin = std::min(since, rows.size());
      const std::size_t end = std::min(rows.size(), begin + kMaxRowsPerRequest);
      body = "{\"next\": " + std::to_string(end) + ", \"total\": " + std::to_string(rows.size()) + ", \"" + key + "\": [";
      for (std::size_t i = begin; i < end; ++i) {
        if (i > begin) body += ',';
        body += rows[i];
      }
      body += "]}";
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(body, "application/json");
  });
}

std::optional<int> DashboardServer::start(std::string& error, int port_override) {
  if (server_) return port_;
  const int port = port_override >= 0 ? port_override : config_.port;
  server_ = std::make_unique<httplib::Server>();
  // httplib's default also sets SO_REUSEPORT, with which a second monitor would bind the same
  // port and take half of the requests; only SO_REUSEADDR (restart over TIME_WAIT) here.
  server_->set_socket_options([](int sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  routes();
  if (port == 0) {
    port_ = server_->bind_to_any_port(config_.bind_address);
    if (port_ <= 0) error = "cannot bind any port on " + config_.bind_address;
  } else {
    port_ = server_->bind_to_port(config_.bind_address, port) ? port : -1;
    if (port_ <= 0) error = "cannot bind " + config_.bind_address + ":" + std::to_string(port) + " (in use? set monitor.dashboard.port)";
  }
  if (port_ <= 0) {
    server_.reset();
    port_ = 0;
    return std::nullopt;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // stop() is a no-op until the accept loop runs: wait for it, so that stop() always ends it.
  for (int i = 0; i < 5000 && !server_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return port_;
}

void DashboardServer::stop() {
  if (!server_) return;
  server_->stop();
  if (thread_.joinable()) thread_.join();
  server_.reset();
}

std::string DashboardServer::url() const {
  if (!server_) return "";
  return "http://" + config_.bind_address + ":" + std::to_string(port_) + "/";
}

void DashboardServer::setState(const nlohmann::json& state) {
  std::string body = state.dump();
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = std::move(body);
}

void DashboardServer::setOccupancy(const nlohmann::json& occupancy) {
  std::string body = occupancy.dump();
  std::lock_guard<std::mutex> lock(mutex_);
  occupancy_ = std::move(body);
}

namespace {

std::vector<std::string> serializedRows(const nlohmann::json& rows) {
  std::vector<std::string> out;
  out.reserve(rows.size());
  for (const nlohmann::json& row : rows) out.push_back(row.dump());
  return out;
}

}  // namespace

void DashboardServer::appendEllipses(const nlohmann::json& rows) {
  std::vector<std::string> serialized = serializedRows(rows);
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::string& s : serialized) ellipses_.push_back(std::move(s));
}

void DashboardServer::appendEllipsoids(const nlohmann::json& rows) {
  std::vector<std::string> serialized = serializedRows(rows);
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::string& s : serialized) ellipsoids_.push_back(std::move(s));
}

}  // namespace murmur::monitor
