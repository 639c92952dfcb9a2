# motion: ground-truth robot bodies tracking their trajectories, sphere collision checks. No DDS.
murmur_add_library(murmur_world_motion ALIAS murmur::world_motion
  SOURCES
    collision_checker.cpp
    contact_tracker.cpp
    robot_body.cpp
    start_pose_sampler.cpp
  PUBLIC_LINK murmur::world_scene murmur::motion Eigen3::Eigen)
