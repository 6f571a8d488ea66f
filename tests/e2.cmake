# E2 force variants (include from tests/CMakeLists.txt after cli.cmake, which defines
# duet_scenario_variant): the strip's tension claim at the other commanded forces, same calibrated
# k of e2_tension_constrained.yaml (the file itself runs f = 5 N); the task baseline at 3 N.
duet_scenario_variant(e2_tension_constrained_3N e2_tension_constrained.yaml "ik.spring.force=[0, 0, 3, 0, 0, 0]")
duet_scenario_variant(e2_tension_constrained_8N e2_tension_constrained.yaml "ik.spring.force=[0, 0, 8, 0, 0, 0]")
duet_scenario_variant(e2_tension_task_3N e2_tension_task.yaml "ik.spring.force=[0, 0, 3, 0, 0, 0]")
duet_scenario_variant(e2_tension_task_8N e2_tension_task.yaml "ik.spring.force=[0, 0, 8, 0, 0, 0]")
# the press claim at 5 and 15 N (the file runs 10 N), same calibrated k of e2_press_constrained.yaml;
# the task baseline drops a box at both
duet_scenario_variant(e2_press_constrained_5N e2_press_constrained.yaml "ik.spring.force=[0, 0, -5, 0, 0, 0]")
duet_scenario_variant(e2_press_constrained_15N e2_press_constrained.yaml "ik.spring.force=[0, 0, -15, 0, 0, 0]")
duet_scenario_variant(e2_press_task_5N e2_press_task.yaml "ik.spring.force=[0, 0, -5, 0, 0, 0]")
duet_scenario_variant(e2_press_task_15N e2_press_task.yaml "ik.spring.force=[0, 0, -15, 0, 0, 0]")

# E2 with the self-collision rows and the plant's self-contacts (docs/self_collision.md): the upper
# arms come within the influence distance of the chest, the rows never bind, the claims hold
duet_scenario_variant(e2_press_constrained_self_collision e2_press_constrained.yaml
                      ik.self_collision.enabled=true plant.self_contacts=true)
duet_scenario_variant(e2_tension_constrained_self_collision e2_tension_constrained.yaml
                      ik.self_collision.enabled=true plant.self_contacts=true)

# E2's k is the calibration's at the stabilizer it runs with (docs/fidelity.md, "E2 and the
# stabilizer's stiffness"): at stabilizer.omega = 30 the shipped k (calibrated at 100) gives 2.2 of
# 5 N; calibrated again at 30, the tension run keeps its claims
add_test(NAME scenario.e2_tension_constrained_omega_30_recalibrated
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/recalibrate.sh $<TARGET_FILE:duet>
          ${CMAKE_SOURCE_DIR}/scenarios/e2_calibrate_tension.yaml ${CMAKE_SOURCE_DIR}/scenarios/e2_tension_constrained.yaml
          ${DUET_SCENARIO_RUNS}/e2_tension_constrained_omega_30_recalibrated 30)
set_tests_properties(scenario.e2_tension_constrained_omega_30_recalibrated PROPERTIES LABELS "scenario;slow" TIMEOUT 1800)
