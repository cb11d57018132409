find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test folder; each test gets a timeout (MercuryDPM's rule: no test hangs CI).
function(dembreak_test_exe name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dembreak_lib GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${DEMBREAK_WARNINGS})
  # ctest runs tests side by side on 2 cores: sleeping OpenMP waits keep that from thrashing.
  gtest_discover_tests(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive" DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB VERIFICATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
if(UNIT_TESTS)
  dembreak_test_exe(unit_tests ${UNIT_TESTS})
endif()
if(VERIFICATION_TESTS)
  dembreak_test_exe(verification_tests ${VERIFICATION_TESTS})
endif()

# Command-line regression tests: determinism and bad input, through the real binary.
add_test(NAME cli.regression
         COMMAND ${CMAKE_COMMAND} -E env DEMBREAK=$<TARGET_FILE:dembreak>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/cli_regression.sh ${CMAKE_CURRENT_SOURCE_DIR}/regression)
set_tests_properties(cli.regression PROPERTIES TIMEOUT 300)
