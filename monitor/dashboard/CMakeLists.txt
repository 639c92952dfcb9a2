# dashboard: the live web page (cpp-httplib server, page assets embedded from monitor/web/,
# Chart.js and three.js from Debian's libjs-chart.js and libjs-three at run time) and headless
# Chromium for screenshots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)

set(web_dir ${PROJECT_SOURCE_DIR}/monitor/web)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${web_dir}/index.html ${web_dir}/dashboard.js ${web_dir}/map3d.js)
file(READ ${web_dir}/index.html MURMUR_DASHBOARD_HTML)
file(READ ${web_dir}/dashboard.js MURMUR_DASHBOARD_JS)
file(READ ${web_dir}/map3d.js MURMUR_MAP3D_JS)
configure_file(web_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp @ONLY)

murmur_add_library(murmur_monitor_dashboard ALIAS murmur::monitor_dashboard
  SOURCES dashboard_server.cpp headless_browser.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  PUBLIC_LINK nlohmann_json::nlohmann_json
  PRIVATE_LINK PkgConfig::CPP_HTTPLIB)
find_package(Threads REQUIRED)
target_link_libraries(murmur_monitor_dashboard PUBLIC Threads::Threads)
