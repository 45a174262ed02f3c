# GoogleTest unit tests of flexrom::core: one executable, one test file per source responsibility.
# (The top level already calls enable_testing() and find_package(GTest).)
file(GLOB flexrom_core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
add_executable(flexrom_core_tests ${flexrom_core_test_sources})
target_include_directories(flexrom_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexrom_core_tests PRIVATE flexrom::core GTest::gtest_main)
target_compile_options(flexrom_core_tests PRIVATE ${flexrom_warnings})

include(GoogleTest)
gtest_discover_tests(flexrom_core_tests DISCOVERY_TIMEOUT 60)
