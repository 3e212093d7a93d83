# Warnings for every gouge target; -Werror is left to CI through GOUGE_WERROR.
option(GOUGE_WERROR "Treat warnings as errors" OFF)
function(gouge_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(GOUGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
