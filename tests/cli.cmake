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

# The method-comparison set (scenarios/compare/, docs/comparison.md) with its own method,
# constrained: the claims that hold. torque_speed's does not (the band is relaxed in 36 cycles,
# docs/comparison.md) and is not a test; e1 is scenario.e1_tracking_constrained under another name.
foreach(stem joint_limits reach)
  add_test(NAME scenario.compare_${stem}_constrained
           COMMAND duet run ${CMAKE_SOURCE_DIR}/scenarios/compare/${stem}.yaml --quiet --out ${DUET_SCENARIO_RUNS}/compare_${stem})
  set_tests_properties(scenario.compare_${stem}_constrained PROPERTIES LABELS "scenario" TIMEOUT 600)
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

# The families of docs/fidelity.md ("The band at the plant"), each run in full (the 0.01 Hz sine's
# whole period, 103 s; a faster sine's one period plus the 3 s approach), each against the
# scenario's own lines: the reference inside the band, the plant within the band + 1 mm / 0.2°, no
# plant joint more than 1 mrad past its limit.
# tolerances
duet_scenario_variant(e1_constrained_5mm_1deg e1_tracking_constrained.yaml
  ik.tolerance.position=0.005 ik.tolerance.orientation_deg=1)
duet_scenario_variant(e1_constrained_3mm_05deg e1_tracking_constrained.yaml
  ik.tolerance.position=0.003 ik.tolerance.orientation_deg=0.5)
# amplitudes (the command leaves the reach further)
duet_scenario_variant(e1_constrained_amplitude_045 e1_tracking_constrained.yaml trajectory.position_amplitude=0.45)
duet_scenario_variant(e1_constrained_amplitude_05 e1_tracking_constrained.yaml trajectory.position_amplitude=0.5)
# 0.5 m at 0.03 Hz, one period: the posture once swung round here (docs/reproduction.md)
duet_scenario_variant(e1_constrained_amplitude_05_003hz e1_tracking_constrained.yaml
  trajectory.position_amplitude=0.5 trajectory.frequency=0.03 duration=36.333)
# speeds: 0.05 Hz with 20°, 0.1 Hz with 25° (one period each), and 0.1 Hz at 3 mm / 0.5°
duet_scenario_variant(e1_constrained_005hz e1_tracking_constrained.yaml
  trajectory.frequency=0.05 trajectory.orientation_amplitude_deg=20 duration=23)
duet_scenario_variant(e1_constrained_01hz_25deg e1_tracking_constrained.yaml
  trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13)
duet_scenario_variant(e1_constrained_01hz_3mm_05deg e1_tracking_constrained.yaml
  trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13
  ik.tolerance.position=0.003 ik.tolerance.orientation_deg=0.5)
# phases from {0, π/8, π/4, π/2} per axis; [π/2, π/4, 0] at 0.4 m once made the reference outrun
# the joints' speed (the speed bound, docs/controller.md)
duet_scenario_variant(e1_constrained_other_phase e1_tracking_constrained.yaml "trajectory.phase=[0.5, 0, 1.0]")
duet_scenario_variant(e1_constrained_phase_pi8_pi2_pi4 e1_tracking_constrained.yaml
  "trajectory.phase=[0.39269908, 1.57079633, 0.78539816]")
duet_scenario_variant(e1_constrained_phase_pi2_pi4_0_amplitude_04 e1_tracking_constrained.yaml
  "trajectory.phase=[1.57079633, 0.78539816, 0]" trajectory.position_amplitude=0.4)
# the stabilizer's ω (arms and wrists) at both ends, with the fast sine
duet_scenario_variant(e1_constrained_omega_150_01hz e1_tracking_constrained.yaml
  stabilizer.omega=150 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13)
duet_scenario_variant(e1_constrained_omega_30 e1_tracking_constrained.yaml stabilizer.omega=30)
# ω = 30 on the fast sine, at 2°, with phases [π/4, π/8, π/2] and at 3 mm / 0.5°: kept since the |q̈|
# cap (docs/fidelity.md, "The acceleration cap"; without it rx + 0.23°, rz + 0.22°, 1.29 mm / 0.79°)
duet_scenario_variant(e1_constrained_omega_30_01hz e1_tracking_constrained.yaml
  stabilizer.omega=30 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13)
duet_scenario_variant(e1_constrained_omega_30_01hz_phase e1_tracking_constrained.yaml
  stabilizer.omega=30 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13
  "trajectory.phase=[0.78539816, 0.39269908, 1.57079633]")
duet_scenario_variant(e1_constrained_omega_30_01hz_3mm_05deg e1_tracking_constrained.yaml
  stabilizer.omega=30 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13
  ik.tolerance.position=0.003 ik.tolerance.orientation_deg=0.5)
# ω = 30 at 0.5 m, 3 mm / 0.5°, phases [π/4, π/8, π/2]: kept since the dampers brake no faster than
# the stabilizer follows (ik.damper.stabilizer_ratio 3: ω_n 10 in place of 20; before, the plant
# reached 1.78 times the band; docs/fidelity.md, "The dampers and the stabilizer")
duet_scenario_variant(e1_constrained_omega_30_01hz_05m_3mm_05deg_phase e1_tracking_constrained.yaml
  stabilizer.omega=30 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13
  trajectory.position_amplitude=0.5 ik.tolerance.position=0.003 ik.tolerance.orientation_deg=0.5
  "trajectory.phase=[0.78539816, 0.39269908, 1.57079633]")
# the band damper at ω_n = 10, ξ = 1 on the fast sine: tipped the robot over before the cap
# (cli.tip_over_is_reported keeps that run)
duet_scenario_variant(e1_constrained_damper_10_01hz e1_tracking_constrained.yaml
  ik.damper.omega_n=10 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13)
# ik.tracking_margin 0.05 rad/s on the orientation rows (0.0955° at ω = 30): the reference keeps that
# far inside its band (its line: 2° − 0.095°) and the plant keeps the claim (docs/fidelity.md)
duet_scenario_variant(e1_constrained_omega_30_01hz_tracking_margin e1_tracking_constrained.yaml
  stabilizer.omega=30 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13
  "ik.tracking_margin=[0, 0, 0, 0.05, 0.05, 0.05]"
  "expect.1=relative_error.reference.max_abs <= [0.015, 0.015, 0.015, 1.905, 1.905, 1.905]")
# the E1 map's 0.5 m, 5 mm / 1°, 0.1 Hz member (sweeps/e1_guarantee_map.yaml) with the balance rows:
# without them (at 827aa11, before E1's joint-limit damper at 10 rad/s) the base tipped onto a caster
# and landed again, and the jolt took torso_pitch 1.22 mrad past its limit (docs/fidelity.md, "Balance")
duet_scenario_variant(e1_constrained_amplitude_05_5mm_1deg_01hz_balance e1_tracking_constrained.yaml
  trajectory.position_amplitude=0.5 ik.tolerance.position=0.005 ik.tolerance.orientation_deg=1
  trajectory.frequency=0.1 duration=13 ik.balance.enabled=true)
# the plant at 0.1 ms (fidelity.convergence_* runs E1 itself at the four steps)
duet_scenario_variant(e1_constrained_plant_01ms_01hz e1_tracking_constrained.yaml
  control.substeps=10 trajectory.frequency=0.1 trajectory.orientation_amplitude_deg=25 duration=13)
duet_scenario_variant(e1_constrained_plant_01ms_amplitude_05 e1_tracking_constrained.yaml
  control.substeps=10 trajectory.position_amplitude=0.5)
# sensor noise 1e-4 rad with one cycle of latency, at the scenario's ω and at 150 rad/s
duet_scenario_variant(e1_constrained_noise_latency e1_tracking_constrained.yaml
  faults.noise.position=1e-4 faults.latency=1)
duet_scenario_variant(e1_constrained_noise_latency_omega_150 e1_tracking_constrained.yaml
  faults.noise.position=1e-4 faults.latency=1 stabilizer.omega=150)
duet_scenario_variant(e1_constrained_soft_damper e1_tracking_constrained.yaml ik.damper.omega_n=10 ik.damper.xi=1.5)
# the sine carries the left forearm 0.15 m into the chest near t = 81 s: with the plant's
# self-contacts and the self-collision rows the reference stays 2 cm clear, the claims hold, no
# contact (docs/self_collision.md)
duet_scenario_variant(e1_constrained_self_collision e1_tracking_constrained.yaml
  plant.self_contacts=true ik.self_collision.enabled=true "expect.4=self_collision.contact_cycles == 0")
duet_scenario_variant(e1_task_005hz e1_tracking_task.yaml trajectory.frequency=0.05 duration=23)

# Faults (docs/faults.md). Sensor noise σ = 1e-4 rad, 2 cycles of latency and 1 % lost packets
# together: the reference keeps its band (it does not depend on the sensors) and the plant keeps
# the scenario's own claim, with a stabilizer slow enough for a 2-cycle delay (ω = 60 rad/s, the
# torso 40; at the torso's 60 the torso pitch rings from t ≈ 79 s, 15,000 saturated cycles).
duet_scenario_variant(e1_constrained_sensor_faults e1_tracking_constrained.yaml
  faults.latency=2 faults.drop_rate=0.01 faults.noise.position=1e-4 stabilizer.omega=60 stabilizer.omega_torso=40)
# NaN for 10 cycles, +inf for 3: never a non-finite torque (that would end the run, exit 3), the
# IK holds on the last finite reading for exactly those cycles, the claim holds
duet_scenario_variant(e1_constrained_nonfinite_burst e1_tracking_constrained.yaml
  "faults.nonfinite=[{start: 10, cycles: 10}, {start: 15, cycles: 3, value: inf}]"
  "expect.4=faults.safe_hold_cycles == 13")
# 20 N on the right hand for 0.2 s: recovered, no joint past its limit by more than the plant's own
# 0.5 mrad without a push (where the reference rides a limit, MuJoCo's soft limit gives a little)
duet_scenario_variant(e1_constrained_push e1_tracking_constrained.yaml
  "faults.push={hand: right, force: [0, 20, 0], start: 10, duration: 0.2}"
  "expect.2=faults.pushes_recovered == 1" "expect.4=joint_limits.max_violation_plant <= 0.001")
# 5 control cycles lost: the plant holds the last torque
duet_scenario_variant(e1_constrained_skipped_cycles e1_tracking_constrained.yaml
  "faults.skip={start: 10, cycles: 5}" "expect.4=faults.skipped_cycles == 5")
# the plant heavier than the controller's model: every link 10 % heavier and 0.5 kg in each hand,
# the whole 103 s, the scenario's own claim at the plant (docs/faults.md, docs/fidelity.md)
duet_scenario_variant(e1_constrained_model_error e1_tracking_constrained.yaml
  "faults.model_error={mass_scale: 1.1, payload: 0.5}")
# and lighter: every link 10 % lighter, still 0.5 kg in each hand
duet_scenario_variant(e1_constrained_model_light e1_tracking_constrained.yaml
  "faults.model_error={mass_scale: 0.9, payload: 0.5}")
# and their log rows carry no QP figures of the cycle before
add_test(NAME cli.skipped_cycles_log
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/skipped_cycles_log.sh $<TARGET_FILE:duet>
          ${CMAKE_SOURCE_DIR}/scenarios/e1_tracking_constrained.yaml ${DUET_SCENARIO_RUNS}/skipped_cycles_log)
set_tests_properties(cli.skipped_cycles_log PROPERTIES TIMEOUT 300)
# the right shoulder pitch delivers a tenth of its T-N curve: the run completes, the cuts are counted,
# the reference keeps its claims; the plant cannot keep its own (the arm sags 0.13 rad past a limit)
duet_scenario_variant(e1_constrained_weak_shoulder e1_tracking_constrained.yaml
  "faults.weak_actuator={joints: [r_shoulder_pitch], scale: 0.1}"
  "expect.2=faults.weak_actuator_clamped_cycles > 0"
  "expect.5=interrupted == 0")

# every shipped scenario at a plant step of 0.1 ms keeps its own expect: lines (docs/fidelity.md, "In
# CTest"): those fidelity.convergence_* does not run; compare/torque_speed's claim fails at every
# step (docs/comparison.md) and is not a test
foreach(file IN ITEMS e2_calibrate_tension.yaml e2_calibrate_press.yaml e3_self_collision_off.yaml
                      e3_self_collision_on.yaml compare/joint_limits.yaml compare/reach.yaml compare/e1.yaml)
  string(REPLACE "/" "_" stem ${file})
  string(REPLACE ".yaml" "" stem ${stem})
  duet_scenario_variant(${stem}_plant_01ms ${file} control.substeps=10)
endforeach()

# the command line itself
add_test(NAME cli.no_subcommand_is_bad_usage COMMAND duet)
set_tests_properties(cli.no_subcommand_is_bad_usage PROPERTIES WILL_FAIL TRUE)
file(GLOB DUET_COMPARE_SCENARIOS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/compare/*.yaml)
add_test(NAME cli.validate_shipped_scenarios COMMAND duet validate ${DUET_SCENARIOS} ${DUET_COMPARE_SCENARIOS})

# duet bench e1 runs and its figures agree with each other (speed is not asserted)
add_test(NAME cli.bench_e1 COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/bench_e1.sh $<TARGET_FILE:duet>)
set_tests_properties(cli.bench_e1 PROPERTIES TIMEOUT 300)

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

# duet compare on the method-comparison set without E1 (its 103 s per method are the docs' run,
# docs/comparison.md): the three short scenarios with the five methods, twice, same rows but timing
add_test(NAME cli.compare_short_set_is_deterministic
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/compare.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR} ${DUET_SCENARIO_RUNS}/compare
          ${CMAKE_SOURCE_DIR}/scenarios/compare/joint_limits.yaml ${CMAKE_SOURCE_DIR}/scenarios/compare/reach.yaml
          ${CMAKE_SOURCE_DIR}/scenarios/compare/torque_speed.yaml)
set_tests_properties(cli.compare_short_set_is_deterministic PROPERTIES TIMEOUT 600)

# determinism: the same scenario and seed give the same log byte for byte; memory stays flat
add_test(NAME cli.determinism
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/determinism.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}/scenarios/e1_tracking_constrained.yaml
          ${DUET_SCENARIO_RUNS}/determinism)
set_tests_properties(cli.determinism PROPERTIES LABELS "slow" TIMEOUT 600)
add_test(NAME cli.memory_flat
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/memory.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}/scenarios/e1_tracking_constrained.yaml
          ${DUET_SCENARIO_RUNS}/memory)
set_tests_properties(cli.memory_flat PROPERTIES LABELS "slow" TIMEOUT 1800)

# convergence with the physics step (docs/fidelity.md): each run at plant steps of 1, 0.5, 0.25 and
# 0.1 ms gives the plant figures of 0.1 ms within 0.5 mm / 0.05° (E2 also the force within 2 % of f),
# and passes its own expect: lines; every scenario in full
foreach(name e1_tracking_constrained e1_tracking_task e2_tension_constrained e2_tension_task
             e2_press_constrained e2_press_task)
  set(force_tolerance 0.02)
  if(name MATCHES "^e1_")
    set(force_tolerance -)
  endif()
  add_test(NAME fidelity.convergence_${name}
    COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/convergence.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}/scenarios/${name}.yaml
            ${DUET_SCENARIO_RUNS}/convergence_${name} 0.0005 0.05 ${force_tolerance})
  set_tests_properties(fidelity.convergence_${name} PROPERTIES LABELS "slow" TIMEOUT 1800)
endforeach()

# the size rules of docs/architecture.md: no source file over 600 lines, no function over 100
add_test(NAME style.sizes COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_sizes.py ${CMAKE_SOURCE_DIR})

# duet sweep (docs/sweeps.md) on a short 24-run sweep (3 s runs: the backends, not E1's claim):
# GNU parallel killed half-way and resumed reruns exactly the runs not complete; run-one writes what
# duet run writes. Slurm for real on a one-node cluster of this machine (scripts/slurm-localhost):
# the same sweep gives the same log.csv run by run as GNU parallel; skipped (77) only where the
# daemons cannot start, saying why.
add_test(NAME cli.sweep_parallel_resume
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/sweep_resume.sh $<TARGET_FILE:duet>
          ${CMAKE_SOURCE_DIR}/tests/data/sweeps/short_24.yaml ${DUET_SCENARIO_RUNS}/sweep_resume)
set_tests_properties(cli.sweep_parallel_resume PROPERTIES LABELS "sweep" TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME cli.sweep_slurm_matches_parallel
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/sweep_slurm.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}
          ${CMAKE_SOURCE_DIR}/tests/data/sweeps/short_24.yaml ${DUET_SCENARIO_RUNS}/sweep_slurm)
set_tests_properties(cli.sweep_slurm_matches_parallel PROPERTIES LABELS "sweep" TIMEOUT 600 SKIP_RETURN_CODE 77)

# the family's corners (docs/fidelity.md): sweeps/e1_family_corners.yaml in full, 96 runs, its table
# against the one in docs/fidelity.md (pass counts and relaxed cycles exactly)
add_test(NAME fidelity.e1_family_corners
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/corners.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}
          ${DUET_SCENARIO_RUNS}/e1_family_corners)
set_tests_properties(fidelity.e1_family_corners PROPERTIES LABELS "sweep;slow" TIMEOUT 1800 SKIP_RETURN_CODE 77)
# a sample of the families (docs/fidelity.md): sweeps/e1_family_sample.yaml in full, 40 random members
# drawn by scripts/draw_family_sample.py, its table checked against docs/fidelity.md
add_test(NAME fidelity.e1_family_sample
  COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/sample.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}
          ${DUET_SCENARIO_RUNS}/e1_family_sample)
set_tests_properties(fidelity.e1_family_sample PROPERTIES LABELS "sweep;slow" TIMEOUT 1800 SKIP_RETURN_CODE 77)

# a finding kept as a test (docs/fidelity.md, "The acceleration cap"): without the |q̈| cap (and
# without the balance rows, off by default) and with the posture task at 1e-4 (E1's until the
# sample of the families), the band damper at ω_n = 10, ξ = 1 on the 0.1 Hz / 25° sine tips the robot
# over; the run fails its plant claims and its verdict says the robot fell. With the cap or with the
# posture at E1's 1e-3 the same run keeps its claims: scenario.e1_constrained_damper_10_01hz
add_test(NAME cli.tip_over_is_reported
  COMMAND $<TARGET_FILE:duet> run ${CMAKE_SOURCE_DIR}/scenarios/e1_tracking_constrained.yaml --no-timing
          --out ${DUET_SCENARIO_RUNS}/tip_over --set trajectory.frequency=0.1 --set trajectory.orientation_amplitude_deg=25
          --set duration=13 --set ik.damper.omega_n=10 --set ik.joint_limits.qdd_max=off --set ik.weights.posture=1e-4)
set_tests_properties(cli.tip_over_is_reported PROPERTIES PASS_REGULAR_EXPRESSION "the robot tipped over: its base leaned")
