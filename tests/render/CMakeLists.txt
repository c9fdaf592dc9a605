crawler_test(render_test SOURCES renderer_test.cpp png_io_test.cpp gif_io_test.cpp image_test.cpp camera_test.cpp
             LIBS crawler_render)
