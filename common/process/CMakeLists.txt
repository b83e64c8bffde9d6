# Child-process supervision (demo orchestration, integration tests).
ftwire_add_library(process SOURCES src/child_process.cpp)
