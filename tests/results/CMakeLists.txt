# The README's headline numbers as regression tests against tests/results/expected.json (results.py):
#   results.readme_tables   README.md's tables equal their rendering from expected.json (the README cannot drift)
#   results.physics         the physics validation table, from the known-answer tests' recorded numbers
#   results.demo_landing    the demo's tracking table against the checked-in deploy/demo-output/summary.json
#   results.local_error     the four-section arm's local errors by drag crossing (physics_local_error)
# The loop group runs in loop.short_pipeline; the long groups (demo, learning) in deploy/results.sh.
add_test(NAME results.readme_tables
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results.py render ${PROJECT_SOURCE_DIR}/README.md)
add_test(NAME results.physics
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/physics.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/physics)
add_test(NAME results.demo_landing
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results.py compare demo ${PROJECT_SOURCE_DIR}/deploy/demo-output)
add_test(NAME results.local_error
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/local_error.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/local-error)
set_tests_properties(results.readme_tables results.demo_landing PROPERTIES LABELS unit TIMEOUT 30)
set_tests_properties(results.physics results.local_error PROPERTIES LABELS unit TIMEOUT 120)
