sagat_add_test(plot/plot LIBS sagat::plot sagat::rendering sagat::common opencv_core opencv_imgproc
               opencv_imgcodecs)
