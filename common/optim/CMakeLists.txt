add_library(delta_optim
  rng.cpp
  problem.cpp
  population.cpp
  optimizer.cpp
  cmaes.cpp
  chaos.cpp
  local_search.cpp
  iboa.cpp
  boa.cpp
  hpsoboa.cpp
  woa.cpp
  ga.cpp
  pso.cpp
  islands.cpp
  benchmark_functions.cpp
  statistics.cpp)
add_library(delta::optim ALIAS delta_optim)
target_include_directories(delta_optim PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(delta_optim PUBLIC Eigen3::Eigen Threads::Threads PRIVATE delta::warnings)

# pagmo2 peers (optional): delta::pagmo_peers exists only when pagmo is found.
if(DELTA_WITH_PAGMO)
  find_package(Pagmo CONFIG QUIET)
  if(Pagmo_FOUND)
    add_library(delta_pagmo_peers pagmo_peers.cpp)
    add_library(delta::pagmo_peers ALIAS delta_pagmo_peers)
    target_link_libraries(delta_pagmo_peers PUBLIC delta::optim PRIVATE Pagmo::pagmo delta::warnings)
    message(STATUS "pagmo ${Pagmo_VERSION} found: building delta::pagmo_peers")
  else()
    message(STATUS "pagmo not found: delta::pagmo_peers is not built")
  endif()
endif()
