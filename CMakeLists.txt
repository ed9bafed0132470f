cmake_minimum_required(VERSION 3.25)
project(hale_takeoff VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HALE_WERROR "Treat warnings as errors" ON)
option(HALE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HALE_TSAN "Build with ThreadSanitizer (OpenMP paths)" OFF)
option(HALE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HALE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HALE_BUILD_PYTHON "Build the Python module hale (pybind11, docs/python.md)" ON)
option(HALE_WITH_MPI "Build the MPI campaign runner" OFF)
# x86-64-v3 (AVX2, FMA) for every target when the build machine runs it: one setting for all, so
# that Eigen's alignment and vectorisation agree across the libraries. A Riccati solve of the
# unreduced HALE model is about 1.6 times faster (docs/iqc.md, Measurements). A fixed ISA level
# rather than -march=native: every x86-64-v3 machine computes the same bits (and GCC 12 warns
# falsely inside Eigen's AVX-512 kernels). OFF for binaries that must run on older processors;
# results then differ in the last bits.
option(HALE_X86_64_V3 "Compile for x86-64-v3 (AVX2, FMA) when the build machine supports it" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense)
find_package(Boost REQUIRED COMPONENTS program_options)  # random, math: header-only
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

if(HALE_X86_64_V3)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs([=[
    int main() {
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 0 : 1;
    }]=] HALE_CPU_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(HALE_CPU_RUNS_X86_64_V3)
    add_compile_options(-march=x86-64-v3)
  endif()
endif()

# Eigen never splits a product over OpenMP threads, in every target alike. The parallelism of the
# project is over runs and optimiser members, the matrices are small, and Eigen's split chooses
# its blocking by the thread count, so a product would give other bits for another thread count.
# Defined for one library only (as it was for iqc), the same Eigen product templates were compiled
# two ways, and the copy the linker kept - hence the bits of a run - depended on how a program
# was linked: the `hale` executable linked from a static library gave other last bits than the
# test programs.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

# No contracted multiply-adds (a * b + c fused into one rounding) outside Eigen's explicit FMA
# kernels: GCC contracts by default, after inlining, so the bits of a result would depend on
# what was inlined where (docs/architecture.md, Floating point).
add_compile_options(-ffp-contract=off)

# The Python module is a shared object that links the static libraries: they need -fPIC.
# -fno-semantic-interposition: the libraries' own functions stay inlinable inside them.
if(HALE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# Warning and sanitizer flags shared by every target of the project.
add_library(hale_options INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation at -O2/-O3
# (GCC bug 105651); the warning is kept off until the compiler is fixed.
target_compile_options(hale_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wno-restrict $<$<BOOL:${HALE_WERROR}>:-Werror>)
if(HALE_SANITIZE)
  target_compile_options(hale_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(hale_options INTERFACE -fsanitize=address,undefined)
endif()
if(HALE_TSAN)
  target_compile_options(hale_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(hale_options INTERFACE -fsanitize=thread)
endif()

# Modules in dependency order; each folder builds one library named after it.
set(HALE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
foreach(module common models fcs sim iqc linearize montecarlo worstcase)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(cli)

if(HALE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# After the tests: the module's pytest files join ctest.
if(HALE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(HALE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
