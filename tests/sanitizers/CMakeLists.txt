# TSan build only: the pthread_mutex_clocklock forwarder the tsan test preset preloads
# (tsan_clocklock.cpp says why). Not instrumented itself.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  add_library(ftwire_tsan_clocklock SHARED tsan_clocklock.cpp)
  target_compile_options(ftwire_tsan_clocklock PRIVATE -fno-sanitize=all)
  target_link_options(ftwire_tsan_clocklock PRIVATE -fno-sanitize=all)
  set_target_properties(ftwire_tsan_clocklock PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()
