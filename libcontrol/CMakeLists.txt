# libcontrol: formations, emitter selection under electromagnetic silence, the adjustment scheme, and
# the PID correction of relative position and speed. Pure C++ and Eigen on libpositioning; no DDS.
add_library(swarm_control
  src/adjustment.cpp
  src/emitter_policies.cpp
  src/policies/crlb_greedy.cpp
  src/policies/fixed_schedule.cpp
  src/estimator.cpp
  src/information.cpp
  src/formation.cpp
  src/flight_controller.cpp
  src/flight_coordinator.cpp
  src/flight_defaults.cpp
  src/flight_mission.cpp
  src/frames.cpp
  src/mission.cpp
  src/pid.cpp
  src/triangular_inverse.cpp
  src/worker_pool.cpp
  src/scenario_config.cpp
)
add_library(swarm::control ALIAS swarm_control)
target_include_directories(swarm_control PUBLIC include)
find_package(Threads REQUIRED)  # the emitter policy scores candidate sets on several threads
target_link_libraries(swarm_control PUBLIC swarm::positioning swarm::scenario PRIVATE fmt::fmt swarm_flags Threads::Threads)
