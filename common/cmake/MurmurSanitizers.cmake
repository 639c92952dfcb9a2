# Sanitizer builds: -DMURMUR_SANITIZE=address,undefined instruments every target of the
# project (GCC or Clang). Empty (the default) leaves the build untouched.
# Included from the top-level CMakeLists after project(), or injected with
# -DCMAKE_PROJECT_INCLUDE=<repo>/common/cmake/MurmurSanitizers.cmake (deploy/security/sanitize-tests).
include_guard(GLOBAL)

set(MURMUR_SANITIZE "" CACHE STRING "Comma-separated sanitizers for every target (e.g. address,undefined); empty = off")

if(MURMUR_SANITIZE)
  string(REPLACE "," ";" _murmur_sanitizers "${MURMUR_SANITIZE}")
  foreach(_s ${_murmur_sanitizers})
    if(NOT _s MATCHES "^(address|undefined|leak|thread)$")
      message(FATAL_ERROR "MURMUR_SANITIZE: unknown sanitizer '${_s}' (use address, undefined, leak or thread)")
    endif()
  endforeach()
  if("thread" IN_LIST _murmur_sanitizers AND "address" IN_LIST _murmur_sanitizers)
    message(FATAL_ERROR "MURMUR_SANITIZE: thread and address cannot be combined")
  endif()
  message(STATUS "murmur: sanitizers ${MURMUR_SANITIZE}")
  # Every UBSan finding is fatal so that a test fails instead of printing and passing.
  add_compile_options(-fsanitize=${MURMUR_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=${MURMUR_SANITIZE} -fno-sanitize-recover=all)
  if("undefined" IN_LIST _murmur_sanitizers)
    # vptr checks need RTTI of uninstrumented libraries (Fast DDS) and report false positives there.
    add_compile_options(-fno-sanitize=vptr)
    add_link_options(-fno-sanitize=vptr)
  endif()
endif()
