find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
murmur_add_test(test_monitor_dashboard SOURCES test_dashboard_server.cpp
  LINK murmur::monitor_dashboard murmur::monitor_app PkgConfig::CPP_HTTPLIB)
murmur_add_test(test_monitor_dashboard_browser SOURCES test_dashboard_browser.cpp
  LINK murmur::monitor_dashboard murmur::monitor_app murmur::opencv_imgcodecs murmur::opencv_core TIMEOUT 240)

murmur_add_test(test_monitor_dashboard_run SOURCES test_dashboard_run.cpp
  LINK murmur::monitor_dashboard murmur::test_support nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB TIMEOUT 240)
if(MURMUR_BUILD_TESTS)
  add_dependencies(test_monitor_dashboard_run murmur_launch world_sim robot_agent monitor)
endif()
