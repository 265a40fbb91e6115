# Helpers shared by the modules' module.cmake files, so each target is declared the same way.

# coop_add_library(<name> SOURCES ... [LIBS ...])
# A ROS-free core library: links no catkin library.
function(coop_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  install(TARGETS ${name}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# coop_add_node(<executable> [FACTORY <function>] SOURCES ... [LIBS ...])
# A ROS node: waits for the generated messages and links the catkin libraries. With FACTORY (a
# robot node, include/coop_explore/common/ros/node_runner.h): SOURCES build the shared library
# coop_explore_<executable>_node, which is also the node's nodelet plugin (nodelet_plugins.xml), and
# the executable is src/common/ros/node_main.cpp calling coop_explore::<function>.
function(coop_add_node name)
  cmake_parse_arguments(ARG "" "FACTORY" "SOURCES;LIBS" ${ARGN})
  if(ARG_FACTORY)
    set(lib ${PROJECT_NAME}_${name}_node)
    add_library(${lib} SHARED ${ARG_SOURCES})
    add_dependencies(${lib} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
    target_link_libraries(${lib} ${ARG_LIBS} ${catkin_LIBRARIES})
    add_executable(${name} ${PROJECT_SOURCE_DIR}/src/common/ros/node_main.cpp)
    target_compile_definitions(${name} PRIVATE COOP_NODE_NAME="${name}" COOP_NODE_FACTORY=${ARG_FACTORY})
    target_link_libraries(${name} ${lib} ${catkin_LIBRARIES})
    install(TARGETS ${lib}
      ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  else()
    add_executable(${name} ${ARG_SOURCES})
    add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
    target_link_libraries(${name} ${ARG_LIBS} ${catkin_LIBRARIES})
  endif()
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# coop_add_unit_test(<name> SOURCES ... [LIBS ...])
# A gtest/gmock of a core library: never links ROS.
function(coop_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gmock(${name} ${ARG_SOURCES} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${name})
      target_link_libraries(${name} ${ARG_LIBS} gmock_main gmock gtest pthread)
      target_compile_definitions(${name} PRIVATE COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endif()
endfunction()

# coop_add_rostest(<file.test> [DEPENDENCIES targets...])
# An integration test on a real roscore (rostest picks a free master port).
function(coop_add_rostest file)
  cmake_parse_arguments(ARG "" "" "DEPENDENCIES" ${ARGN})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${file})
    # A module committed before its test file must not break everyone's configure step.
    message(WARNING "coop_add_rostest: ${file} does not exist; not registered")
  elseif(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    add_rostest(${file} DEPENDENCIES ${ARG_DEPENDENCIES})
  endif()
endfunction()

# coop_add_bench(<name> SOURCES ... [LIBS ...])
# A benchmark executable bench_<name>, run by scripts/bench <name>; prints JSON.
function(coop_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(bench_${name} ${ARG_SOURCES})
  target_link_libraries(bench_${name} ${ARG_LIBS})
  target_compile_definitions(bench_${name} PRIVATE COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
