ftwire_add_library(config SOURCES src/config.cpp DEPS yaml-cpp PRIVATE_DEPS ftwire::text)
