# Building examples/c/attitude.c against quatdyn's C ABI from CMake (docs/embedded.md); `make test-c` builds and
# runs it. In a project of your own, point QUATDYN_DIR at crates/quatdyn-c of a quatdyn checkout.
cmake_minimum_required(VERSION 3.16)
project(quatdyn_attitude C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)

set(QUATDYN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../crates/quatdyn-c CACHE PATH "crates/quatdyn-c of quatdyn")
set(QUATDYN_LIB ${QUATDYN_DIR}/target/ffi/${CMAKE_STATIC_LIBRARY_PREFIX}quatdyn_c${CMAKE_STATIC_LIBRARY_SUFFIX})

# cargo decides whether anything is out of date, so the command runs on every build
add_custom_target(quatdyn_build
  COMMAND cargo rustc --quiet --profile ffi -p quatdyn-c --crate-type staticlib
  WORKING_DIRECTORY ${QUATDYN_DIR}
  BYPRODUCTS ${QUATDYN_LIB}
  COMMENT "quatdyn C ABI (cargo, profile ffi)")
add_library(quatdyn STATIC IMPORTED GLOBAL)
set_target_properties(quatdyn PROPERTIES
  IMPORTED_LOCATION ${QUATDYN_LIB}
  INTERFACE_INCLUDE_DIRECTORIES ${QUATDYN_DIR}/include)
add_dependencies(quatdyn quatdyn_build)

add_executable(attitude attitude.c)
target_compile_options(attitude PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(attitude PRIVATE quatdyn m)
