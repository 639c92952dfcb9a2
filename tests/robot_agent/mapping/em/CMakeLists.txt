murmur_add_test(test_gmm_fitter
  SOURCES test_gmm_fitter.cpp test_gmm_fitter_degenerate.cpp test_gmm_fitter_thickness.cpp test_estep_kernel.cpp
  LINK murmur::mapping_em murmur::mapping_frame)
