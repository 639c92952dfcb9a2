murmur_add_test(test_run_recorder SOURCES test_run_recorder.cpp LINK murmur::monitor_recording murmur::msgs)
