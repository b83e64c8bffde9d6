if(NOT TARGET ftwire_mcap)
  return()
endif()
# The MCAP writer and reader (round trip, chunking and zstd, CRCs, truncated and corrupt files give
# one line) and the ros2msg schemas made from idl/ (every IDL parses, WireState's text).
ftwire_add_gtest(mcap_test SOURCES test_mcap.cpp test_ros2msg.cpp DEPS ftwire::mcap LABELS unit TIMEOUT 60)
