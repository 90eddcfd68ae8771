# libpositioning: bearing-only positioning. Pure C++ and Eigen (fmt only for messages), no DDS.
add_library(swarm_positioning
  src/chi_square.cpp
  src/closed_form.cpp
  src/crlb.cpp
  src/hypotheses.cpp
  src/integrity.cpp
  src/locate.cpp
  src/ml.cpp
  src/network.cpp
  src/parity.cpp
  src/percentile.cpp
  src/problem.cpp
  src/request.cpp
  src/selected_inverse.cpp
)
add_library(swarm::positioning ALIAS swarm_positioning)
target_include_directories(swarm_positioning PUBLIC include PRIVATE src)
find_package(Threads REQUIRED)  # a large window's protection levels are computed on several threads
target_link_libraries(swarm_positioning PUBLIC Eigen3::Eigen PRIVATE fmt::fmt swarm_flags Threads::Threads)
