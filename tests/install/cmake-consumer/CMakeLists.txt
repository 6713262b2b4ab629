# A user's CMake project: find the installed package and link a C and a C++
# program against fracdamp::fracdamp (shared, or static with
# -DFRACDAMP_USE_STATIC_LIBS=ON). FRACDAMP_SOURCE: the source tree, for the
# consumers tests/headers/consumer.c and consumer.cpp.
cmake_minimum_required(VERSION 3.16)
project(fracdamp_consumer C CXX)
find_package(fracdamp 1.1 REQUIRED)
add_executable(consumer_c "${FRACDAMP_SOURCE}/tests/headers/consumer.c")
set_property(TARGET consumer_c PROPERTY C_STANDARD 11)
target_link_libraries(consumer_c PRIVATE fracdamp::fracdamp)
add_executable(consumer_cxx "${FRACDAMP_SOURCE}/tests/headers/consumer.cpp")
set_property(TARGET consumer_cxx PROPERTY CXX_STANDARD 11)
target_link_libraries(consumer_cxx PRIVATE fracdamp::fracdamp)
