# ftwire::random — the project's one seeded generator (xoshiro256**), shared by the simulator and
# the robot-side libraries (identification's swarm) without either depending on the other.
ftwire_add_library(random SOURCES src/xoshiro.cpp)
