# gateway: team channel (radio model in simulation), wifi_relay protocol. Core lib is ROS-free.
coop_add_library(coop_gateway
  SOURCES src/gateway/wire_format.cpp src/gateway/reliable_channel.cpp src/gateway/relay_core.cpp
          src/gateway/radio_model.cpp src/gateway/gateway_options.cpp
  LIBS coop_common OpenSSL::Crypto ZLIB::ZLIB yaml-cpp)

coop_add_node(gateway FACTORY CreateGatewayNode
  SOURCES src/gateway/gateway_node.cpp src/gateway/conversions.cpp
  LIBS coop_gateway)
coop_add_node(wifi_relay
  SOURCES src/gateway/wifi_relay_node.cpp src/gateway/conversions.cpp src/gateway/udp_socket.cpp
  LIBS coop_gateway)

coop_add_unit_test(test_gateway
  SOURCES test/unit/gateway/wire_format_test.cpp test/unit/gateway/reliable_channel_test.cpp
          test/unit/gateway/relay_core_test.cpp test/unit/gateway/radio_model_test.cpp
          test/unit/gateway/team_channel_test.cpp test/unit/gateway/config_test.cpp
  LIBS coop_gateway)

if(EXISTS ${PROJECT_SOURCE_DIR}/test/bench/relay_bench.cpp)
  coop_add_bench(relay SOURCES test/bench/relay_bench.cpp src/gateway/udp_socket.cpp LIBS coop_gateway)
endif()

include(${PROJECT_SOURCE_DIR}/test/fuzz/fuzz.cmake)

if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/integration/relay_multimaster_test.py
    DEPENDENCIES wifi_relay gateway)
endif()
coop_add_rostest(test/integration/gateway_radio.test DEPENDENCIES gateway)
# pioneer.launch with the simulator as the driver needs the whole robot.
if("sim" IN_LIST COOP_MODULES AND "mapper" IN_LIST COOP_MODULES AND "navigator" IN_LIST COOP_MODULES)
  set(coop_pioneer_test_deps gateway wifi_relay simulator mapper navigator)
  if("operator" IN_LIST COOP_MODULES)
    list(APPEND coop_pioneer_test_deps operator)
  endif()
  coop_add_rostest(test/integration/gateway_pioneer_launch.test
    DEPENDENCIES ${coop_pioneer_test_deps})
  coop_add_rostest(test/integration/gateway_sim_radio.test DEPENDENCIES gateway simulator mapper)
endif()
