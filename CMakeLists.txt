cmake_minimum_required(VERSION 3.25)
project(dembreak VERSION 0.1.0 LANGUAGES CXX)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # tools/check_vectorised.py compiles with the build's own command

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DEMBREAK_WERROR "Treat warnings as errors" ON)
option(DEMBREAK_NATIVE "Optimise for the build machine (-march=native)" ON)
option(DEMBREAK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DEMBREAK_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
# Sanitizer builds (make test-sanitize, make fuzz): e.g. "address,undefined" for every target.
set(DEMBREAK_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
option(DEMBREAK_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
if(DEMBREAK_SANITIZE)
  add_compile_options(-fsanitize=${DEMBREAK_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DEMBREAK_SANITIZE})
endif()
if(DEMBREAK_FUZZ)
  # The library instrumented for coverage; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# Compressed binary VTK files (vtkZLibDataCompressor): Debian's zlib1g-dev.
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: the resolved scenario's SHA-256 (app/Provenance)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

set(DEMBREAK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(DEMBREAK_WERROR)
  list(APPEND DEMBREAK_WARNINGS -Werror)
endif()

add_library(dembreak_lib
  src/core/ParticleStore.cpp
  src/contact/ContactStore.cpp
  src/bond/BondStore.cpp
  src/neighbor/NeighborGrid.cpp
  src/wall/Wall.cpp
  src/integrate/Leapfrog.cpp
  src/engine/Simulation.cpp
  src/engine/BondPass.cpp
  src/engine/SimulationState.cpp
  src/drilling/Drilling.cpp
  src/crushing/CrushingModel.cpp
  src/specimen/RandomPacking.cpp
  src/specimen/DensePacking.cpp
  src/specimen/SpecimenMetrics.cpp
  src/specimen/SizeDistribution.cpp
  src/specimen/BondInstaller.cpp
  src/specimen/PlacedBalls.cpp
  src/io/Units.cpp
  src/io/Config.cpp
  src/io/ParameterTable.cpp
  src/io/AtomicFile.cpp
  src/io/JsonFile.cpp
  src/io/PackingFile.cpp
  src/checkpoint/Checkpoint.cpp
  src/io/StageState.cpp
  src/app/ScenarioParser.cpp
  src/app/ScenarioRunner.cpp
  src/app/RunSummary.cpp
  src/app/Provenance.cpp
  src/app/ParameterReference.cpp
  src/app/Bench.cpp
  src/app/Analytic.cpp
  src/analytic/Kirsch.cpp
  src/analytic/Risnes.cpp
  src/triaxial/TriaxialAnalysis.cpp
  src/triaxial/TriaxialTest.cpp
  src/app/Calibration.cpp
  src/sweep/SweepPlan.cpp
  src/sweep/SweepRuns.cpp
  src/sweep/SweepTable.cpp
  src/app/Sweep.cpp
  src/region/Region.cpp
  src/region/ColumnPorosity.cpp
  src/measure/Measurement.cpp
  src/measure/InertialNumber.cpp
  src/measure/ContactForces.cpp
  src/breakout/BreakoutAnalysis.cpp
  src/vtk/VtkWriter.cpp
  src/vtk/VtkSnapshot.cpp
  src/stage/StageRegistry.cpp
  src/stage/StageSupport.cpp
  src/stage/HistoryWriter.cpp
  src/stage/Progress.cpp
  src/stage/Interrupt.cpp
  src/stage/DamageEvents.cpp
  src/stage/MaterialProperties.cpp
  src/stage/VtkOutput.cpp
  src/stage/PackStage.cpp
  src/stage/ExpandStage.cpp
  src/stage/BondStage.cpp
  src/stage/CycleStage.cpp
  src/stage/MoveWallStage.cpp
  src/stage/StrainCellStage.cpp
  src/stage/ServoStage.cpp
  src/stage/RemoveFloatersStage.cpp
  src/stage/FrictionStage.cpp
  src/stage/BondStrengthStage.cpp
  src/stage/SaveStage.cpp
  src/stage/PlaceStage.cpp
  src/stage/PrescribeStage.cpp
  src/stage/DrillStage.cpp
  src/stage/MeasureStage.cpp
  src/stage/FigureStage.cpp
  src/stage/BreakoutStage.cpp
  src/stage/VtkStage.cpp
  src/stage/ForcesStage.cpp
  src/stage/CrushingStage.cpp
  src/stage/CrushingOnsetStage.cpp
  src/stage/TriaxialStage.cpp
)
target_include_directories(dembreak_lib PUBLIC src)
# build/Version.h: version, git revision and flags, regenerated at every build (cmake/version.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" DEMBREAK_BUILD_TYPE_UPPER)
set(DEMBREAK_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DEMBREAK_BUILD_TYPE_UPPER}}")
if(DEMBREAK_NATIVE)
  string(APPEND DEMBREAK_FLAGS " -march=native")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather" DEMBREAK_HAS_GATHER_TUNE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND DEMBREAK_HAS_GATHER_TUNE)
    set(DEMBREAK_GATHER_TUNE -mtune-ctrl=use_gather_2parts,use_gather_4parts,use_gather)
    string(APPEND DEMBREAK_FLAGS " ${DEMBREAK_GATHER_TUNE}")
  endif()
endif()
string(APPEND DEMBREAK_FLAGS " -ffp-contract=fast -fno-math-errno")
string(STRIP "${DEMBREAK_FLAGS}" DEMBREAK_FLAGS)
add_custom_target(dembreak_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DDST=${PROJECT_BINARY_DIR}/generated/Version.h
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" "-DFLAGS=${DEMBREAK_FLAGS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/Version.h
  COMMENT "version header")
add_dependencies(dembreak_lib dembreak_version)
target_include_directories(dembreak_lib PUBLIC ${PROJECT_BINARY_DIR}/generated)
# The figure stage runs the plotting scripts of tools/ from the source tree.
target_compile_definitions(dembreak_lib PRIVATE DEMBREAK_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
target_compile_options(dembreak_lib PRIVATE ${DEMBREAK_WARNINGS})
target_link_libraries(dembreak_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json
                                          PkgConfig::TOMLPLUSPLUS)
target_link_libraries(dembreak_lib PRIVATE CLI11::CLI11 ZLIB::ZLIB OpenSSL::Crypto)
if(DEMBREAK_NATIVE)
  target_compile_options(dembreak_lib PUBLIC -march=native)
  # GCC 12 tunes AMD Zen (znver3, also chosen for later Zen) to emulate vector gathers with scalar
  # loads and inserts; the contact law gathers 24 values per contact. Hardware gathers load the
  # same values, so results stay bit-identical; the kernel ran 5–10 % faster on an EPYC (medians of
  # 10–12 interleaved pairs, docs/performance.md).
  if(DEMBREAK_GATHER_TUNE)
    target_compile_options(dembreak_lib PUBLIC ${DEMBREAK_GATHER_TUNE})
  endif()
endif()
# Fused multiply-add where the compiler finds it (~15 % faster force loop). Contraction is
# decided at compile time, so one binary still gives bit-identical results for a given input and
# any thread count; results may differ in the last bits between builds with other flags.
target_compile_options(dembreak_lib PUBLIC -ffp-contract=fast)
# sqrt need not set errno (nothing reads it): without this a sqrt in a loop is a possible call
# and the force loop and the integrator cannot be vectorised. Results are unchanged.
target_compile_options(dembreak_lib PUBLIC -fno-math-errno)
# The bond pass of the force loop may evaluate a division or sqrt whose result it then discards
# (rotate_into_plane_selected computes both forms of the magnitude restoration); with trapping
# math a conditional one keeps its branch and the loop is not vectorised. The flag is for that
# file only: on the whole library it moves FMA contractions elsewhere and changes the last bits
# of unbonded runs (measured on the periodic regression scenario, 2026-12-22).
set_source_files_properties(src/engine/BondPass.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

add_executable(dembreak src/app/main.cpp)
target_link_libraries(dembreak PRIVATE dembreak_lib CLI11::CLI11)
target_compile_options(dembreak PRIVATE ${DEMBREAK_WARNINGS})

include(GNUInstallDirs)
install(TARGETS dembreak RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The figure stage finds the plotting scripts in ../share/dembreak/tools beside the installed binary.
install(DIRECTORY tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dembreak/tools FILES_MATCHING PATTERN "plot_*.py")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dembreak/examples)

if(DEMBREAK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMBREAK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DEMBREAK_FUZZ)
  add_subdirectory(fuzz)
endif()
