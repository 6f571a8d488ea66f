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

# E2 with the balance rows (docs/fidelity.md, "Not yet kept at the plant"): they never bind there,
# the claims hold
duet_scenario_variant(e2_press_constrained_balance e2_press_constrained.yaml ik.balance.enabled=true)
duet_scenario_variant(e2_tension_constrained_balance e2_tension_constrained.yaml ik.balance.enabled=true)

# E2's k is the calibration's at the stabilizer it runs with (docs/fidelity.md, "E2 and the
# stabilizer's stiffness"): at stabilizer.omega = 30 the shipped k (calibrated at 100) gives 2.2 of
# 5 N; calibrated again at each ω, tension and press keep their claims
foreach(kind IN ITEMS tension press)
  foreach(omega IN ITEMS 30 50 70 150)
    set(name e2_${kind}_constrained_omega_${omega}_recalibrated)
    add_test(NAME scenario.${name}
      COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/recalibrate.sh $<TARGET_FILE:duet>
              ${CMAKE_SOURCE_DIR}/scenarios/e2_calibrate_${kind}.yaml ${CMAKE_SOURCE_DIR}/scenarios/e2_${kind}_constrained.yaml
              ${DUET_SCENARIO_RUNS}/${name} ${omega})
    set_tests_properties(scenario.${name} PROPERTIES LABELS "scenario;slow" TIMEOUT 1800)
  endforeach()
endforeach()
