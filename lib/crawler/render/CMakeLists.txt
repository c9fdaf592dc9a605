# crawler_render: OSMesa off-screen renderer of a RobotModel at a pose, PNG and animated GIF
# (giflib) output, filmstrips.
# Depends on crawler_robot only: nothing of learning, nothing of Bullet.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)
find_package(GIF 5 REQUIRED)
crawler_add_library(render camera.cpp image.cpp png_io.cpp gif_io.cpp renderer.cpp)
# libOSMesa alone: it exports the gl* entry points too (DESIGN.md).
target_link_libraries(crawler_render PUBLIC crawler_robot Eigen3::Eigen Threads::Threads
                                     PRIVATE crawler_core PkgConfig::OSMESA PkgConfig::PNG GIF::GIF)
