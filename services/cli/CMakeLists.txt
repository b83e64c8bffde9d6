file(GLOB FTWIRE_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
# The CLI links every project library that exists (commands use them directly).
set(FTWIRE_CLI_LIBS "")
foreach(lib geometry rod sim sensing collision planning identification control learning dds config service)
  if(TARGET ftwire_${lib})
    list(APPEND FTWIRE_CLI_LIBS ftwire::${lib})
  endif()
endforeach()
ftwire_add_executable(ftwire SOURCES main.cpp ${FTWIRE_CLI_COMMANDS}
  DEPS ${FTWIRE_CLI_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(ftwire PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
