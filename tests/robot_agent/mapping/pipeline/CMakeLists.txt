murmur_add_test(test_mapping_pipeline
  SOURCES test_component_quantizer.cpp test_frame_mapper.cpp test_frame_mapper_aws.cpp test_remote_support_raise.cpp
  LINK murmur::mapping_pipeline murmur::world_render murmur::world_scene murmur::world_motion)
