include(Catch)

file(GLOB SIGCL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sigcl_tests ${SIGCL_TEST_SOURCES})
target_link_libraries(sigcl_tests PRIVATE sigcl_engine Catch2::Catch2)
target_compile_definitions(sigcl_tests PRIVATE
  SIGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SIGCL_CLI="$<TARGET_FILE:sigcl>")
add_dependencies(sigcl_tests sigcl)

# One ctest entry per Catch2 test case, so failures are reported by name and ctest -j spreads them.
catch_discover_tests(sigcl_tests)

# tools/train.py on the synthetic set of tools/training/make_synthetic.py, one entry per case.
foreach(case loss finetune resume bad-data)
  add_test(NAME training.${case}
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/training/test_training.py ${case})
  list(APPEND SIGCL_TRAINING_TESTS training.${case})
endforeach()
add_test(NAME training.overfit
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/training/test_training.py overfit
                 --sigcl $<TARGET_FILE:sigcl>)
set_tests_properties(${SIGCL_TRAINING_TESTS} training.overfit PROPERTIES
                     ENVIRONMENT PYTHONDONTWRITEBYTECODE=1 TIMEOUT 1200)
