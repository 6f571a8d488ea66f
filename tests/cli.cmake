# Scenario regression tests: every file in scenarios/ is run by the `duet` command and its own
# expect: lines are the check (exit 0 = all hold). Variants run the E1 claim under other settings
# given with --set. These are long: labelled `slow` (the sanitizer build skips them).

set(DUET_SCENARIO_RUNS ${CMAKE_BINARY_DIR}/scenario-runs)
file(GLOB DUET_SCENARIOS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/*.yaml)
foreach(file IN LISTS DUET_SCENARIOS)
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME scenario.${stem}
           COMMAND duet run ${file} --quiet --out ${DUET_SCENARIO_RUNS}/${stem})
  set_tests_properties(scenario.${stem} PROPERTIES LABELS "scenario;slow" TIMEOUT 1800)
endforeach()

# duet_scenario_variant(NAME FILE SET...): the scenario with overrides, its expect: lines again
function(duet_scenario_variant name file)
  set(args)
  foreach(s IN LISTS ARGN)
    list(APPEND args --set ${s})
  endforeach()
  add_test(NAME scenario.${name}
           COMMAND duet run ${CMAKE_SOURCE_DIR}/scenarios/${file} --quiet --out ${DUET_SCENARIO_RUNS}/${name} ${args})
  set_tests_properties(scenario.${name} PROPERTIES LABELS "scenario;slow" TIMEOUT 1800)
endfunction()

duet_scenario_variant(e1_constrained_5mm_1deg e1_tracking_constrained.yaml
  ik.tolerance.position=0.005 ik.tolerance.orientation_deg=1 duration=53)
duet_scenario_variant(e1_constrained_005hz e1_tracking_constrained.yaml trajectory.frequency=0.05 duration=23)
duet_scenario_variant(e1_constrained_amplitude_045 e1_tracking_constrained.yaml
  trajectory.position_amplitude=0.45 duration=53)
duet_scenario_variant(e1_constrained_soft_damper e1_tracking_constrained.yaml
  ik.damper.omega_n=10 ik.damper.xi=1.5 duration=53)
duet_scenario_variant(e1_constrained_other_phase e1_tracking_constrained.yaml "trajectory.phase=[0.5, 0, 1.0]" duration=53)
duet_scenario_variant(e1_task_005hz e1_tracking_task.yaml trajectory.frequency=0.05 duration=23)

# the command line itself
add_test(NAME cli.no_subcommand_is_bad_usage COMMAND duet)
set_tests_properties(cli.no_subcommand_is_bad_usage PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.validate_shipped_scenarios COMMAND duet validate ${DUET_SCENARIOS})

# install/export: `cmake --install` then a separate project that finds duet with find_package
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND} -E env bash -c
    "set -e; p=${CMAKE_BINARY_DIR}/install-test; rm -rf $p; ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix $p/prefix >/dev/null; ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR}/tests/consumer -B $p/build -DCMAKE_PREFIX_PATH=$p/prefix >/dev/null; ${CMAKE_COMMAND} --build $p/build >/dev/null; $p/build/consumer")
set_tests_properties(install.find_package PROPERTIES LABELS "slow" TIMEOUT 600)

# interruption: SIGINT / SIGTERM finalise the log, the summary and the video
foreach(sig_code IN ITEMS "INT;130" "TERM;143")
  list(GET sig_code 0 sig)
  list(GET sig_code 1 code)
  add_test(NAME cli.interrupt_${sig}
    COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/interrupt.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}/scenarios/e1_tracking_constrained.yaml
            ${DUET_SCENARIO_RUNS}/interrupt_${sig} ${sig} ${code})
  set_tests_properties(cli.interrupt_${sig} PROPERTIES LABELS "slow" TIMEOUT 300)
endforeach()
