# Message types. Every .idl under idl/ is generated at build time with
# `fastddsgen -cs -typeros2` into ${CMAKE_BINARY_DIR}/idl_gen/<same path>/ and compiled into
# one library, ftwire::msgs. Generated code is never committed.
#
# fastddsgen 2.3 also regenerates every included IDL next to the one it processes, so each IDL
# is generated into a private scratch folder and only its own four files are copied out; that
# keeps parallel builds from writing the same file twice (idl/run_fastddsgen.cmake).
file(GLOB_RECURSE FTWIRE_IDL_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
list(SORT FTWIRE_IDL_FILES)

set(gen_root ${CMAKE_BINARY_DIR}/idl_gen)
set(scratch_root ${CMAKE_BINARY_DIR}/idl_scratch)
set(generated_sources "")
foreach(idl ${FTWIRE_IDL_FILES})
  get_filename_component(dir ${idl} DIRECTORY)
  get_filename_component(name ${idl} NAME_WE)
  set(out ${gen_root}/${dir})
  set(scratch ${scratch_root}/${dir}/${name})
  set(outputs ${out}/${name}.h ${out}/${name}.cxx ${out}/${name}PubSubTypes.h ${out}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN} -DIDL_ROOT=${CMAKE_CURRENT_SOURCE_DIR}
            -DIDL=${idl} -DNAME=${name} -DSCRATCH=${scratch} -DOUT=${out} -P
            ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl} ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND generated_sources ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx)
endforeach()

add_library(ftwire_msgs STATIC ${generated_sources})
add_library(ftwire::msgs ALIAS ftwire_msgs)
# Generated code: not project code, so no -Werror and no project warnings.
target_compile_options(ftwire_msgs PRIVATE -w)
target_include_directories(ftwire_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(ftwire_msgs PUBLIC fastrtps fastcdr)
