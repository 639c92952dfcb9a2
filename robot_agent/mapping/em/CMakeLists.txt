# Fast full-covariance 3D Gaussian-mixture EM (Sec. IV-A); docs/mapping_em.md.
murmur_add_library(mapping_em ALIAS murmur::mapping_em
  SOURCES
    candidate_grid.cpp
    gmm_fitter.cpp
    gmm_fitter_estep.cpp
    median_split_initialiser.cpp
    mixture_likelihood.cpp
  PUBLIC_LINK murmur::mapping_frame Eigen3::Eigen)
