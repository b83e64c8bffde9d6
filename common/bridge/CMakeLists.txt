# Conversions between DDS messages and library types (DDS glue shared by several services).
ftwire_add_library(bridge SOURCES src/scene.cpp DEPS ftwire::dds ftwire::collision)
