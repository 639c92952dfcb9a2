murmur_add_test(test_monitor_run_summary SOURCES test_run_summary.cpp LINK murmur::monitor_app)
