# crawler_render: OSMesa off-screen renderer of a RobotModel at a pose, PNG output, filmstrips.
# Depends on crawler_robot only: nothing of learning, nothing of Bullet.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)
add_library(crawler_render camera.cpp image.cpp png_io.cpp renderer.cpp)
target_include_directories(crawler_render PUBLIC ${CRAWLER_INCLUDE_DIR})
# libOSMesa alone: it exports the gl* entry points too (DESIGN.md).
target_link_libraries(crawler_render PRIVATE crawler_core PUBLIC crawler_robot Eigen3::Eigen Threads::Threads
                                     PRIVATE PkgConfig::OSMESA PkgConfig::PNG)
crawler_warnings(crawler_render)
