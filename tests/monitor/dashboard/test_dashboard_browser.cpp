#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>

#include "monitor/dashboard/dashboard_server.h"
#include "monitor/dashboard/headless_browser.h"
#include "tests/monitor/dashboard/synthetic_state.h"

namespace murmur::monitor {
namespace {

constexpr int kEllipses = 600;
constexpr int kScriptTimeMs = 4000;   // virtual time: the page polls once a second
constexpr double kBrowserTimeoutS = 90.0;

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (std::regex_search(dom, m, std::regex(name + "=\"([^\"]*)\""))) return m[1];
  return "";
}

TEST(DashboardBrowser, HeadlessChromiumDrawsTheChartsAndTheMap) {
  const std::optional<std::string> chromium = HeadlessBrowser::find();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser test skipped";
  DashboardServer server(DashboardServer::Config{});
  if (!server.chartJsAvailable()) GTEST_SKIP() << "libjs-chart.js is not installed: browser test skipped";
  std::string error;
  const std::optional<int> port = server.start(error, 0);
  ASSERT_TRUE(port) << error;
  const TeamMapView map = testing::syntheticMap(kEllipses);
  server.setState(testing::syntheticState(map));
  server.appendEllipses(map.ellipsesJson(0, kEllipses)["ellipses"]);
  // A 10 x 6 top-down view: a wall ring around free floor, one unknown pixel.
  std::string cells;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 10; ++x) cells += (x == 0 || y == 0 || x == 9 || y == 5) ? '2' : (x == 4 && y == 3 ? '0' : '1');
  server.setOccupancy({{"width", 10}, {"height", 6}, {"pixel_m", 0.5}, {"min_W", {0.0, 0.0}}, {"cells", cells}});

  const std::string dir = std::string(MURMUR_BINARY_DIR) + "/test_dashboard_browser";
  std::filesystem::create_directories(dir);
  const HeadlessBrowser browser(*chromium, dir + "/profile");
  const BrowserRun run = browser.dumpDom(server.url(), kScriptTimeMs, kBrowserTimeoutS);
  ASSERT_TRUE(run.started);
  ASSERT_FALSE(run.timed_out) << "chromium did not finish in " << kBrowserTimeoutS << " s";
  const std::string& dom = run.output;
  ASSERT_NE(dom.find("id=\"drawn\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_GE(std::atoi(attribute(dom, "data-draws").c_str()), 1) << "the page never drew a state";
  EXPECT_EQ(attribute(dom, "data-charts"), "yes") << "Chart.js did not load";
  EXPECT_EQ(attribute(dom, "data-robot-markers"), "2");
  EXPECT_EQ(attribute(dom, "data-ellipses"), std::to_string(kEllipses));
  EXPECT_EQ(attribute(dom, "data-occupancy"), "10x6");
  EXPECT_EQ(attribute(dom, "data-occupancy-obstacles"), "28");  // the ring
  EXPECT_EQ(attribute(dom, "data-occupancy-free"), "31");       // 8 x 4 inside, one unknown
  EXPECT_EQ(attribute(dom, "data-entropy-points"), "11");
  EXPECT_EQ(attribute(dom, "data-coverage-points"), "11");
  EXPECT_EQ(attribute(dom, "data-coverage"), "42.00 % of 1234.5 m3 reachable");
  EXPECT_EQ(attribute(dom, "data-traffic-points"), "44");  // 4 streams x 11 points
  // Stacked per robot and kind, a MapDelta as its components and supports (never also as map_delta).
  EXPECT_EQ(attribute(dom, "data-traffic-streams"), "r1 components,r1 supports,r1 telemetry,r2 components");
  EXPECT_NE(dom.find("class=\"robot-row\""), std::string::npos) << "robot table missing";
  // The world box is centred in the map canvas (components are clipped to it): equal margins.
  double x0 = 0, y0 = 0, w = 0, h = 0, cw = 0, ch = 0;
  ASSERT_EQ(std::sscanf(attribute(dom, "data-map-box").c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &x0, &y0, &w, &h, &cw, &ch), 6) << "no data-map-box";
  constexpr double kMarginTolPx = 1.0;
  EXPECT_NEAR(x0, cw - (x0 + w), kMarginTolPx);
  EXPECT_NEAR(y0, ch - (y0 + h), kMarginTolPx);
  EXPECT_EQ(dom.find("monitor unreachable"), std::string::npos);

  const std::string png = dir + "/dashboard.png";
  std::filesystem::remove(png);
  const BrowserRun shot = browser.screenshot(server.url(), png, kScriptTimeMs, kBrowserTimeoutS);
  EXPECT_FALSE(shot.timed_out);
  ASSERT_TRUE(std::filesystem::exists(png)) << "no screenshot";
  EXPECT_GT(std::filesystem::file_size(png), 20000U) << "screenshot looks empty";
  RecordProperty("screenshot", png);
  std::printf("dashboard screenshot: %s\n", png.c_str());
}

}  // namespace
}  // namespace murmur::monitor
