# stack/planning: the paper's §5.2 (door centreline path, sampled (v, w) local planner).
copilot_library(copilot_planning
  SOURCES door_path.cpp local_planner.cpp route_guide.cpp
  DEPS copilot_mapping)
