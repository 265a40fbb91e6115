# common: grids, poses, the wavefront primitive, seeded random streams. ROS-free.
coop_add_library(coop_common
  SOURCES src/common/pose2d.cpp src/common/random.cpp src/common/wavefront.cpp
  LIBS Eigen3::Eigen)

coop_add_unit_test(test_common
  SOURCES test/unit/common/wavefront_test.cpp test/unit/common/wavefront_reference_test.cpp
    test/unit/common/pose2d_test.cpp
  LIBS coop_common)

coop_add_bench(wavefront SOURCES test/bench/wavefront_bench.cpp LIBS coop_common)
