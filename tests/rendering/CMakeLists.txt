set(rendering_test_libs sagat::rendering sagat::common opencv_core opencv_imgproc
                        opencv_imgcodecs opencv_videoio Threads::Threads)
sagat_add_test(rendering/camera LIBS ${rendering_test_libs})
sagat_add_test(rendering/renderer LIBS ${rendering_test_libs})
sagat_add_test(rendering/segmentation LIBS ${rendering_test_libs})
sagat_add_test(rendering/media LIBS ${rendering_test_libs})
sagat_add_test(rendering/camera_view LIBS ${rendering_test_libs})
sagat_add_test(rendering/shapes LIBS ${rendering_test_libs})
