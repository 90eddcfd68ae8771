# libsim: the simulator, the only place where truth exists: bodies and their kinematics, the bearing
# sensor, scoring against truth, and the offline missions that drive libcontrol through measurements.
add_library(swarm_sim
  src/airframe.cpp
  src/bound.cpp
  src/flight.cpp
  src/integrity_tally.cpp
  src/kinematics.cpp
  src/mission.cpp
  src/scoring.cpp
  src/sensor.cpp
)
add_library(swarm::sim ALIAS swarm_sim)
target_include_directories(swarm_sim PUBLIC include)
target_link_libraries(swarm_sim PUBLIC swarm::control swarm::scenario PRIVATE fmt::fmt swarm_flags)
