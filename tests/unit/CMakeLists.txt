# One test program per area; each area's file lists its own sources.
include(math.cmake)
include(optim.cmake)
include(planning.cmake)
include(sim.cmake)
include(report.cmake)
include(request.cmake)
