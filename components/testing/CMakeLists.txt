# Test-only helpers shared by the components' unit tests.
if(NOT AUTOTRANS_BUILD_TESTS)
  return()
endif()

# Replaces the global operator new/delete of the executable it is linked into with
# counting ones (heap_counter.hpp). An object library, so the replacement is always linked.
add_library(autotrans_heap_counter OBJECT src/heap_counter.cpp)
target_include_directories(autotrans_heap_counter PUBLIC include)
target_compile_options(autotrans_heap_counter PRIVATE ${AUTOTRANS_WARNINGS})
