#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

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

/// The numbers of a comma-separated attribute.
std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atof(item.c_str()));
  return out;
}

/// The mean colour (B, G, R) of the 5 x 5 pixels around (x, y) of the screenshot.
cv::Vec3d meanColour(const cv::Mat& png, double x, double y) {
  cv::Vec3d sum(0, 0, 0);
  int n = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int px = static_cast<int>(x) + dx, py = static_cast<int>(y) + dy;
      if (px < 0 || py < 0 || px >= png.cols || py >= png.rows) continue;
      const cv::Vec3b c = png.at<cv::Vec3b>(py, px);
      sum += cv::Vec3d(c[0], c[1], c[2]);
      ++n;
    }
  return n > 0 ? sum / n : sum;
}

/// Hue in degrees of a saturated pixel (max - min channel > 60), or -1.
double hueOf(const cv::Vec3b& bgr) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo <= 60.0) return -1.0;
  double h = 0.0;
  if (hi == r) h = 60.0 * std::fmod((g - b) / (hi - lo), 6.0);
  else if (hi == g) h = 60.0 * ((b - r) / (hi - lo) + 2.0);
  else h = 60.0 * ((r - g) / (hi - lo) + 4.0);
  return h < 0.0 ? h + 360.0 : h;
}

TEST(DashboardBrowser, HeadlessChromiumDrawsTheChartsAndTheMap) {
  const std::optional<std::string> chromium = HeadlessBrowser::find();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser test skipped";
  DashboardServer server(DashboardServer::Config{});
  if (!server.chartJsAvailable()) GTEST_SKIP() << "libjs-chart.js is not installed: browser test skipped";
  if (!server.threeJsAvailable()) GTEST_SKIP() << "libjs-three is not installed: browser test skipped";
  std::string error;
  const std::optional<int> port = server.start(error, 0);
  ASSERT_TRUE(port) << error;
  const TeamMapView map = testing::syntheticMap(kEllipses);
  server.setState(testing::syntheticState(map));
  server.appendEllipses(map.ellipsesJson(0, kEllipses)["ellipses"]);
  server.appendEllipsoids(map.ellipsoidsJson(0, kEllipses)["ellipsoids"]);
  // And one 10 m long at 2 sigma (5 m at the page's default 1 sigma): past the default 2 m, left out.
  server.appendEllipsoids(nlohmann::json::array({{1, 0.0, 0.0, 1.0, 0.1, 1.0, 10.0, 0.0, 0.0, 0.0, 1.0}}));
  // A 10 x 6 top-down view: a wall ring around free floor, one unknown pixel.
  std::string cells;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 10; ++x) cells += (x == 0 || y == 0 || x == 9 || y == 5) ? '2' : (x == 4 && y == 3 ? '0' : '1');
  server.setOccupancy({{"width", 10}, {"height", 6}, {"pixel_m", 0.5}, {"min_W", {0.0, 0.0}}, {"cells", cells}});

  const std::string dir = std::string(MURMUR_BINARY_DIR) + "/test_dashboard_browser";
  std::filesystem::create_directories(dir);
  const HeadlessBrowser browser(*chromium, dir + "/profile");
  // The 3D view coloured by owner (the page's default is by height), so both owners' hues show.
  const std::string url = server.url() + "?colour=owner";
  const BrowserRun run = browser.dumpDom(url, kScriptTimeMs, kBrowserTimeoutS);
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
  // The 3D view: WebGL up, every ellipsoid instanced, both robots drawn.
  EXPECT_EQ(attribute(dom, "data-3d"), "yes");
  EXPECT_EQ(attribute(dom, "data-ellipsoids"), std::to_string(kEllipses));  // all smaller than the default 2 m
  EXPECT_EQ(attribute(dom, "data-ellipsoids-hidden"), "1");
  EXPECT_EQ(attribute(dom, "data-3d-robot-markers"), "2");

  const std::string png = dir + "/dashboard.png";
  std::filesystem::remove(png);
  const BrowserRun shot = browser.screenshot(url, png, kScriptTimeMs, kBrowserTimeoutS);
  EXPECT_FALSE(shot.timed_out);
  ASSERT_TRUE(std::filesystem::exists(png)) << "no screenshot";
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "the screenshot does not decode";
  ASSERT_EQ(image.cols, HeadlessBrowser::kWidth);

  // The 2D view in the screenshot: the wall ring's pixels dark, the floor light, the unknown
  // pixel grey, where the page says the map lies (same window as the DOM dump: same layout).
  const std::vector<double> rect = numbers(attribute(dom, "data-map-rect"));
  ASSERT_EQ(rect.size(), 4U);
  constexpr double kBorderPx = 1.0;  // the canvas's CSS border: its pixels start inside it
  auto onPage = [&](double x_m, double y_m) {  // world box (-20, -15) .. (20, 15) of syntheticState
    return cv::Point2d(rect[0] + kBorderPx + x0 + (x_m + 20.0) / 40.0 * w, rect[1] + kBorderPx + y0 + (15.0 - y_m) / 30.0 * h);
  };
  const cv::Point2d wall = onPage(0.25, 1.75), floor = onPage(2.75, 1.25), unknown = onPage(2.25, 1.75);
  const cv::Vec3d wall_c = meanColour(image, wall.x, wall.y), floor_c = meanColour(image, floor.x, floor.y);
  const cv::Vec3d unknown_c = meanColour(image, unknown.x, unknown.y);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(wall_c[k], 80.0) << "a wall pixel is not dark at " << wall;
    EXPECT_GT(floor_c[k], 230.0) << "a floor pixel is not light at " << floor;
    EXPECT_GT(unknown_c[k], 150.0) << "the unknown pixel is not grey at " << unknown;
    EXPECT_LT(unknown_c[k], 215.0) << "the unknown pixel is not grey at " << unknown;
  }

  // The 3D view in the screenshot: its canvas is not empty, and both owners' colours show
  // (robot r's hue is 137 r mod 360 degrees: 137 and 274).
  const std::vector<double> rect3d = numbers(attribute(dom, "data-map3d-rect"));
  ASSERT_EQ(rect3d.size(), 4U);
  int saturated = 0, robot1 = 0, robot2 = 0;
  constexpr double kHueTolDeg = 25.0;
  for (int y = static_cast<int>(rect3d[1]) + 2; y < std::min<int>(image.rows, static_cast<int>(rect3d[1] + rect3d[3]) - 2); ++y)
    for (int x = static_cast<int>(rect3d[0]) + 2; x < std::min<int>(image.cols, static_cast<int>(rect3d[0] + rect3d[2]) - 2); ++x) {
      const double hue = hueOf(image.at<cv::Vec3b>(y, x));
      if (hue < 0.0) continue;
      ++saturated;
      if (std::abs(hue - 137.0) < kHueTolDeg) ++robot1;
      if (std::abs(hue - 274.0) < kHueTolDeg) ++robot2;
    }
  EXPECT_GT(saturated, 2000) << "the 3D canvas looks empty";
  EXPECT_GT(robot1, 500) << "robot 1's ellipsoids are not in the 3D view";
  EXPECT_GT(robot2, 500) << "robot 2's ellipsoids are not in the 3D view";
  RecordProperty("screenshot", png);
  std::printf("dashboard screenshot: %s\n", png.c_str());
}

}  // namespace
}  // namespace murmur::monitor
