murmur_add_library(murmur_monitor_app ALIAS murmur::monitor_app
  SOURCES monitor_app.cpp monitor_views.cpp run_summary.cpp live_history.cpp frame_backlog.cpp reachable_job.cpp
  PUBLIC_LINK murmur::monitor_dds murmur::monitor_traffic murmur::monitor_evaluation murmur::monitor_team
              murmur::monitor_terminal murmur::monitor_dashboard murmur::world_scene murmur::world_motion murmur::config murmur::logging
              murmur::util murmur::cli murmur::monitor_recording)
target_compile_definitions(murmur_monitor_app PRIVATE
  MURMUR_MONITOR_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/monitor/plots/plot_run.py")
