# Writes OUT (a header defining VIGO_CODE_VERSION) from the project version and the git
# commit, "+dirty" when the work tree differs from it. Run at every build; the file is only
# rewritten when the text changes, so nothing recompiles needlessly.
set(version "${VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=12 HEAD WORKING_DIRECTORY "${SRC}"
                  OUTPUT_VARIABLE hash OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no WORKING_DIRECTORY "${SRC}"
                  OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(hash)
    set(version "${version}+${hash}")
    if(dirty)
      set(version "${version}-dirty")
    endif()
  endif()
endif()
set(text "// Generated at build time by tools/code_version.cmake.\n#pragma once\n#define VIGO_CODE_VERSION \"${version}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE "${OUT}" "${text}")
endif()
