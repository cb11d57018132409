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
  # Stored files the tests read (e.g. a checkpoint of an older format).
  target_compile_definitions(verification_tests PRIVATE DEMBREAK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/verification/data")
  # The VTK test inflates the compressed arrays itself.
  target_link_libraries(verification_tests PRIVATE ZLIB::ZLIB)
endif()

# The layering of ARCHITECTURE.md ("Layering") in the includes of src/: the table is read from the
# document itself; the self-test runs the check on small trees that break it, which must fail.
add_test(NAME architecture.include_layering
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_layering.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.include_layering_self_test
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_layering.py --self-test)
set_tests_properties(architecture.include_layering architecture.include_layering_self_test PROPERTIES
                     TIMEOUT 60 LABELS unit)

# The scenario reference's parameter table in docs/user-guide.md is `dembreak describe-parameters`
# between its markers: a description changed without the docs (or the reverse) fails here.
add_test(NAME docs.parameter_reference
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_parameter_docs.py $<TARGET_FILE:dembreak>
                 ${PROJECT_SOURCE_DIR}/docs/user-guide.md)
set_tests_properties(docs.parameter_reference PROPERTIES TIMEOUT 60 LABELS unit)

# The contact law's loop vectorised in every instantiation (GCC; skipped for other compilers).
add_test(NAME build.law_vectorised
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_vectorised.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(build.law_vectorised PROPERTIES TIMEOUT 600 LABELS build SKIP_RETURN_CODE 77)

# The checks that read VTK files with VTK's reader run on Debian's Python, where python3-vtk9 installs
# (the figure stage's rule); another Python with the vtk module may be given.
if(EXISTS /usr/bin/python3)
  set(DEMBREAK_VTK_PYTHON_DEFAULT /usr/bin/python3)
else()
  set(DEMBREAK_VTK_PYTHON_DEFAULT python3)
endif()
set(DEMBREAK_VTK_PYTHON ${DEMBREAK_VTK_PYTHON_DEFAULT} CACHE STRING "Python with VTK's module (python3-vtk9) for the VTK checks")

# Command-line regression tests: determinism and bad input, through the real binary.
add_test(NAME cli.regression
         COMMAND ${CMAKE_COMMAND} -E env DEMBREAK=$<TARGET_FILE:dembreak> "DEMBREAK_SANITIZE=${DEMBREAK_SANITIZE}"
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/cli_regression.sh ${CMAKE_CURRENT_SOURCE_DIR}/regression)
if(DEMBREAK_SANITIZE)
  set_tests_properties(cli.regression PROPERTIES TIMEOUT 900)  # the sanitized binary is 3-5 × slower
else()
  set_tests_properties(cli.regression PROPERTIES TIMEOUT 300)
endif()

# Bad input, probed (docs/verification.md): every key of a few scenarios set to non-finite,
# negative, absurd, mistyped and mis-united values, malformed TOML, bad command lines, filesystem
# failures and mutated checkpoints; fails on any NaN output, internal error, crash, hang or
# undocumented exit code. The full probe (about 3,600 inputs, 3 min) is `tools/probe_inputs.py`
# without --quick.
add_test(NAME probe.inputs
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/probe_inputs.py $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios --quick --timeout 60
                 --specimen ${CMAKE_BINARY_DIR}/fixtures/quick-specimen/specimen.ckpt
                 --work ${CMAKE_BINARY_DIR}/fixtures/probe-inputs --list ${CMAKE_BINARY_DIR}/fixtures/probe-inputs.tsv)
set_tests_properties(probe.inputs PROPERTIES FIXTURES_REQUIRED quick_specimen TIMEOUT 300)

# Two-body verification through the command line (docs/verification.md, "Two-body tests"): two
# placed balls bonded and turned at a prescribed spin (bending, pure bending, twist) against the
# parallel bond's closed forms, its failure loads, the same pair from a CSV file, a resume inside
# the prescribed cycling, and a ball held at a velocity under gravity, then released.
add_test(NAME verification.two_body
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_two_body.py $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios ${CMAKE_BINARY_DIR}/fixtures/two-body)
set_tests_properties(verification.two_body PROPERTIES TIMEOUT 120)

# The quick specimen is generated once and shared by the tests that need one (ctest fixture).
set(QUICK_SPECIMEN_DIR ${CMAKE_BINARY_DIR}/fixtures/quick-specimen)
add_test(NAME specimen.quick.generate
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/quick-specimen.toml
                 --out ${QUICK_SPECIMEN_DIR} --quiet)
set_tests_properties(specimen.quick.generate PROPERTIES FIXTURES_SETUP quick_specimen TIMEOUT 600 LABELS specimen)
add_test(NAME specimen.quick.checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_specimen.py ${QUICK_SPECIMEN_DIR} 1500 6000)
set_tests_properties(specimen.quick.checks PROPERTIES FIXTURES_REQUIRED quick_specimen TIMEOUT 60 LABELS specimen)

# The compaction cap (README, "Breakout"): the quick specimen loaded isotropically to 70 MPa and
# back, with the study's crushing and with repacking fragments (crushed_radius_factor 0.95).
foreach(variant IN ITEMS study repacking)
  set(extra "")
  if(variant STREQUAL "repacking")
    set(extra --set crushing.crushed_radius_factor=0.95)
  endif()
  add_test(NAME crushing.quick.cap_${variant}
           COMMAND $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/hydrostatic-cap.toml
                   --set specimen=${QUICK_SPECIMEN_DIR}/specimen.ckpt ${extra}
                   --out ${CMAKE_BINARY_DIR}/fixtures/cap-${variant} --threads 1 --quiet)
  set_tests_properties(crushing.quick.cap_${variant} PROPERTIES FIXTURES_REQUIRED quick_specimen
                       FIXTURES_SETUP cap_${variant} TIMEOUT 300 LABELS crushing)
endforeach()
add_test(NAME crushing.quick.cap_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_compaction_cap.py
                 ${CMAKE_BINARY_DIR}/fixtures/cap-study ${CMAKE_BINARY_DIR}/fixtures/cap-repacking)
set_tests_properties(crushing.quick.cap_checks PROPERTIES FIXTURES_REQUIRED "cap_study;cap_repacking" TIMEOUT 60
                     LABELS crushing)

# Grain-size distribution (docs/model.md §10.3 `psd`): the quick specimen's curve in summary.json and
# psd.csv recounted from its radii (dumped from its checkpoint), and a table packed and recounted.
add_test(NAME specimen.quick.psd_dump
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/psd-dump.toml
                 --set specimen=${QUICK_SPECIMEN_DIR}/specimen.ckpt --out ${CMAKE_BINARY_DIR}/fixtures/quick-psd-dump --quiet)
set_tests_properties(specimen.quick.psd_dump PROPERTIES FIXTURES_REQUIRED quick_specimen FIXTURES_SETUP quick_psd_dump
                     TIMEOUT 60 LABELS specimen)
add_test(NAME specimen.quick.psd_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_psd.py ${QUICK_SPECIMEN_DIR}
                 ${CMAKE_BINARY_DIR}/fixtures/quick-psd-dump/vtk/specimen_particles.vtp)
set_tests_properties(specimen.quick.psd_checks PROPERTIES FIXTURES_REQUIRED "quick_specimen;quick_psd_dump" TIMEOUT 60
                     LABELS specimen)
set(PSD_TABLE_DIR ${CMAKE_BINARY_DIR}/fixtures/psd-table)
add_test(NAME psd.table_pack
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/psd-table.toml
                 --out ${PSD_TABLE_DIR} --quiet)
set_tests_properties(psd.table_pack PROPERTIES FIXTURES_SETUP psd_table TIMEOUT 60)
add_test(NAME psd.table_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_psd.py ${PSD_TABLE_DIR}
                 ${PSD_TABLE_DIR}/vtk/specimen_particles.vtp --sampling)
set_tests_properties(psd.table_checks PROPERTIES FIXTURES_REQUIRED psd_table TIMEOUT 60)

# Study scale, on request only (`ctest -L study`): the study's 18 × 18 × 2 cm specimen.
set(CASTLEGATE_SPECIMEN_DIR ${CMAKE_BINARY_DIR}/fixtures/castlegate-specimen)
add_test(NAME study.castlegate_specimen.generate
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/castlegate-specimen.toml
                 --out ${CASTLEGATE_SPECIMEN_DIR} --quiet)
set_tests_properties(study.castlegate_specimen.generate PROPERTIES FIXTURES_SETUP castlegate_specimen
                     TIMEOUT 14400 LABELS study)
add_test(NAME study.castlegate_specimen.checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_specimen.py ${CASTLEGATE_SPECIMEN_DIR} 100000 140000)
set_tests_properties(study.castlegate_specimen.checks PROPERTIES FIXTURES_REQUIRED castlegate_specimen
                     TIMEOUT 60 LABELS study)

# A drilled state of the quick fixture <case> (kirsch or risnes) measured again against the analytic
# field for the quick triaxial run's own ν (and C, φ) via properties_from.
function(add_material_comparison case)
  set(dir ${CMAKE_BINARY_DIR}/fixtures)
  add_test(NAME specimen.quick.${case}_material
           COMMAND $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-${case}-material.toml
                   --set specimen=${dir}/quick-${case}/drilled.ckpt
                   --set stages.0.${case}.properties_from=${dir}/quick-triaxial/summary.json
                   --out ${dir}/quick-${case}-material --quiet)
  set_tests_properties(specimen.quick.${case}_material PROPERTIES FIXTURES_REQUIRED "quick_${case};quick_triaxial"
                       FIXTURES_SETUP quick_${case}_material TIMEOUT 120 LABELS "specimen;triaxial")
  add_test(NAME specimen.quick.${case}_material_checks
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_material_comparison.py
                   ${dir}/quick-${case}-material ${dir}/quick-${case} ${dir}/quick-triaxial/summary.json
                   $<TARGET_FILE:dembreak>)
  set_tests_properties(specimen.quick.${case}_material_checks PROPERTIES FIXTURES_REQUIRED quick_${case}_material
                       TIMEOUT 60 LABELS "specimen;triaxial")
endfunction()

# Drilling the shared quick specimen under an anisotropic far field (elastic, unbreakable bonds).
add_test(NAME specimen.quick.drill_kirsch
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-kirsch.toml
                 --set specimen=${QUICK_SPECIMEN_DIR}/specimen.ckpt --out ${CMAKE_BINARY_DIR}/fixtures/quick-kirsch --quiet)
set_tests_properties(specimen.quick.drill_kirsch PROPERTIES FIXTURES_REQUIRED quick_specimen
                     FIXTURES_SETUP quick_kirsch TIMEOUT 300 LABELS specimen)
add_test(NAME specimen.quick.drill_kirsch_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_wall_stress.py ${CMAKE_BINARY_DIR}/fixtures/quick-kirsch 12 0.85)
set_tests_properties(specimen.quick.drill_kirsch_checks PROPERTIES FIXTURES_REQUIRED quick_kirsch TIMEOUT 60 LABELS specimen)
add_material_comparison(kirsch)

# Study scale, on request: the study's elastic verification (Fig. 4) on the Castlegate specimen.
add_test(NAME study.verify_kirsch
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/verify-kirsch.toml
                 --set specimen=${CASTLEGATE_SPECIMEN_DIR}/specimen.ckpt --out ${CMAKE_BINARY_DIR}/fixtures/verify-kirsch --quiet)
set_tests_properties(study.verify_kirsch PROPERTIES FIXTURES_REQUIRED castlegate_specimen FIXTURES_SETUP verify_kirsch
                     TIMEOUT 14400 LABELS study)
add_test(NAME study.verify_kirsch.checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_wall_stress.py ${CMAKE_BINARY_DIR}/fixtures/verify-kirsch 8 0.9)
set_tests_properties(study.verify_kirsch.checks PROPERTIES FIXTURES_REQUIRED verify_kirsch TIMEOUT 60 LABELS study)

# The hollow-cylinder verification (Fig. 5) at small scale, genesis included (quick-risnes.toml
# states the scaling); its check is looser than the study-scale one (15 % instead of 10 %).
add_test(NAME specimen.quick.risnes
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-risnes.toml
                 --out ${CMAKE_BINARY_DIR}/fixtures/quick-risnes --quiet)
set_tests_properties(specimen.quick.risnes PROPERTIES FIXTURES_SETUP quick_risnes TIMEOUT 600 LABELS specimen)
add_test(NAME specimen.quick.risnes_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_radial_profile.py ${CMAKE_BINARY_DIR}/fixtures/quick-risnes 0.15)
set_tests_properties(specimen.quick.risnes_checks PROPERTIES FIXTURES_REQUIRED quick_risnes TIMEOUT 60 LABELS specimen)
add_material_comparison(risnes)

# Study scale, on request: the hollow cylinder of the study (R_o = 80 mm, R_i = 8 mm).
add_test(NAME study.verify_risnes
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/verify-risnes.toml
                 --out ${CMAKE_BINARY_DIR}/fixtures/verify-risnes --quiet)
set_tests_properties(study.verify_risnes PROPERTIES FIXTURES_SETUP verify_risnes TIMEOUT 14400 LABELS study)
add_test(NAME study.verify_risnes.checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_radial_profile.py ${CMAKE_BINARY_DIR}/fixtures/verify-risnes 0.10)
set_tests_properties(study.verify_risnes.checks PROPERTIES FIXTURES_REQUIRED verify_risnes TIMEOUT 60 LABELS study)

# Breakout analysis (docs/model.md §9), VTK output and the Fig. 6/7 pictures on the shared quick
# specimen: with weakened bonds (damage after drilling) and, as §9's control run, unbreakable ones.
foreach(variant damaged control)
  if(variant STREQUAL "control")
    set(BREAKOUT_SET --set stages.0.factor=1000)
  else()
    set(BREAKOUT_SET)
  endif()
  add_test(NAME specimen.quick.breakout_${variant}
           COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                   $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-breakout.toml
                   --set specimen=${QUICK_SPECIMEN_DIR}/specimen.ckpt ${BREAKOUT_SET}
                   --out ${CMAKE_BINARY_DIR}/fixtures/quick-breakout-${variant} --quiet)
  set_tests_properties(specimen.quick.breakout_${variant} PROPERTIES FIXTURES_REQUIRED quick_specimen
                       FIXTURES_SETUP quick_breakout_${variant} TIMEOUT 300 LABELS specimen)
  add_test(NAME specimen.quick.breakout_${variant}_checks
           COMMAND ${DEMBREAK_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_breakout.py
                   ${CMAKE_BINARY_DIR}/fixtures/quick-breakout-${variant} ${variant})
  set_tests_properties(specimen.quick.breakout_${variant}_checks PROPERTIES FIXTURES_REQUIRED quick_breakout_${variant}
                       TIMEOUT 60 LABELS specimen)
endforeach()
add_test(NAME specimen.quick.breakout_bad_input
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_breakout_errors.py $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/bad/breakout_not_drilled.toml
                 ${QUICK_SPECIMEN_DIR}/specimen.ckpt ${CMAKE_BINARY_DIR}/fixtures/quick-breakout-bad)
set_tests_properties(specimen.quick.breakout_bad_input PROPERTIES FIXTURES_REQUIRED quick_specimen TIMEOUT 120
                     LABELS specimen)

# The quick breakout of examples/quick-breakout.toml (genesis included; what `make demo` runs)
# against its control run without bond failure or crushing, whose largest compaction sets the
# band threshold (docs/model.md §9 step 2), and the quick-case acceptance: damage along σh, and a
# band by the porosity rule that compacted below the specimen's porosity and below the same cells
# before drilling. For the example's seed in the suite. Seeds 7 and 11 carry the label `open`: on
# this 6 × 6 × 1 cm slab (walls 5 a from the axis) their specimens find no porosity-rule band
# touching the wall above their control runs' thresholds (2 × 0.011 and 2 × 0.0075), and the damage
# of seed 11 spreads to the walls (docs/breakout.md, the quick sensitivity table).
set(QUICK_CONTROL_SET --set stages.crushing-on.enabled=false --set stages.crushing-drill.enabled=false
                      --set stages.bond-failure.failure=false)
foreach(seed 2024 7 11)
  if(seed STREQUAL "2024")
    set(tag "")
    set(labels breakout)
  else()
    set(tag "_seed${seed}")
    set(labels "breakout;open")
  endif()
  add_test(NAME breakout.quick.control${tag}
           COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/quick-breakout.toml
                   --out ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control${tag} --quiet --set seed=${seed}
                   ${QUICK_CONTROL_SET})
  set_tests_properties(breakout.quick.control${tag} PROPERTIES FIXTURES_SETUP breakout_quick_control${tag}
                       TIMEOUT 600 LABELS "${labels}")
  set(QUICK_RUN_SET --set seed=${seed}
                    --set stages.breakout.control=${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control${tag})
  if(seed STREQUAL "2024")
    # Every 1100th step kept as checkpoint-STEP-STAGE.ckpt, for the resume proof below, which also
    # compares the VTK frames written every 5500 steps.
    list(APPEND QUICK_RUN_SET --set output.checkpoint_interval=1100 --set output.keep_checkpoints=true
                              --set output.vtk_interval=5500)
  endif()
  add_test(NAME breakout.quick.run${tag}
           COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/quick-breakout.toml
                   --out ${CMAKE_BINARY_DIR}/fixtures/breakout-quick${tag} --quiet ${QUICK_RUN_SET})
  set_tests_properties(breakout.quick.run${tag} PROPERTIES FIXTURES_SETUP breakout_quick_run${tag}
                       FIXTURES_REQUIRED breakout_quick_control${tag} TIMEOUT 600 LABELS "${labels}")
  foreach(part damage band)
    set(extra "")
    if(part STREQUAL "band")
      set(extra "--compacted")
    endif()
    add_test(NAME breakout.quick.${part}${tag}
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_quick_breakout.py ${part}
                     ${CMAKE_BINARY_DIR}/fixtures/breakout-quick${tag}
                     ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control${tag} ${extra})
    set_tests_properties(breakout.quick.${part}${tag} PROPERTIES
                         FIXTURES_REQUIRED "breakout_quick_run${tag};breakout_quick_control${tag}" TIMEOUT 60
                         LABELS "${labels}")
  endforeach()
endforeach()
# Resume proof (README, "Checkpoints"): the quick breakout resumed from a periodic checkpoint
# inside the floater removal, the far-field servo and the drilling ends with every output file
# byte-identical to the uninterrupted run; every stage with a checkpoint under the label `study`.
foreach(scope suite study)
  if(scope STREQUAL "suite")
    set(which --stages floaters,far-field,drill)
    set(labels breakout)
  else()
    set(which --all)
    set(labels study)
  endif()
  add_test(NAME breakout.quick.resume_${scope}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_resume.py $<TARGET_FILE:dembreak>
                   ${PROJECT_SOURCE_DIR}/examples/quick-breakout.toml ${CMAKE_BINARY_DIR}/fixtures/breakout-quick
                   ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-resume-${scope} ${which}
                   -- --set seed=2024 --set stages.breakout.control=${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control
                   --set output.checkpoint_interval=1100 --set output.keep_checkpoints=true --set output.vtk_interval=5500)
  set_tests_properties(breakout.quick.resume_${scope} PROPERTIES
                       FIXTURES_REQUIRED "breakout_quick_run;breakout_quick_control" TIMEOUT 900 LABELS "${labels}")
endforeach()
# The breakout stage's `control` option (§9 step 2's threshold from a control run) on the same
# two runs, and its bad input.
add_test(NAME breakout.quick.control_threshold
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_breakout_control.py $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/breakout-reanalyse.toml
                 ${CMAKE_BINARY_DIR}/fixtures/breakout-quick ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control
                 ${CMAKE_BINARY_DIR}/fixtures/breakout-control-threshold)
set_tests_properties(breakout.quick.control_threshold PROPERTIES
                     FIXTURES_REQUIRED "breakout_quick_run;breakout_quick_control" TIMEOUT 300 LABELS breakout)
# The study's literal crushing rule (stiffness halved and recovering, Weibull 60 MPa, no
# repacking: examples/castlegate-breakout-study-rule.toml on the quick slab): it damages the rock
# along σh, but the far field already crushes a large part of the grains (README, "Breakout").
add_test(NAME breakout.quick.study_rule_run
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${PROJECT_SOURCE_DIR}/examples/quick-breakout.toml
                 --out ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-study-rule --quiet
                 --set crushing.crushed_radius_factor=1 --set crushing.strength_distribution=weibull
                 --set "crushing.mean_strength=60 MPa"
                 --set stages.breakout.control=${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control)
set_tests_properties(breakout.quick.study_rule_run PROPERTIES FIXTURES_SETUP breakout_quick_study_rule
                     FIXTURES_REQUIRED breakout_quick_control TIMEOUT 600 LABELS breakout)
add_test(NAME breakout.quick.study_rule_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_quick_breakout.py study_rule
                 ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-study-rule ${CMAKE_BINARY_DIR}/fixtures/breakout-quick-control)
set_tests_properties(breakout.quick.study_rule_checks PROPERTIES
                     FIXTURES_REQUIRED "breakout_quick_study_rule;breakout_quick_control" TIMEOUT 60 LABELS breakout)

# Force and VTK output (docs/user-guide.md, `forces` and `vtk` stages, `[output] vtk_*`) on a small
# bonded packing loaded until some bonds break: the force tables against summary.json and closed
# forms; every VTK file read by VTK's reader and checked against summary.json, the history, the
# crack log and the force tables, for the compressed default and, rerun, binary uncompressed and
# ASCII; and a resume inside the expansion and the settling, frames and collection included.
set(FORCES_VTK ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/forces-vtk.toml)
set(FORCES_VTK_SET --set output.checkpoint_interval=600 --set output.keep_checkpoints=true)
add_test(NAME output.forces_vtk.run
         COMMAND $<TARGET_FILE:dembreak> run --overwrite ${FORCES_VTK} --out ${CMAKE_BINARY_DIR}/fixtures/forces-vtk
                 --quiet ${FORCES_VTK_SET})
set_tests_properties(output.forces_vtk.run PROPERTIES FIXTURES_SETUP forces_vtk TIMEOUT 120 LABELS output)
add_test(NAME output.forces_vtk.forces
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_forces.py ${CMAKE_BINARY_DIR}/fixtures/forces-vtk)
add_test(NAME output.forces_vtk.vtk_files
         COMMAND ${DEMBREAK_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_vtk_output.py $<TARGET_FILE:dembreak>
                 ${FORCES_VTK} ${CMAKE_BINARY_DIR}/fixtures/forces-vtk ${CMAKE_BINARY_DIR}/fixtures/forces-vtk-encodings
                 -- ${FORCES_VTK_SET})
add_test(NAME output.forces_vtk.resume
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_resume.py $<TARGET_FILE:dembreak> ${FORCES_VTK}
                 ${CMAKE_BINARY_DIR}/fixtures/forces-vtk ${CMAKE_BINARY_DIR}/fixtures/forces-vtk-resume
                 --stages expand,settle -- ${FORCES_VTK_SET})
set_tests_properties(output.forces_vtk.forces output.forces_vtk.vtk_files output.forces_vtk.resume PROPERTIES
                     FIXTURES_REQUIRED forces_vtk TIMEOUT 300 LABELS output)

# Triaxial tests: a tiny 2:1 specimen with its own genesis, compressed at 0 and 5 MPa,
# then its curves, peaks, Mohr-Coulomb fit and figure checked.
add_test(NAME triaxial.quick.run
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 $<TARGET_FILE:dembreak> run --overwrite ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-triaxial.toml
                 --out ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial --threads 1 --quiet)
set_tests_properties(triaxial.quick.run PROPERTIES FIXTURES_SETUP quick_triaxial TIMEOUT 300 LABELS triaxial)
add_test(NAME triaxial.quick.checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_triaxial.py
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial 0 5)
set_tests_properties(triaxial.quick.checks PROPERTIES FIXTURES_REQUIRED quick_triaxial TIMEOUT 60 LABELS triaxial)

# Interrupted (SIGINT) inside the triaxial stage and resumed: every output byte-identical to the
# straight run above (the stage reruns its confinements from the model of its start).
add_test(NAME triaxial.quick.resume
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_triaxial_resume.py $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-triaxial.toml
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial-resume
                 -- --threads 1)
set_tests_properties(triaxial.quick.resume PROPERTIES FIXTURES_REQUIRED quick_triaxial TIMEOUT 900 LABELS study)

# The second contact law (docs/model.md §1.4) on the same test: its E50 at 5 MPa against the
# linear law's, and its stiffening with the confinement.
add_test(NAME triaxial.quick.hertz
         COMMAND bash -c "OMP_WAIT_POLICY=passive \"$0\" run --overwrite \"$1\" --out \"$2\" --threads 1 --quiet && python3 \"$3\" \"$2\" \"$4\""
                 $<TARGET_FILE:dembreak> ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-triaxial-hertz.toml
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial-hertz
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_hertz_triaxial.py ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial)
set_tests_properties(triaxial.quick.hertz PROPERTIES FIXTURES_REQUIRED quick_triaxial TIMEOUT 300 LABELS triaxial)

# The same scenario on 2 threads, its confinements side by side: byte-identical outputs.
add_test(NAME triaxial.quick.threads
         COMMAND bash -c "OMP_WAIT_POLICY=passive \"$0\" run --overwrite \"$1\" --out \"$2\" --threads 2 --quiet && python3 \"$3\" \"$4\" \"$2\""
                 $<TARGET_FILE:dembreak> ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-triaxial.toml
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial-2-threads
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_same_triaxial.py ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial)
set_tests_properties(triaxial.quick.threads PROPERTIES FIXTURES_REQUIRED quick_triaxial TIMEOUT 300 LABELS triaxial)

# `dembreak calibrate` on the tiny specimen the quick triaxial run saves: the ball
# friction for a target peak strength, then its table, resume and an unreachable target.
# Starts from an empty folder: a calibration resumes from the iterations it finds.
add_test(NAME triaxial.quick.calibrate
         COMMAND bash -c "rm -rf \"$1\" && OMP_WAIT_POLICY=passive exec \"$0\" calibrate \"$2\" --set specimen=\"$3\" --out \"$1\" --threads 1 --quiet"
                 $<TARGET_FILE:dembreak> ${CMAKE_BINARY_DIR}/fixtures/quick-calibration
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-calibration.toml
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial/specimen.ckpt)
set_tests_properties(triaxial.quick.calibrate PROPERTIES FIXTURES_REQUIRED quick_triaxial
                     FIXTURES_SETUP quick_calibration TIMEOUT 300 LABELS triaxial)
add_test(NAME triaxial.quick.calibrate_checks
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_calibration.py $<TARGET_FILE:dembreak>
                 ${CMAKE_BINARY_DIR}/fixtures/quick-calibration ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios
                 ${CMAKE_BINARY_DIR}/fixtures/quick-triaxial/specimen.ckpt)
set_tests_properties(triaxial.quick.calibrate_checks PROPERTIES FIXTURES_REQUIRED "quick_triaxial;quick_calibration"
                     TIMEOUT 120 LABELS triaxial)

# `dembreak sweep` (docs/user-guide.md, "Sweeps") on the quick sweep (scenarios/quick-sweep.toml:
# examples/quick-breakout.toml at reduced cycles, σH = 45 and 50 MPa against their control runs,
# and a case that fails input validation): the failure reported while the others run, sweep.csv
# against the summaries, the figures; then on its folder a missing and a corrupt summary rerun, a
# SIGINT mid-run and the resume, byte-identical; and --print-commands run by hand with --collect.
set(SWEEP_QUICK ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-sweep.toml)
# The sweep figures of the committed full-scale tables (docs/figures/): the hole figures appear
# when the hole or the specimen's width varies, and only then.
add_test(NAME sweep.figures
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep_figures.py ${DEMBREAK_VTK_PYTHON}
                 ${PROJECT_SOURCE_DIR}/tools ${PROJECT_SOURCE_DIR}/docs/figures/hole-sweep/sweep.csv
                 ${PROJECT_SOURCE_DIR}/docs/figures/full-sweep/sweep.csv ${CMAKE_BINARY_DIR}/fixtures/sweep-figures)
set_tests_properties(sweep.figures PROPERTIES TIMEOUT 120 LABELS sweep)
set(SWEEP_QUICK_DIR ${CMAKE_BINARY_DIR}/fixtures/sweep-quick)
add_test(NAME sweep.quick.run
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep.py run $<TARGET_FILE:dembreak>
                 ${SWEEP_QUICK} ${SWEEP_QUICK_DIR})
set_tests_properties(sweep.quick.run PROPERTIES FIXTURES_SETUP sweep_quick TIMEOUT 600 LABELS sweep)
add_test(NAME sweep.quick.resume
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep.py resume $<TARGET_FILE:dembreak>
                 ${SWEEP_QUICK} ${SWEEP_QUICK_DIR})
add_test(NAME sweep.quick.commands
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep.py commands $<TARGET_FILE:dembreak>
                 ${SWEEP_QUICK} ${SWEEP_QUICK_DIR} ${SWEEP_QUICK_DIR}-by-hand)
set_tests_properties(sweep.quick.resume sweep.quick.commands PROPERTIES FIXTURES_REQUIRED sweep_quick TIMEOUT 600
                     LABELS sweep)
# A sweep with a shared genesis (scenarios/quick-sweep-genesis.toml): the quick specimen generated
# once, the controls and cases drilled into it; a second sweep reruns nothing.
add_test(NAME sweep.quick.genesis
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep.py genesis $<TARGET_FILE:dembreak>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenarios/quick-sweep-genesis.toml
                 ${CMAKE_BINARY_DIR}/fixtures/sweep-quick-genesis)
set_tests_properties(sweep.quick.genesis PROPERTIES TIMEOUT 300 LABELS sweep)

# `make study` (tools/study.py; README, "The whole study"): its resume logic on the quick triaxial step
# alone (a finished step skipped, a corrupt summary rerun, SIGINT passed on and the run resumed from its
# checkpoint to the same summary), and on request the quick study end to end (about 15 minutes on 2 cores).
add_test(NAME tools.study_resume
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_study.py resume $<TARGET_FILE:dembreak>
                 ${CMAKE_BINARY_DIR}/fixtures/study-resume)
set_tests_properties(tools.study_resume PROPERTIES TIMEOUT 300 LABELS tools)
add_test(NAME study.quick_study
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_study.py quick $<TARGET_FILE:dembreak>
                 ${CMAKE_BINARY_DIR}/fixtures/study-quick)
set_tests_properties(study.quick_study PROPERTIES TIMEOUT 3600 LABELS study)
