# ftwire::text — text helpers for messages that quote outside input (error lines of the parsers).
ftwire_add_library(text SOURCES src/one_line.cpp src/csv.cpp src/utf8.cpp)
