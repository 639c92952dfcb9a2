#pragma once

namespace murmur::monitor {

/// monitor/web/index.html, embedded at build time.
extern const char* const kDashboardHtml;
/// monitor/web/dashboard.js, embedded at build time.
extern const char* const kDashboardJs;
/// monitor/web/map3d.js (the 3D view), embedded at build time.
extern const char* const kMap3dJs;

}  // namespace murmur::monitor
