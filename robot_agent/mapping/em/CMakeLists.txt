# Fast full-covariance 3D Gaussian-mixture EM (Sec. IV-A); docs/mapping_em.md.
set(MURMUR_EM_SOURCES
  candidate_grid.cpp
  estep_kernel_baseline.cpp
  gmm_fitter.cpp
  gmm_fitter_estep.cpp
  median_split_initialiser.cpp
  mixture_likelihood.cpp)
# The E-step kernel is also built for AVX2+FMA and picked at run time when the CPU has them.
set(MURMUR_EM_AVX2 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(MURMUR_EM_AVX2 ON)
  list(APPEND MURMUR_EM_SOURCES estep_kernel_avx2.cpp)
  set_source_files_properties(estep_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
endif()
murmur_add_library(mapping_em ALIAS murmur::mapping_em
  SOURCES ${MURMUR_EM_SOURCES}
  PUBLIC_LINK murmur::mapping_frame Eigen3::Eigen)
if(MURMUR_EM_AVX2)
  target_compile_definitions(mapping_em PRIVATE MURMUR_EM_HAVE_AVX2)
endif()
