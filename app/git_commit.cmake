# Build-time step of app/CMakeLists.txt (run with cmake -P on every build): writes the git commit
# of the source tree, and whether its tracked files differ from that commit, into a small C++
# source (the manifest's git_commit, `quadsmc --version`). The file is replaced only when its text
# changes, so a build after no new commit or edit recompiles and relinks nothing.
#
# Inputs: SOURCE_DIR (the project's source folder), OUTPUT (the .cpp to write), GIT_EXECUTABLE
# (may be empty or NOTFOUND). Outside a git checkout (a source tarball), or without git, the
# commit is "unknown" and the dirty flag false.
set(commit "unknown")
set(dirty "false")
if(GIT_EXECUTABLE AND EXISTS "${GIT_EXECUTABLE}")
  # The source folder must be the top of the checkout: a tarball unpacked inside some other git
  # repository (a home folder under git) must not report that repository's commit.
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --show-toplevel
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE top RESULT_VARIABLE top_rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  file(REAL_PATH "${SOURCE_DIR}" source_real)
  if(top_rc EQUAL 0 AND top)
    file(REAL_PATH "${top}" top_real)
  endif()
  if(top_rc EQUAL 0 AND top_real STREQUAL source_real)
    execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --verify HEAD
                    WORKING_DIRECTORY "${SOURCE_DIR}"
                    OUTPUT_VARIABLE head RESULT_VARIABLE head_rc
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(head_rc EQUAL 0 AND head MATCHES "^[0-9a-f]+$")
      set(commit "${head}")
      # --no-optional-locks: no index refresh, so no index.lock that could make a git command
      # run at the same time in the same checkout fail.
      execute_process(COMMAND "${GIT_EXECUTABLE}" --no-optional-locks status --porcelain
                              --untracked-files=no
                      WORKING_DIRECTORY "${SOURCE_DIR}"
                      OUTPUT_VARIABLE changes RESULT_VARIABLE status_rc ERROR_QUIET)
      if(status_rc EQUAL 0 AND NOT changes STREQUAL "")
        set(dirty "true")
      endif()
    endif()
  endif()
endif()

set(text "// Generated at build time by app/git_commit.cmake: the commit this binary was built from.
#include \"build_info.hpp\"

namespace quadsmc::cli::build {

const char* const kGitCommit = \"${commit}\";
const bool kGitDirty = ${dirty};

}  // namespace quadsmc::cli::build
")
file(WRITE "${OUTPUT}.tmp" "${text}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
