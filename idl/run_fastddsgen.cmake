# Generates one IDL file with fastddsgen, in a private scratch folder, and copies out its four
# files. Run by idl/CMakeLists.txt as `cmake -P`, with FASTDDSGEN, IDL_ROOT, IDL, NAME, SCRATCH
# and OUT defined.
#
# fastddsgen 2.3 writes the preprocessed IDL to <temp dir>/<file>.idl.cc, and its temp dir is
# /tmp/ unless told otherwise: two builds on one machine (or a stale file another user owns)
# then clobber each other and fastddsgen dies with a NullPointerException. So every run gets
# its own temp dir under SCRATCH, and fastddsgen's own output is shown when it fails.
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/gen ${SCRATCH}/tmp ${OUT})
execute_process(
  COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -t ${SCRATCH}/tmp/ -I ${IDL_ROOT} -d ${SCRATCH}/gen
          ${IDL_ROOT}/${IDL}
  RESULT_VARIABLE status
  OUTPUT_VARIABLE output
  ERROR_VARIABLE output)
file(WRITE ${SCRATCH}/fastddsgen.log "${output}")
set(files ${NAME}.h ${NAME}.cxx ${NAME}PubSubTypes.h ${NAME}PubSubTypes.cxx)
set(missing "")
foreach(f ${files})
  if(NOT EXISTS ${SCRATCH}/gen/${f})
    list(APPEND missing ${f})
  endif()
endforeach()
if(NOT status EQUAL 0 OR missing)
  message(FATAL_ERROR "fastddsgen failed on ${IDL} (exit ${status}; missing: ${missing}):\n${output}")
endif()
foreach(f ${files})
  # Unchanged files keep their time stamps: an IDL comment edit recompiles nothing.
  file(COPY_FILE ${SCRATCH}/gen/${f} ${OUT}/${f} ONLY_IF_DIFFERENT)
endforeach()
