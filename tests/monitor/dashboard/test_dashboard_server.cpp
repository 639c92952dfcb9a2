#include <gtest/gtest.h>

#include "monitor/dashboard/dashboard_server.h"
#include "tests/monitor/dashboard/synthetic_state.h"

// After Eigen: glibc's <resolv.h>, which httplib.h includes, defines a macro `_res` that
// Eigen uses as a parameter name.
#include <httplib.h>

namespace murmur::monitor {
namespace {

constexpr int kEllipses = 25000;  // more than one /api/components page

TEST(DashboardServer, ServesThePageTheStateAndTheComponentsIncrementally) {
  DashboardServer server(DashboardServer::Config{});
  std::string error;
  const std::optional<int> port = server.start(error, 0);  // any free port
  ASSERT_TRUE(port) << error;
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(*port) + "/");
  const TeamMapView map = testing::syntheticMap(kEllipses);
  const nlohmann::json state = testing::syntheticState(map);
  server.setState(state);
  server.appendEllipses(map.ellipsesJson(0, kEllipses)["ellipses"]);

  httplib::Client client("127.0.0.1", *port);
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/dashboard.js"), std::string::npos);
  EXPECT_NE(page->body.find("/scripts/chart.js"), std::string::npos);
  auto script = client.Get("/dashboard.js");
  ASSERT_TRUE(script);
  EXPECT_NE(script->body.find("/api/state"), std::string::npos);

  auto api = client.Get("/api/state");
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 200);
  EXPECT_EQ(api->get_header_value("Content-Type"), "application/json");
  const nlohmann::json got = nlohmann::json::parse(api->body);
  EXPECT_EQ(got, state);

  std::size_t next = 0, total = 0, pages = 0;
  do {
    auto chunk = client.Get(("/api/components?since=" + std::to_string(next)).c_str());
    ASSERT_TRUE(chunk);
    const nlohmann::json j = nlohmann::json::parse(chunk->body);
    total += j["ellipses"].size();
    next = j["next"].get<std::size_t>();
    ++pages;
    ASSERT_LT(pages, 10U);
  } while (next < static_cast<std::size_t>(kEllipses));
  EXPECT_EQ(total, static_cast<std::size_t>(kEllipses));
  EXPECT_GE(pages, 2U);
  // The ellipsoids: the same components, paged the same way, whole.
  server.appendEllipsoids(map.ellipsoidsJson(0, kEllipses)["ellipsoids"]);
  nlohmann::json ellipsoids = nlohmann::json::array();
  next = 0;
  do {
    auto chunk = client.Get(("/api/ellipsoids?since=" + std::to_string(next)).c_str());
    ASSERT_TRUE(chunk);
    const nlohmann::json j = nlohmann::json::parse(chunk->body);
    for (const nlohmann::json& row : j["ellipsoids"]) ellipsoids.push_back(row);
    next = j["next"].get<std::size_t>();
  } while (next < static_cast<std::size_t>(kEllipses));
  EXPECT_EQ(ellipsoids, map.ellipsoidsJson(0, kEllipses)["ellipsoids"]);
  auto map3d = client.Get("/map3d.js");
  ASSERT_TRUE(map3d);
  EXPECT_NE(map3d->body.find("InstancedMesh"), std::string::npos);
  EXPECT_NE(page->body.find("/map3d.js"), std::string::npos);
  EXPECT_NE(script->body.find("/api/ellipsoids"), std::string::npos);
  auto bad = client.Get("/api/components?since=abc");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);

  // The top-down view: empty until the monitor publishes one, then exactly what it published.
  auto none = client.Get("/api/occupancy");
  ASSERT_TRUE(none);
  EXPECT_EQ(nlohmann::json::parse(none->body), nlohmann::json::object());
  const nlohmann::json occupancy = {{"width", 3}, {"height", 2}, {"pixel_m", 0.1}, {"min_W", {-1.0, -2.0}}, {"cells", "012210"}};
  server.setOccupancy(occupancy);
  auto view = client.Get("/api/occupancy");
  ASSERT_TRUE(view);
  EXPECT_EQ(view->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(nlohmann::json::parse(view->body), occupancy);
  EXPECT_NE(script->body.find("/api/occupancy"), std::string::npos);

  auto chart = client.Get("/scripts/chart.js");
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->status, server.chartJsAvailable() ? 200 : 404);
  server.stop();
  EXPECT_FALSE(client.Get("/api/state"));
}

TEST(DashboardServer, ABusyPortIsAnErrorNotACrash) {
  DashboardServer first(DashboardServer::Config{});
  std::string error;
  const std::optional<int> port = first.start(error, 0);
  ASSERT_TRUE(port);
  DashboardServer second(DashboardServer::Config{});
  EXPECT_FALSE(second.start(error, *port));
  EXPECT_NE(error.find(std::to_string(*port)), std::string::npos) << error;
  EXPECT_TRUE(second.url().empty());
}

TEST(DashboardServer, MissingChartJsAndThreeJsAreReportedAs404) {
  DashboardServer::Config config;
  config.scripts_dir = "/nonexistent";
  DashboardServer server(config);
  std::string error;
  const std::optional<int> port = server.start(error, 0);
  ASSERT_TRUE(port);
  EXPECT_FALSE(server.chartJsAvailable());
  httplib::Client client("127.0.0.1", *port);
  auto chart = client.Get("/scripts/chart.js");
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->status, 404);
  EXPECT_FALSE(server.threeJsAvailable());
  for (const char* script : {"/scripts/three.js", "/scripts/orbit-controls.js"}) {
    auto three = client.Get(script);
    ASSERT_TRUE(three);
    EXPECT_EQ(three->status, 404) << script;
    EXPECT_NE(three->body.find("libjs-three"), std::string::npos) << "the answer names the package";
  }
}

}  // namespace
}  // namespace murmur::monitor
