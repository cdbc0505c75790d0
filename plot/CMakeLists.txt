# Floor 2: plots for papers drawn in C++ (lines, stacked areas, bars, maps, reference lines,
# legends; DejaVu Sans text through OpenCV's FreeType module) and written as PNG.
# May include: common. Not the camera: rendering/ is another floor-2 room.
sagat_add_module(plot
  SOURCES
    plot.cc
  PUBLIC_DEPS sagat::common Eigen3::Eigen
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_freetype)
