# A strict warning list applied per target (mapmaker_warnings), plus global
# code-generation options. (-Wnull-dereference is left out: g++ 12 raises it
# inside std::vector::resize.)
add_library(mapmaker_warnings INTERFACE)
target_compile_options(mapmaker_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)

if(MAPMAKER_NATIVE)
  add_compile_options(-march=native)
endif()

if(MAPMAKER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
