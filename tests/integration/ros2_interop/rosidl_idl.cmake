# Rewrites one of ftwire's IDL files into the IDL that rosidl generates for the same ROS 2
# message (what rmw_cyclonedds and rmw_fastrtps put on the wire): every type moves into the
# extra module `dds_` and gets a trailing underscore, so `wire_msgs::msg::WireState` becomes
# `wire_msgs::msg::dds_::WireState_` — the DDS type name a ROS 2 node registers. Field layout,
# constants and includes are unchanged. Run as `cmake -DIN=… -DOUT=… -P rosidl_idl.cmake`.
#
# The rules rely on the layout every file under idl/ has (checked here, so a new file that does
# not follow it fails the build instead of producing a wrong type): one `module <pkg> { module
# msg {` opening and one `}; };` closing.
file(READ ${IN} text)
string(REGEX MATCHALL "module [a-z_]+ { module msg {" opens "${text}")
string(REPLACE "}; };" "@CLOSE@" text "${text}")  # no list semicolons while counting
string(REGEX MATCHALL "@CLOSE@" closes "${text}")
list(LENGTH opens n_open)
list(LENGTH closes n_close)
if(NOT n_open EQUAL 1 OR NOT n_close EQUAL 1)
  message(FATAL_ERROR "${IN}: expected one 'module <pkg> { module msg {' and one '}; };' (got ${n_open}, ${n_close})")
endif()
string(REGEX REPLACE "(module [a-z_]+ { module msg {)" "\\1 module dds_ {" text "${text}")
string(REPLACE "@CLOSE@" "}; }; };" text "${text}")
# Type references pkg::msg::Name → pkg::msg::dds_::Name_ (constants modules are only referenced
# in comments, which are left alone by requiring no `_Constants` suffix in the match).
string(REGEX REPLACE "([a-z_]+)::msg::([A-Z][A-Za-z0-9]*)([^A-Za-z0-9_])" "\\1::msg::dds_::\\2_\\3" text "${text}")
string(REGEX REPLACE "struct ([A-Z][A-Za-z0-9]*) {" "struct \\1_ {" text "${text}")
file(WRITE ${OUT}.tmp "${text}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
