# sharing: the team map (Sec. IV-C): its one owner (TeamMap: store, ledger, digests), merging
# teammates' deltas, what waits to be sent, the catch-up exchange and the store checkpoint.
murmur_add_library(murmur_sharing ALIAS murmur::sharing
  SOURCES support_ledger.cpp team_map_merger.cpp team_map.cpp store_digest.cpp map_outbox.cpp store_checkpoint.cpp team_sync.cpp digest_trace.cpp
  PUBLIC_LINK murmur::geometry murmur::wire murmur::mapping_gmm Eigen3::Eigen)
