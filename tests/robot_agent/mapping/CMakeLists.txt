foreach(part frame em grid gmm update pipeline)
  add_subdirectory(${part})
endforeach()
