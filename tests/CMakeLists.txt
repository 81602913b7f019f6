find_package(GTest REQUIRED)
include(GoogleTest)

# Test-only references: GLM for matrices, OSMesa for images, Embree for ray hits.
find_package(glm CONFIG QUIET)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_package(embree 3 CONFIG QUIET)

# Helpers shared by the test programs (image comparison, the OSMesa reference renderer...).
file(GLOB PRISM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(prism_test_support STATIC ${PRISM_TEST_SUPPORT})
target_include_directories(prism_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(prism_test_support PUBLIC prism_lib GTest::gtest)
target_compile_options(prism_test_support PRIVATE ${PRISM_WARNINGS})
if(OSMESA_FOUND)
  target_link_libraries(prism_test_support PUBLIC PkgConfig::OSMESA)
  target_compile_definitions(prism_test_support PUBLIC PRISM_HAVE_OSMESA=1)
endif()
if(TARGET embree)
  target_link_libraries(prism_test_support PUBLIC embree)
  target_compile_definitions(prism_test_support PUBLIC PRISM_HAVE_EMBREE=1)
endif()
if(TARGET glm::glm)
  target_link_libraries(prism_test_support PUBLIC glm::glm)
endif()
target_compile_definitions(prism_test_support PUBLIC
  PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRISM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PRISM_CLI_PATH="$<TARGET_FILE:prism>"
  PRISM_ASSIMP_MODELS="/usr/share/assimp/models")

# One test program per folder: tests/<folder>/*_test.cpp -> test_<folder>.
file(GLOB test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND NOT dir STREQUAL "support" AND NOT dir STREQUAL "golden")
    file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
    if(test_sources)
      add_executable(test_${dir} ${test_sources})
      target_compile_options(test_${dir} PRIVATE ${PRISM_WARNINGS})
      target_link_libraries(test_${dir} PRIVATE prism_test_support GTest::gtest_main)
      add_dependencies(test_${dir} prism)
      gtest_discover_tests(test_${dir} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()
