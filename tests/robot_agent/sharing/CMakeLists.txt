murmur_add_test(test_team_map_merger SOURCES test_team_map_merger.cpp test_team_map.cpp LINK murmur::sharing)
murmur_add_test(test_map_outbox SOURCES test_map_outbox.cpp test_map_outbox_batching.cpp LINK murmur::sharing)
murmur_add_test(test_sharing_catch_up
  SOURCES test_catch_up_merge.cpp test_team_sync.cpp test_store_checkpoint.cpp
  LINK murmur::sharing)
