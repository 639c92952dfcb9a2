murmur_add_test(test_monitor_team SOURCES test_robot_tracker.cpp test_team_map_view.cpp LINK murmur::monitor_team)
