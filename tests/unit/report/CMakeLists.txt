# The demo report's SVG plot (services/cli/demo/svg_plot.cpp, compiled in: the CLI is an executable).
ftwire_add_gtest(svg_plot_test SOURCES svg_plot_test.cpp ${CMAKE_SOURCE_DIR}/services/cli/demo/svg_plot.cpp
  DEPS LABELS unit TIMEOUT 30)
target_include_directories(svg_plot_test PRIVATE ${CMAKE_SOURCE_DIR}/services/cli)
ftwire_sanitizer_regex_warning(svg_plot_test)
