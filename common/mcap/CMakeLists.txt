# ftwire::mcap — MCAP files (https://mcap.dev/spec) without an outside MCAP library: the records
# and their serialisation, a chunked writer (zstd from Debian's libzstd, CRC-32, message and chunk
# indexes, statistics, summary), a checking reader, and the ROS 2 profile (ros2msg schemas made
# from idl/ — compiled in at build time —, cdr messages, rosidl type names). No DDS: `ftwire
# record --mcap` and `ftwire replay` (services/cli) wire it to the bus.
file(GLOB_RECURSE _mcap_idls CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/idl/*.idl)
set(_idl_texts ${CMAKE_CURRENT_BINARY_DIR}/idl_texts.cpp)
add_custom_command(OUTPUT ${_idl_texts}
  COMMAND ${CMAKE_COMMAND} -DIDL_ROOT=${CMAKE_SOURCE_DIR}/idl -DOUT=${_idl_texts}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${_mcap_idls} ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  COMMENT "mcap: idl/ texts for the ros2msg schemas")

ftwire_add_library(mcap
  SOURCES src/records.cpp src/crc32.cpp src/compression.cpp src/writer.cpp src/reader.cpp
          src/ros2msg.cpp src/ros2_profile.cpp src/project_messages.cpp ${_idl_texts}
  DEPS ftwire::text
  PRIVATE_DEPS ftwire::zstd)
target_include_directories(ftwire_mcap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
