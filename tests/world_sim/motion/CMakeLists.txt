murmur_add_test(test_world_motion
  SOURCES test_collision_checker.cpp test_contact_tracker.cpp test_robot_body.cpp
  LINK murmur::world_motion)
