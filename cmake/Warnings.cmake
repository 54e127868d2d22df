# Warnings are PRIVATE to our own targets (never imposed on users); -Werror only when asked (CI).
add_library(wakesweep_warnings INTERFACE)
target_compile_options(wakesweep_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(WAKESWEEP_WERROR)
  target_compile_options(wakesweep_warnings INTERFACE -Werror)
endif()
add_library(wakesweep_sanitize INTERFACE)
if(WAKESWEEP_SANITIZE)
  target_compile_options(wakesweep_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(wakesweep_sanitize INTERFACE -fsanitize=address,undefined)
endif()
