# sharing: the team map (Sec. IV-C): merging teammates' deltas, support ledger, what waits to be
# sent, the catch-up exchange and the store checkpoint.
murmur_add_library(murmur_sharing ALIAS murmur::sharing
  SOURCES support_ledger.cpp team_map_merger.cpp store_digest.cpp map_outbox.cpp store_checkpoint.cpp team_sync.cpp digest_trace.cpp
  PUBLIC_LINK murmur::geometry murmur::wire Eigen3::Eigen)
