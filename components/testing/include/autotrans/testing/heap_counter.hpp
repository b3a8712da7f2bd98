#pragma once
// Counts heap allocations in a test executable, for tests that assert a loop allocates
// nothing. Linking the autotrans_heap_counter object library replaces the global
// operator new and delete of the whole executable with ones that count every
// allocation (of any thread) and otherwise call malloc and free. Link it into the
// allocation tests only: the count is all the executable does differently.
//
//   const long before = autotrans::testing::heap_allocations();
//   run_the_loop();
//   EXPECT_EQ(autotrans::testing::heap_allocations() - before, 0);

namespace autotrans::testing {

// Global operator new calls so far in this process (not Eigen's malloc: heap_counter.cpp).
long heap_allocations();

}  // namespace autotrans::testing
