#pragma once

namespace murmur::monitor {

/// monitor/web/index.html, embedded at build time.
extern const char* const kDashboardHtml;
/// monitor/web/dashboard.js, embedded at build time.
extern const char* const kDashboardJs;

}  // namespace murmur::monitor
