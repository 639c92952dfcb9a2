# Per-frame mapping pipeline (docs/mapping.md, "Per-frame order"): the steps of frame/, em/, grid/, gmm/
# and update/ in order, plus snapping to the wire precision of idl/map_delta.idl.
murmur_add_library(mapping_pipeline ALIAS murmur::mapping_pipeline
  SOURCES component_quantizer.cpp frame_mapper.cpp solo_map.cpp
  PUBLIC_LINK murmur::wire murmur::mapping_frame murmur::mapping_em murmur::mapping_grid murmur::mapping_gmm
              murmur::mapping_update Eigen3::Eigen)
