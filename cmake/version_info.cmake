# Writes OUT (the generated version_info.hpp) from IN at build time with the current `git describe`, so that the
# commit a binary reports is the one it was built from. configure_file rewrites OUT only when its text changes:
# an unchanged commit rebuilds nothing.
# Inputs (-D): SRC (the source tree), IN, OUT, DCFLOW_VERSION, DCFLOW_BUILD_TYPE, DCFLOW_COMPILER, GIT.
set(DCFLOW_GIT_COMMIT "unknown")
set(DCFLOW_GIT_DIRTY 0)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SRC} describe --always --dirty --abbrev=12 OUTPUT_VARIABLE describe
                  RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND describe)
    if(describe MATCHES "-dirty$")
      set(DCFLOW_GIT_DIRTY 1)
      string(REGEX REPLACE "-dirty$" "" describe "${describe}")
    endif()
    set(DCFLOW_GIT_COMMIT "${describe}")
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)
