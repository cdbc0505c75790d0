# Floor 2: the camera view: OSMesa rendering with an exact label buffer, segmentation, the
# action-region state, pictures and videos. May include: common (OSMesa and OpenCV in .cc
# files only). Plots are plot/'s.
sagat_add_module(rendering
  SOURCES
    camera.cc
    camera_view.cc
    labels.cc
    media.cc
    renderer.cc
    segmentation.cc
    shapes.cc
  PUBLIC_DEPS sagat::common
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PkgConfig::OSMESA
               Threads::Threads)
