# terminal: the live view on stdout (table redrawn in place on a terminal, plain lines otherwise).
murmur_add_library(murmur_monitor_terminal ALIAS murmur::monitor_terminal
  SOURCES terminal_view.cpp)
